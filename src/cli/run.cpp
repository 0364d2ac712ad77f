// `octoguard run SCENE TRACE`: replays a trace through the monitor, row by
// row in constant memory (the trace is streamed, events are written as they
// come, cycle times go to a fixed histogram).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <vector>

#include <memory>

#include "commands.h"
#include "octoguard/io/replay_page.h"
#include "octoguard/core/monitor.h"
#include "octoguard/io/clock.h"
#include "octoguard/io/picture.h"
#include "octoguard/io/report.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/trace.h"

namespace octoguard::cli {
namespace {

// Cycle times in a log-binned histogram (1000 bins per decade from 1 ns to
// 1000 s): the median to 0.25 %, in constant memory whatever the trace length.
class TimeHistogram {
 public:
  void Add(double us) {
    ++n_;
    sum_ += us;
    max_ = std::max(max_, us);
    const double x = std::log10(std::max(us, 1e-3)) + 3.0;  // 1 ns -> 0
    const auto b = static_cast<std::size_t>(std::clamp(x * kPerDecade, 0.0, double(kBins - 1)));
    ++bins_[b];
  }
  [[nodiscard]] double Median() const {
    if (n_ == 0) return 0;
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < kBins; ++b) {
      seen += bins_[b];
      if (2 * seen >= n_) return std::pow(10.0, (static_cast<double>(b) + 0.5) / kPerDecade - 3.0);
    }
    return max_;
  }
  [[nodiscard]] double Mean() const { return n_ ? sum_ / static_cast<double>(n_) : 0.0; }
  [[nodiscard]] double Max() const { return max_; }

 private:
  static constexpr std::size_t kPerDecade = 1000, kBins = 9 * kPerDecade;
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t n_ = 0;
  double sum_ = 0, max_ = 0;
};

int Fail(const std::string& message) {
  std::fprintf(stderr, "octoguard: %s\n", message.c_str());
  return 2;
}

// A scene given where the trace belongs, or the other way round.
std::string OrderHint(const std::string& scene_path, const std::string& message) {
  if (scene_path.size() > 4 && scene_path.substr(scene_path.size() - 4) == ".csv" &&
      message.find("line 1, column 1") != std::string::npos)
    return " (this looks like a CSV trace: the order is `octoguard run SCENE.json TRACE.csv`)";
  return "";
}

// A primitive name as part of a file name: letters, digits, '-', '.' and '_' kept.
std::string FileSafe(const std::string& name) {
  std::string s;
  for (const char c : name) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '_') ? c : '_';
  return s.substr(0, 80);
}

}  // namespace

int RunTrace(const RunOptions& o) {
  auto scene = LoadScene(o.scene);
  if (!scene) return Fail(scene.error().message + OrderHint(o.scene, scene.error().message));
  MonitorOptions mo;
  mo.strategy = ParseStrategy(o.index).value();
  if (o.clock == "steady") mo.clock = SteadyMonitorClock();
  auto monitor = Monitor::Create(scene.value(), mo);
  if (!monitor) return Fail(monitor.error().message);
  Monitor& m = monitor.value();
  auto reader = TraceReader::Open(o.trace, m.JointNames(), m.MovableObjects());
  if (!reader) return Fail(reader.error().message);
  TraceReader& t = reader.value();
  std::unique_ptr<ReplayRecorder> recorder;
  if (!o.view.empty()) {
    if (!ReplayPagesAvailable())
      return Fail("--view: this build has no three.js to inline (Debian's libjs-three: run scripts/setup.sh, then cmake again)");
    recorder = std::make_unique<ReplayRecorder>(m, scene.value().timing.cycle_s);
  }
  const bool json = o.format == "jsonl";
  const double cycle_s = scene.value().timing.cycle_s;

  TraceRow row;
  std::vector<ObjectPose> poses(t.object_ids().size());
  std::map<MonitorEventKind, long> counts;
  long first_cycle = -1;
  double first_time = 0;
  std::string first;
  StreamHash hash;
  TimeHistogram times;
  std::size_t cycles = 0;
  double t0 = 0;
  long overlapping_at_start = 0;
  // --pictures: the pairs of the previous cycle, to picture each new one once.
  std::vector<std::pair<int, int>> previous, current;
  long pictures = 0;
  constexpr long kMaxPictures = 1000;
  if (!o.pictures.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.pictures, ec);
    if (ec) return Fail(o.pictures + ": cannot make the folder: " + ec.message());
  }
  for (;;) {
    auto more = t.Next(&row);
    if (!more) return Fail(more.error().message);
    if (!more.value()) break;
    PosesOfRow(t, row, &poses);
    const auto start = std::chrono::steady_clock::now();
    const CycleReport r = m.Step(row.joints, poses, t.has_time() ? row.time_s : Monitor::kNoTime);
    times.Add(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
    if (recorder) recorder->Record(r);
    if (cycles == 0) t0 = t.has_time() ? row.time_s : 0.0;
    ++cycles;
    // The time of this cycle: the trace's own stamp, else cycles of the scene's period.
    const double now_s = t.has_time() ? row.time_s : static_cast<double>(r.cycle) * cycle_s;
    bool stop = false;
    for (const MonitorEvent& e : r.events) {
      ++counts[e.kind];
      hash.Update(FormatEventRecord(m, r.cycle, e));
      hash.Update("\n");
      if (!o.quiet && !o.view_only)
        std::printf("%s\n", json ? FormatEventJson(m, r.cycle, e).c_str() : FormatEventText(m, r.cycle, e).c_str());
      if (e.kind == MonitorEventKind::kImminentCollision && first_cycle < 0) {
        first_cycle = static_cast<long>(r.cycle);
        first_time = now_s;
        first = m.PrimitiveName(e.a) + " <-> " + m.PrimitiveName(e.b);
        if (o.stop_at_first) stop = true;
      }
      if (r.cycle == 0 && e.kind == MonitorEventKind::kImminentCollision && e.distance_m <= 0) ++overlapping_at_start;
    }
    if (!o.pictures.empty()) {
      current.clear();
      for (const MonitorEvent& e : r.events)
        if (e.kind == MonitorEventKind::kImminentCollision) current.emplace_back(e.a, e.b);
      for (const auto& [a, b] : current) {
        if (std::find(previous.begin(), previous.end(), std::pair{a, b}) != previous.end()) continue;
        if (pictures == kMaxPictures) {
          std::fprintf(stderr, "octoguard: note: %ld pictures written; no more are (--pictures)\n", kMaxPictures);
          ++pictures;
        }
        if (pictures >= kMaxPictures) break;
        ++pictures;
        Picture pic = PictureOfMonitor(m, scene.value(), &r, false, a, b);
        pic.title = "cycle " + std::to_string(r.cycle) + ": imminent collision " + m.PrimitiveName(a) + " <-> " + m.PrimitiveName(b);
        pic.subtitle = o.scene + ", " + o.trace + " (the first cycle of this pair)";
        const std::string file = o.pictures + "/cycle-" + std::to_string(r.cycle) + "-" + FileSafe(m.PrimitiveName(a)) + "--" +
                                 FileSafe(m.PrimitiveName(b)) + ".svg";
        if (!WriteWhole(file, RenderSvg(pic))) return Fail(file + ": cannot write the picture");
      }
      std::swap(previous, current);
    }
    if (r.cycle == 0 && overlapping_at_start > 0)
      std::fprintf(stderr,
                   "octoguard: note: %ld incompatible pair%s already overlap%s in the first pose (gap <= 0 m, the "
                   "imminent-collision events of cycle 0). Parts that touch by design (a gripper and its flange, a box "
                   "on a table) belong in the scene's \"compatible\" list; `octoguard check %s` lists the pairs that "
                   "collide in every sampled configuration.\n",
                   overlapping_at_start, overlapping_at_start == 1 ? "" : "s", overlapping_at_start == 1 ? "s" : "",
                   o.scene.c_str());
    if (stop) break;
  }
  if (recorder) {
    const ReplayPage page = recorder->Finish(o.trace + " through " + o.scene, o.scene + ", " + o.trace + ":");
    const std::string html = RenderReplayHtml(page);
    if (!WriteWhole(o.view, html)) return Fail(o.view + ": cannot write the replay page");
    std::fprintf(o.view_only ? stdout : stderr, "octoguard: replay page %s: %zu of %zu cycles, %zu events, %.1f MB\n",
                 o.view.c_str(), page.frames.size(), static_cast<std::size_t>(page.cycles), page.events.size(),
                 static_cast<double>(html.size()) / 1e6);
    if (o.view_only) return 0;
  }
  const TreeStats st = m.index().Stats();
  const SafetyBudget& b = m.Budget();
  const long collisions = counts[MonitorEventKind::kImminentCollision];
  const long faults = counts[MonitorEventKind::kSpeedBound] + counts[MonitorEventKind::kInputFault] +
                      counts[MonitorEventKind::kOutsideWorkspace] + counts[MonitorEventKind::kIndexBudget] +
                      counts[MonitorEventKind::kDeadline];
  char hash_text[17];
  std::snprintf(hash_text, sizeof hash_text, "%016llx", static_cast<unsigned long long>(hash.value()));
  if (json) {
    nlohmann::ordered_json j;
    j["summary"] = true;
    j["cycles"] = cycles;
    j["index"] = o.index;
    j["imminent_collision"] = collisions;
    j["speed_bound"] = counts[MonitorEventKind::kSpeedBound];
    j["input_fault"] = counts[MonitorEventKind::kInputFault];
    j["outside_workspace"] = counts[MonitorEventKind::kOutsideWorkspace];
    j["index_budget"] = counts[MonitorEventKind::kIndexBudget];
    j["deadline"] = counts[MonitorEventKind::kDeadline];
    j["first_collision_cycle"] = first_cycle;
    j["first_collision_time_s"] = first_cycle >= 0 ? nlohmann::ordered_json(first_time) : nlohmann::ordered_json();
    j["first_collision"] = first;
    j["trace_start_s"] = t0;
    j["cycle_us_mean"] = times.Mean();
    j["cycle_us_median"] = times.Median();
    j["cycle_us_max"] = times.Max();
    j["nodes"] = st.nodes;
    j["leaves"] = st.leaves;
    j["depth"] = st.depth;
    j["empty_leaves"] = st.empty_leaves;
    j["buffer_m"] = b.buffer_m;
    j["min_edge_m"] = b.min_edge_m;
    j["speed_min_edge_m"] = b.speed_min_edge_m;
    j["report_hash"] = hash_text;
    std::printf("%s\n", j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace).c_str());
  } else {
    std::printf("summary: %zu cycles of %s through the %s index\n", cycles, EscapeLine(o.trace).c_str(), o.index.c_str());
    std::printf("  events: imminent-collision %ld, speed-bound %ld, input-fault %ld, outside-workspace %ld, index-budget %ld, "
                "deadline %ld\n",
                collisions, counts[MonitorEventKind::kSpeedBound], counts[MonitorEventKind::kInputFault],
                counts[MonitorEventKind::kOutsideWorkspace], counts[MonitorEventKind::kIndexBudget],
                counts[MonitorEventKind::kDeadline]);
    if (first_cycle >= 0)
      std::printf("  first imminent collision: cycle %ld (t = %.3f s%s): %s\n", first_cycle, first_time,
                  t.has_time() ? ", the trace's time" : " from the first row", EscapeLine(first).c_str());
    else
      std::printf("  first imminent collision: none\n");
    std::printf("  cycle time: mean %.2f us, median %.2f us, max %.2f us (wall clock, this machine)\n", times.Mean(),
                times.Median(), times.Max());
    std::printf("  index now: %d nodes, %d leaves, depth %d, %d empty leaves, %.2f primitives per non-empty leaf, "
                "%.2f leaves per primitive\n",
                st.nodes, st.leaves, st.depth, st.empty_leaves, st.mean_prims_per_nonempty_leaf, st.mean_leaves_per_prim);
    std::printf("  safety buffer %.5f m (%s), minimum node edge %.5f m", b.buffer_m,
                scene.value().buffer_m ? "fixed" : "derived", b.min_edge_m);
    if (b.min_edge_m > b.speed_min_edge_m) std::printf(" (raised from %.5f m to fit the node budget)", b.speed_min_edge_m);
    std::printf(", speed bound %.4f m/s\n", b.max_speed_mps);
    std::printf("  report hash %s\n", hash_text);
  }
  if (std::fflush(stdout) != 0 || std::ferror(stdout))
    return Fail(std::string("writing the report failed: ") + std::strerror(errno));
  return (collisions > 0 || faults > 0) ? 1 : 0;
}

}  // namespace octoguard::cli
