// libFuzzer target: a counterexample case file. Never a crash; every
// rejection names the file; an accepted case writes, reads back and writes
// again byte for byte, and replays (small cases) against the exact oracle
// without crashing.
#include <cstdint>
#include <string>
#include <string_view>

#include "replay.h"
#include "fuzz_check.h"

using namespace octoguard;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto c = oracle::ParseCase(text, "fuzz.json");
  if (!c) {
    fuzzing::CheckLocated(c.error().message, "fuzz.json");
    return 0;
  }
  const std::string once = oracle::WriteCase(c.value());
  auto again = oracle::ParseCase(once, "written.json");
  if (!again) fuzzing::Finding("a written case does not read back: " + again.error().message);
  if (oracle::WriteCase(again.value()) != once) fuzzing::Finding("write-read-write is not byte-identical");
  if (c.value().prims.size() + c.value().NumOps() <= 12 && c.value().NumMoves() <= 32) (void)oracle::Replay(c.value());
  return 0;
}
