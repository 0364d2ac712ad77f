// `octoguard render SCENE [TRACE] [--cycle N] [--octree] [--pair A B] -o FILE.svg`:
// the workspace at one cycle, drawn to scale (octoguard/io/picture.h).
#include <algorithm>
#include <cstdio>
#include <fstream>

#include "commands.h"
#include "octoguard/core/monitor.h"
#include "octoguard/io/picture.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/trace.h"

namespace octoguard::cli {
namespace {

int Fail(const std::string& m) {
  std::fprintf(stderr, "octoguard: %s\n", m.c_str());
  return 2;
}

}  // namespace

int RunRender(const RenderOptions& o) {
  auto scene = LoadScene(o.scene);
  if (!scene) return Fail(scene.error().message);
  auto monitor = Monitor::Create(scene.value());
  if (!monitor) return Fail(monitor.error().message);
  Monitor& m = monitor.value();
  int pa = -1, pb = -1;
  if (!o.pair.empty()) {
    const auto& names = m.PrimitiveNames();
    for (int k = 0; k < 2; ++k) {
      const auto it = std::find(names.begin(), names.end(), o.pair[k]);
      if (it == names.end()) return Fail("--pair: the scene has no primitive named \"" + o.pair[k] + "\"");
      (k == 0 ? pa : pb) = static_cast<int>(it - names.begin());
    }
    if (pa == pb) return Fail("--pair: give two different primitives");
  }
  // The state to draw: the home pose, or the trace replayed up to the cycle.
  std::vector<MonitorEvent> events;
  CycleReport report;
  std::uint64_t cycle = 0;
  if (o.trace.empty()) {
    std::vector<double> q;
    for (const RobotSpec& r : scene.value().robots)
      for (const JointSpec& j : r.joints) q.push_back(std::clamp(0.0, j.lower, j.upper));
    report = m.Step(q);
    events.assign(report.events.begin(), report.events.end());
  } else {
    auto reader = TraceReader::Open(o.trace, m.JointNames(), m.MovableObjects());
    if (!reader) return Fail(reader.error().message);
    TraceReader& t = reader.value();
    TraceRow row;
    std::vector<ObjectPose> poses(t.object_ids().size());
    bool found = false;
    for (;;) {
      auto more = t.Next(&row);
      if (!more) return Fail(more.error().message);
      if (!more.value()) break;
      PosesOfRow(t, row, &poses);
      const CycleReport r = m.Step(row.joints, poses, t.has_time() ? row.time_s : Monitor::kNoTime);
      events.assign(r.events.begin(), r.events.end());
      cycle = r.cycle;
      if (o.cycle >= 0 ? static_cast<long>(r.cycle) == o.cycle : r.Any(MonitorEventKind::kImminentCollision)) {
        found = true;
        break;
      }
    }
    if (o.cycle >= 0 && !found)
      return Fail(o.trace + ": the trace has no cycle " + std::to_string(o.cycle) + " (it ends at cycle " + std::to_string(cycle) + ")");
  }
  report.cycle = cycle;
  report.events = events;
  Picture pic = PictureOfMonitor(m, scene.value(), &report, o.octree, pa, pb);
  std::size_t imminent = 0;
  for (const MonitorEvent& e : events) imminent += e.kind == MonitorEventKind::kImminentCollision;
  pic.title = o.trace.empty() ? "home pose of " + o.scene : "cycle " + std::to_string(cycle) + " of " + o.trace;
  pic.subtitle = o.scene + ": " + std::to_string(pic.shapes.size()) + " primitives, " + std::to_string(imminent) +
                 " imminent pair(s); safety buffer " + std::to_string(m.Budget().buffer_m) + " m";
  if (!WriteWhole(o.out, RenderSvg(pic))) return Fail(o.out + ": cannot write the file");
  std::printf("render: cycle %llu, %zu primitives, %zu imminent pair(s), %zu pair(s) drawn, %zu leaves -> %s\n",
              static_cast<unsigned long long>(cycle), pic.shapes.size(), imminent, pic.pairs.size(), pic.cells.size(),
              o.out.c_str());
  return 0;
}

}  // namespace octoguard::cli
