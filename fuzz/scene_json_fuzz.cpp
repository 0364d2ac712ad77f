// libFuzzer target: a scene file. Never a crash, a hang or unbounded memory
// (run with -rss_limit_mb and -timeout); every rejection names the file; a
// scene that loads sets up a monitor (or is refused with a message) and runs
// a few cycles whose events are written as JSON Lines a parser reads back;
// a scene that reads is written (WriteScene), reads back, and written again
// is the same text.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_check.h"
#include "octoguard/core/monitor.h"
#include "octoguard/io/report.h"
#include "octoguard/io/scene_file.h"

using namespace octoguard;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto scene = ParseScene(text, "fuzz.json");
  if (!scene) {
    fuzzing::CheckLocated(scene.error().message, "fuzz.json");
    return 0;
  }
  {
    const std::string once = WriteScene(scene.value());
    auto back = ParseScene(once, "written.json");
    if (!back) fuzzing::Finding("a written scene does not read back: " + back.error().message);
    if (WriteScene(back.value()) != once) fuzzing::Finding("scene write-read-write is not byte-identical");
  }
  auto m = Monitor::Create(scene.value());
  if (!m) {
    fuzzing::CheckLocated(m.error().message, "fuzz.json");
    return 0;
  }
  Monitor& mon = m.value();
  std::vector<double> q(mon.JointNames().size(), 0.0);
  for (int k = 0; k < 3; ++k) {
    for (std::size_t j = 0; j < q.size(); ++j) q[j] = 0.001 * k * static_cast<double>(j + 1);
    const CycleReport r = mon.Step(q, {}, scene.value().timing.cycle_s * k);
    for (const MonitorEvent& e : r.events) {
      const std::string line = FormatEventJson(mon, r.cycle, e);
      if (!nlohmann::json::accept(line)) fuzzing::Finding("an event line that is not JSON: " + line);
      const std::string t = FormatEventText(mon, r.cycle, e);
      if (t.find('\n') != std::string::npos) fuzzing::Finding("an event text with a newline: " + t);
    }
  }
  std::string why;
  if (!mon.index().Validate(&why)) fuzzing::Finding("the index's invariants fail: " + why);
  return 0;
}
