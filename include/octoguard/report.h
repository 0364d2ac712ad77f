// Canonical text and JSON Lines forms of monitor events, and the report
// stream hash (FNV-1a, 64-bit) that pins a run byte for byte.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "octoguard/monitor.h"

namespace octoguard {

/// One line for people, e.g.
/// "cycle 83  imminent-collision  left/link7 <-> table_front/top  distance 0.021300 m  clearance 0.030480 m".
std::string FormatEventText(const Monitor& m, std::uint64_t cycle, const MonitorEvent& e);
/// One JSON object (no newline) for programs.
std::string FormatEventJson(const Monitor& m, std::uint64_t cycle, const MonitorEvent& e);

/// FNV-1a over bytes; Update continues a running hash.
class StreamHash {
 public:
  void Update(std::string_view bytes) noexcept {
    for (const char c : bytes) {
      h_ ^= static_cast<unsigned char>(c);
      h_ *= 0x100000001b3ULL;
    }
  }
  [[nodiscard]] std::uint64_t value() const noexcept { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

}  // namespace octoguard
