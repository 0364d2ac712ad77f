// Canonical text and JSON Lines forms of monitor events, and the report
// stream hash (FNV-1a, 64-bit) that pins a run byte for byte.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "octoguard/core/monitor.h"

namespace octoguard {

/// One line for people, e.g.
/// "cycle 83  imminent-collision  left/link7 <-> table_front/top  gap 0.021300 m, required separation 0.030480 m".
/// Control characters in names are escaped (\n, \xNN): one event, one line.
std::string FormatEventText(const Monitor& m, std::uint64_t cycle, const MonitorEvent& e);
/// One JSON object (no newline) for programs; every string escaped (RFC 8259).
std::string FormatEventJson(const Monitor& m, std::uint64_t cycle, const MonitorEvent& e);
/// The canonical record of an event, the input of the report hash: a frozen
/// form (the text of octoguard 0.1), so that the hash pins the events, not
/// their wording for people. Not for display.
std::string FormatEventRecord(const Monitor& m, std::uint64_t cycle, const MonitorEvent& e);

/// A JSON string literal (with quotes) for UTF-8 text: '"', '\\' and every
/// control character escaped; bytes >= 0x80 pass through.
std::string JsonQuote(std::string_view s);
/// Text for one line: control characters (and DEL) escaped as \n, \t, \r,
/// \xNN, and the backslash doubled; nothing else changes.
std::string EscapeLine(std::string_view s);

/// s with every "*/" written "* /": text that may stand inside a /* */
/// comment (a replay page's licence note, for one).
std::string CommentSafe(std::string_view s);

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
