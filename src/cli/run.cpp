// `octoguard run SCENE TRACE`: replays a trace through the monitor.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "commands.h"
#include "octoguard/monitor.h"
#include "octoguard/report.h"
#include "octoguard/scene.h"
#include "octoguard/trace.h"

namespace octoguard::cli {

int RunTrace(const RunOptions& o) {
  auto scene = LoadScene(o.scene);
  if (!scene) {
    std::fprintf(stderr, "octoguard: %s\n", scene.error().message.c_str());
    return 2;
  }
  MonitorOptions mo;
  mo.strategy = ParseStrategy(o.index).value();
  auto monitor = Monitor::Create(scene.value(), mo);
  if (!monitor) {
    std::fprintf(stderr, "octoguard: %s\n", monitor.error().message.c_str());
    return 2;
  }
  Monitor& m = monitor.value();
  auto trace = LoadTrace(o.trace, m.JointNames(), m.MovableObjects());
  if (!trace) {
    std::fprintf(stderr, "octoguard: %s\n", trace.error().message.c_str());
    return 2;
  }
  const Trace& t = trace.value();
  const bool json = o.format == "jsonl";

  std::vector<ObjectPose> poses(t.object_ids.size());
  std::map<MonitorEventKind, long> counts;
  long first_cycle = -1;
  std::string first;
  StreamHash hash;
  double sum_us = 0, max_us = 0;
  std::vector<double> times;
  times.reserve(t.rows());
  std::size_t cycles = 0;
  for (std::size_t row = 0; row < t.rows(); ++row) {
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const auto& p = t.object_poses[row][k];
      poses[k] = {t.object_ids[k], PoseFromXyzRpy(Vec3(p[0], p[1], p[2]), Vec3(p[3], p[4], p[5]))};
    }
    const auto start = std::chrono::steady_clock::now();
    const CycleReport r = m.Step(t.joints[row], poses, t.has_time ? t.time_s[row] : Monitor::kNoTime);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    ++cycles;
    sum_us += us;
    max_us = std::max(max_us, us);
    times.push_back(us);
    bool stop = false;
    for (const MonitorEvent& e : r.events) {
      ++counts[e.kind];
      const std::string line = FormatEventText(m, r.cycle, e);
      hash.Update(FormatEventRecord(m, r.cycle, e));
      hash.Update("\n");
      if (!o.quiet) std::printf("%s\n", json ? FormatEventJson(m, r.cycle, e).c_str() : line.c_str());
      if (e.kind == MonitorEventKind::kImminentCollision && first_cycle < 0) {
        first_cycle = static_cast<long>(r.cycle);
        first = m.PrimitiveName(e.a) + " <-> " + m.PrimitiveName(e.b);
        if (o.stop_at_first) stop = true;
      }
    }
    if (stop) break;
  }
  std::sort(times.begin(), times.end());
  const double median = times.empty() ? 0 : times[times.size() / 2];
  const TreeStats st = m.index().Stats();
  const SafetyBudget& b = m.Budget();
  const long collisions = counts[MonitorEventKind::kImminentCollision];
  const long faults = counts[MonitorEventKind::kSpeedBound] + counts[MonitorEventKind::kInputFault] +
                      counts[MonitorEventKind::kOutsideWorkspace];
  if (json) {
    std::printf(
        "{\"summary\":true,\"cycles\":%zu,\"index\":\"%s\",\"imminent_collision\":%ld,\"speed_bound\":%ld,"
        "\"input_fault\":%ld,\"outside_workspace\":%ld,\"first_collision_cycle\":%ld,\"first_collision\":\"%s\","
        "\"cycle_us_mean\":%.3f,\"cycle_us_median\":%.3f,\"cycle_us_max\":%.3f,\"nodes\":%d,\"leaves\":%d,\"depth\":%d,"
        "\"empty_leaves\":%d,\"buffer_m\":%.17g,\"min_edge_m\":%.17g,\"report_hash\":\"%016llx\"}\n",
        cycles, o.index.c_str(), collisions, counts[MonitorEventKind::kSpeedBound], counts[MonitorEventKind::kInputFault],
        counts[MonitorEventKind::kOutsideWorkspace], first_cycle, first.c_str(), cycles ? sum_us / static_cast<double>(cycles) : 0.0, median,
        max_us, st.nodes, st.leaves, st.depth, st.empty_leaves, b.buffer_m, b.min_edge_m,
        static_cast<unsigned long long>(hash.value()));
  } else {
    std::printf("summary: %zu cycles of %s through the %s index\n", cycles, o.trace.c_str(), o.index.c_str());
    std::printf("  events: imminent-collision %ld, speed-bound %ld, input-fault %ld, outside-workspace %ld\n", collisions,
                counts[MonitorEventKind::kSpeedBound], counts[MonitorEventKind::kInputFault],
                counts[MonitorEventKind::kOutsideWorkspace]);
    if (first_cycle >= 0)
      std::printf("  first imminent collision: cycle %ld (t = %.2f s): %s\n", first_cycle,
                  static_cast<double>(first_cycle) * scene.value().timing.cycle_s, first.c_str());
    else
      std::printf("  first imminent collision: none\n");
    std::printf("  cycle time: mean %.2f us, median %.2f us, max %.2f us (wall clock, this machine)\n",
                cycles ? sum_us / static_cast<double>(cycles) : 0.0, median, max_us);
    std::printf("  index now: %d nodes, %d leaves, depth %d, %d empty leaves, %.2f primitives per non-empty leaf, "
                "%.2f leaves per primitive\n",
                st.nodes, st.leaves, st.depth, st.empty_leaves, st.mean_prims_per_nonempty_leaf, st.mean_leaves_per_prim);
    std::printf("  safety buffer %.5f m (%s), minimum node edge %.5f m, speed bound %.4f m/s\n", b.buffer_m,
                scene.value().buffer_m ? "fixed" : "derived", b.min_edge_m, b.max_speed_mps);
    std::printf("  report hash %016llx\n", static_cast<unsigned long long>(hash.value()));
  }
  return (collisions > 0 || faults > 0) ? 1 : 0;
}

}  // namespace octoguard::cli
