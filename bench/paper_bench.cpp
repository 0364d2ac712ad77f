// The benchmark suite: the paper's Section V on its own workspace (cycle time
// per strategy, the structure, Figs. 4-6, the ablation), the peers (FCL,
// Bullet) on the same scenes after checking they report the same pairs, the
// crowded cell and its slopes, and heap allocations per cycle. Writes
// Markdown to stdout (scripts/bench.sh puts it in docs/benchmarks.md) and,
// with --data DIR, the plot data. Not a test: it asserts nothing about time;
// every ratio on the page comes from this one run.
//
//   octoguard_bench SCENARIO_DIR [--reps R] [--data DIR] [--shares FILE] [--quick]
//   octoguard_bench SCENARIO_DIR --profile | --profile-moving | --profile-crowded   (the octree alone, for callgrind)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <new>
#include <string>
#include <unistd.h>
#include <vector>

#include "octoguard/core/monitor.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/trace.h"
#include "peer.h"
#include "octoguard/io/timing.h"
#include "scenes.h"
#include "support/counting_new.h"

using namespace octoguard;
using namespace octoguard::bench;
using Clock = std::chrono::steady_clock;

namespace {

// A scene the benchmark cannot set up is a bug in the benchmark: say which.
octoguard::Monitor MustCreate(const octoguard::Scene& scene, const octoguard::MonitorOptions& mo = {}) {
  auto m = octoguard::Monitor::Create(scene, mo);
  if (!m) {
    std::fprintf(stderr, "octoguard_bench: %s\n", m.error().message.c_str());
    std::exit(2);
  }
  return std::move(m).value();
}

}  // namespace

namespace {

std::string g_out;  // the page body; the summary is printed before it
std::string g_worst_table;  // the worst cycle per workload, printed after the summaries
std::string g_timing_table;  // the bound's predicted worst cycle against the measured one, per workload
void Out(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
void Out(const char* fmt, ...) {
  // Sized to the text: a fixed buffer cut the agreement table at 4 KiB.
  va_list ap, again;
  va_start(ap, fmt);
  va_copy(again, ap);
  const int n = std::vsnprintf(nullptr, 0, fmt, ap);
  va_end(ap);
  std::string buf(static_cast<std::size_t>(std::max(n, 0)), '\0');
  std::vsnprintf(buf.data(), buf.size() + 1, fmt, again);
  va_end(again);
  g_out += buf;
}

struct Times {
  std::vector<double> us;  // every timed cycle
  long allocations = 0;
  long cycles = 0;
  Counters counters;
  double Mean() const {
    double s = 0;
    for (double x : us) s += x;
    return us.empty() ? 0 : s / static_cast<double>(us.size());
  }
  double Quantile(double q) {
    std::sort(us.begin(), us.end());
    return us.empty() ? 0 : us[std::min(us.size() - 1, static_cast<std::size_t>(q * static_cast<double>(us.size())))];
  }
};

long Allocs() { return octoguard::testing::AllocationCount().load(); }

// The monitor over each motion, `reps` timed repetitions after one warm-up,
// a fresh monitor for each (a jump back to row 0 would be a speed event).
// The timing loop every method shares: `reps` timed repetitions after one
// warm-up, a fresh instance per motion (a jump back to row 0 would be a speed
// event). step(instance, row of m) runs one cycle and returns its counters;
// foreign(instance) counts allocations made outside operator new.
template <typename Make, typename StepFn, typename Foreign>
Times MeasureCycles(const std::vector<Motion>& motions, int reps, Make make, StepFn step, Foreign foreign) {
  Times t;
  for (int rep = 0; rep <= reps; ++rep)
    for (const Motion& m : motions) {
      auto x = make();
      for (std::size_t row = 0; row < m.q.size(); ++row) {
        const long a0 = Allocs() + foreign(x);
        const auto t0 = Clock::now();
        const Counters c = step(x, m, row);
        const auto t1 = Clock::now();
        const long a1 = Allocs() + foreign(x);  // before the bookkeeping below allocates
        if (rep > 0) {
          t.us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
          t.allocations += a1 - a0;
          ++t.cycles;
          t.counters.Add(c);
        }
      }
    }
  return t;
}

Times MeasureMonitor(const Scene& scene, const MonitorOptions& mo, const std::vector<Motion>& motions, int reps) {
  return MeasureCycles(
      motions, reps, [&] { return MustCreate(scene, mo); },
      [](Monitor& mon, const Motion& m, std::size_t row) { return mon.Step(m.q[row], {}, m.time_s[row]).counters; },
      [](const Monitor&) { return 0L; });
}

using PeerFactory = std::unique_ptr<Peer> (*)(const PeerScene&);

struct PeerKind {
  const char* name;
  PeerFactory make;
};
std::vector<PeerKind> Peers() {
  std::vector<PeerKind> p;
#ifdef OCTOGUARD_HAVE_FCL
  p.push_back({"FCL", &MakeFclPeer});
#endif
#ifdef OCTOGUARD_HAVE_BULLET
  p.push_back({"Bullet", &MakeBulletPeer});
#endif
  return p;
}

Times MeasurePeer(const PeerScene& ps, PeerFactory make, const std::vector<Motion>& motions, int reps) {
  return MeasureCycles(
      motions, reps, [&] { return make(ps); },
      [](std::unique_ptr<Peer>& peer, const Motion& m, std::size_t row) {
        peer->Step(m.q[row]);
        return Counters{};
      },
      [](const std::unique_ptr<Peer>& peer) { return peer->ForeignAllocations(); });
}

// Runs the monitor and a peer side by side over the motions and compares
// their pairs cycle by cycle. A disagreement is "at the boundary" when the
// pair's distance (extended shapes, octoguard's estimate) is within 1 um of 0.
struct Agreement {
  long cycles = 0, identical = 0, pairs = 0, only_octoguard = 0, only_peer = 0, boundary = 0;
  double worst_m = 0;  // largest |distance| of a disagreeing pair
  bool Same() const { return only_octoguard == 0 && only_peer == 0; }
};

Agreement Compare(const Scene& scene, const PeerScene& ps, PeerFactory make, const std::vector<Motion>& motions) {
  Agreement ag;
  std::vector<std::pair<int, int>> mine;
  for (const Motion& m : motions) {
    auto mon = MustCreate(scene);
    auto peer = make(ps);
    const double buffer = mon.Budget().buffer_m;
    for (std::size_t row = 0; row < m.q.size(); ++row) {
      const CycleReport r = mon.Step(m.q[row], {}, m.time_s[row]);
      peer->Step(m.q[row]);
      mine.clear();
      for (const MonitorEvent& e : r.events)
        if (e.kind == MonitorEventKind::kImminentCollision) mine.emplace_back(e.a, e.b);
      std::sort(mine.begin(), mine.end());
      const auto theirs = peer->Pairs();
      ++ag.cycles;
      ag.pairs += static_cast<long>(mine.size());
      if (std::equal(mine.begin(), mine.end(), theirs.begin(), theirs.end())) {
        ++ag.identical;
        continue;
      }
      std::vector<std::pair<int, int>> a_only, b_only;
      std::set_difference(mine.begin(), mine.end(), theirs.begin(), theirs.end(), std::back_inserter(a_only));
      std::set_difference(theirs.begin(), theirs.end(), mine.begin(), mine.end(), std::back_inserter(b_only));
      ag.only_octoguard += static_cast<long>(a_only.size());
      ag.only_peer += static_cast<long>(b_only.size());
      for (const auto* v : {&a_only, &b_only})
        for (const auto& [a, b] : *v) {
          const double ext = (ps.moving_row[a] >= 0 ? buffer : 0) + (ps.moving_row[b] >= 0 ? buffer : 0);
          const double d = Distance(mon.ShapeOf(a), mon.ShapeOf(b)) - ext;
          ag.worst_m = std::max(ag.worst_m, std::abs(d));
          if (std::abs(d) <= 1e-6) ++ag.boundary;
        }
    }
  }
  return ag;
}

std::string Machine() {
  std::string cpu = "unknown CPU";
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  long mem_kb = 0;
  std::ifstream mi("/proc/meminfo");
  for (std::string line; std::getline(mi, line);)
    if (line.rfind("MemTotal:", 0) == 0) mem_kb = std::atol(line.c_str() + 9);
  char b[512];
  std::snprintf(b, sizeof b, "%s, %u hardware threads, %.0f GiB, a shared virtual machine; g++ %d.%d release build (-O3), one thread",
                cpu.c_str(), std::max(1u, static_cast<unsigned>(sysconf(_SC_NPROCESSORS_ONLN))),
                static_cast<double>(mem_kb) / (1024.0 * 1024.0), __GNUC__, __GNUC_MINOR__);
  return b;
}

// Least-squares slope of y against x.
double Slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  const double den = n * sxx - sx * sx;
  return den == 0 ? 0 : (n * sxy - sx * sy) / den;
}

std::FILE* OpenData(const std::string& dir, const std::string& name) {
  if (dir.empty()) return nullptr;
  return std::fopen((dir + "/" + name).c_str(), "w");
}

// One row of a scene's comparison: every method's mean, plus agreement.
struct SceneResult {
  std::map<std::string, double> mean_us;  // method -> mean cycle time
  std::map<std::string, double> median_us, p99_us, p999_us, max_us, allocs;
  std::map<std::string, double> worst_us;  // max over cycles of the cycle's fastest round (filters interrupts)
  std::map<std::string, double> worst_steady_us;  // the same without each motion's first cycle (initial placement)
  std::map<std::string, Agreement> agreement;  // peer -> agreement
};

// Imminent pairs per cycle, as the peers' comparison counted them (any
// peer: they agree pair for pair, or the last section says where not).
double PairsPerCycle(const SceneResult& r) {
  double ppc = 0;
  for (const auto& [peer, ag] : r.agreement) ppc = ag.cycles ? static_cast<double>(ag.pairs) / static_cast<double>(ag.cycles) : 0.0;
  return ppc;
}

struct Method {
  std::string name;
  bool is_peer;
  MonitorOptions mo;
  PeerFactory make;
};

std::vector<Method> Methods(bool with_rebuild) {
  std::vector<Method> ms;
  for (Strategy s : kAllStrategies) {
    if (!with_rebuild && (s == Strategy::kRebuild || s == Strategy::kReinsert)) continue;
    MonitorOptions mo;
    mo.strategy = s;
    ms.push_back({ToString(s), false, mo, nullptr});
  }
  for (const PeerKind& p : Peers()) ms.push_back({p.name, true, {}, p.make});
  return ms;
}

// Every method in rounds: each round runs each method once (a warm-up pass,
// then a timed pass), so that a burst of load on this shared machine hits
// all methods alike. The mean reported is the median over rounds of each
// round's mean; the quantiles pool every timed cycle.
SceneResult RunScene(const Scene& scene, const std::vector<Motion>& motions, int reps, bool with_rebuild,
                     Times* octree_times = nullptr) {
  SceneResult res;
  auto probe = MustCreate(scene);
  const PeerScene ps = MakePeerScene(scene, probe);
  std::vector<Method> ms;
  for (const Method& m : Methods(with_rebuild)) {
    if (m.is_peer && !ps.unsupported.empty()) continue;
    if (m.is_peer) res.agreement[m.name] = Compare(scene, ps, m.make, motions);
    ms.push_back(m);
  }
  std::map<std::string, Times> pooled;
  std::map<std::string, std::vector<double>> round_means;
  std::map<std::string, std::vector<double>> fastest;  // per cycle, the fastest round
  for (int round = 0; round < reps; ++round)
    for (const Method& m : ms) {
      const Times t = m.is_peer ? MeasurePeer(ps, m.make, motions, 1) : MeasureMonitor(scene, m.mo, motions, 1);
      Times& p = pooled[m.name];
      p.us.insert(p.us.end(), t.us.begin(), t.us.end());
      p.allocations += t.allocations;
      p.cycles += t.cycles;
      p.counters.Add(t.counters);
      round_means[m.name].push_back(t.Mean());
      std::vector<double>& f = fastest[m.name];
      if (f.empty()) f = t.us;
      for (std::size_t i = 0; i < f.size() && i < t.us.size(); ++i) f[i] = std::min(f[i], t.us[i]);
    }
  for (const Method& m : ms) {
    Times& t = pooled[m.name];
    std::vector<double>& rm = round_means[m.name];
    std::sort(rm.begin(), rm.end());
    res.mean_us[m.name] = rm.size() % 2 ? rm[rm.size() / 2] : 0.5 * (rm[rm.size() / 2 - 1] + rm[rm.size() / 2]);
    res.median_us[m.name] = t.Quantile(0.5);
    res.p99_us[m.name] = t.Quantile(0.99);
    res.p999_us[m.name] = t.Quantile(0.999);
    res.max_us[m.name] = t.Quantile(1.0);
    res.worst_us[m.name] = fastest[m.name].empty() ? 0 : *std::max_element(fastest[m.name].begin(), fastest[m.name].end());
    double steady = 0;
    std::size_t start = 0;
    for (const Motion& mo : motions) {
      for (std::size_t i = start + 1; i < start + mo.q.size() && i < fastest[m.name].size(); ++i) steady = std::max(steady, fastest[m.name][i]);
      start += mo.q.size();
    }
    res.worst_steady_us[m.name] = steady;
    res.allocs[m.name] = static_cast<double>(t.allocations) / static_cast<double>(std::max(1L, t.cycles));
    if (m.name == "octree" && octree_times) *octree_times = t;
  }
  return res;
}

// Monitor variants (a scene and options each) in interleaved rounds, like
// RunScene: the median over rounds of each variant's round mean.
struct Variant {
  Scene scene;
  MonitorOptions options;
};
std::vector<double> RunVariants(const std::vector<Variant>& vs, const std::vector<Motion>& motions, int reps) {
  std::vector<std::vector<double>> means(vs.size());
  for (int round = 0; round < reps; ++round)
    for (std::size_t i = 0; i < vs.size(); ++i) means[i].push_back(MeasureMonitor(vs[i].scene, vs[i].options, motions, 1).Mean());
  std::vector<double> out;
  for (auto& m : means) {
    std::sort(m.begin(), m.end());
    out.push_back(m.size() % 2 ? m[m.size() / 2] : 0.5 * (m[m.size() / 2 - 1] + m[m.size() / 2]));
  }
  return out;
}

long g_compared = 0, g_different = 0;  // scenes x peers compared, and those not the same

// The agreement rows of one scene (for the last section), counted in g_compared.
std::string AgreementRows(const std::string& what, const SceneResult& r) {
  std::string rows;
  for (const auto& [peer, ag] : r.agreement) {
    ++g_compared;
    if (!ag.Same()) ++g_different;
    char b[512];
    std::snprintf(b, sizeof b, "| %s | %s | %ld | %ld | %ld | %ld | %ld | %ld | %.2g | %s |\n", what.c_str(), peer.c_str(), ag.cycles,
                  ag.identical, ag.pairs, ag.only_octoguard, ag.only_peer, ag.boundary, ag.worst_m,
                  ag.Same() ? "same pairs" : (ag.boundary == ag.only_octoguard + ag.only_peer ? "boundary only" : "DIFFERENT"));
    rows += b;
  }
  return rows;
}

// One line of plot data: x, then every method's mean.
void DataRow(std::FILE* f, int x, const std::vector<Method>& ms, SceneResult& r) {
  if (!f) return;
  std::fprintf(f, "%d", x);
  for (const Method& m : ms) std::fprintf(f, " %.4f", r.mean_us[m.name]);
  std::fprintf(f, "\n");
}

// A Markdown table header: the leading columns, one "<method> us" column per
// method, the trailing columns (each given as "| a | b |" fragments).
void MethodTableHeader(const std::vector<std::string>& lead, const std::vector<Method>& ms, const std::vector<std::string>& tail) {
  Out("|");
  for (const std::string& c : lead) Out(" %s |", c.c_str());
  for (const Method& m : ms) Out(" %s us |", m.name.c_str());
  for (const std::string& c : tail) Out(" %s |", c.c_str());
  Out("\n|");
  for (std::size_t i = 0; i < lead.size() + ms.size() + tail.size(); ++i) Out("---|");
  Out("\n");
}

// A plot data file whose first line names the columns (gnuplot's columnhead).
std::FILE* OpenDataWithHeader(const std::string& dir, const std::string& name, const char* x, const std::vector<Method>& ms) {
  std::FILE* f = OpenData(dir, name);
  if (!f) return nullptr;
  std::fprintf(f, "%s", x);
  for (const Method& m : ms) std::fprintf(f, " %s", m.name.c_str());
  std::fprintf(f, "\n");
  return f;
}

const char* kAgreementHeader =
    "| scene | peer | cycles | identical cycles | octoguard pairs | only octoguard | only peer | at boundary (1 um) | worst "
    "abs distance m | verdict |\n|---|---|---|---|---|---|---|---|---|---|\n";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: octoguard_bench SCENARIO_DIR [--reps R] [--data DIR] [--shares FILE] [--quick] | --profile\n");
    return 2;
  }
  const std::string dir = argv[1];
  int reps = 5;
  std::string data_dir, shares_file;
  bool quick = false, profile = false, profile_crowded = false, profile_moving = false;
  int diagnose_family = -1;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--reps" && i + 1 < argc) reps = std::max(1, std::atoi(argv[++i]));
    else if (a == "--data" && i + 1 < argc) data_dir = argv[++i];
    else if (a == "--shares" && i + 1 < argc) shares_file = argv[++i];
    else if (a == "--quick") quick = true;
    else if (a == "--profile") profile = true;
    else if (a == "--profile-crowded") profile_crowded = true;
    else if (a == "--profile-moving") profile = profile_moving = true;
    else if (a == "--diagnose-family" && i + 1 < argc) diagnose_family = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "octoguard_bench: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  auto scene_r = LoadScene(dir + "/scene.json");
  if (!scene_r) {
    std::fprintf(stderr, "octoguard_bench: %s\n", scene_r.error().message.c_str());
    return 2;
  }
  const Scene scene = scene_r.value();
  auto probe = MustCreate(scene);
  std::vector<Trace> traces;
  std::vector<Motion> tasks;
  for (const char* name : {"task1", "task2", "task3"}) {
    auto t = LoadTrace(dir + "/" + name + ".csv", probe.JointNames(), probe.MovableObjects());
    if (!t) {
      std::fprintf(stderr, "octoguard_bench: %s\n", t.error().message.c_str());
      return 2;
    }
    traces.push_back(t.value());
    tasks.push_back(FromTrace(t.value()));
  }
  if (profile) {  // what callgrind measures: the octree over the three tasks, twice
    long pairs = 0;
    for (int rep = 0; rep < 2; ++rep)
      for (const Motion& task : tasks) {
        const Motion m = profile_moving ? Dithered(task) : task;
        auto mon = MustCreate(scene);
        for (std::size_t row = 0; row < m.q.size(); ++row) pairs += static_cast<long>(mon.Step(m.q[row], {}, m.time_s[row]).events.size());
      }
    std::printf("profile: %ld events\n", pairs);
    return 0;
  }
  if (diagnose_family >= 0) {  // one scene of the overlap family: the structure and the work per cycle
    const Scene sc = OverlapFamilyScene(static_cast<std::uint32_t>(diagnose_family));
    const Motion mm = AllJointsMoving(sc, 200, 1.0, 0.9, 0.61);
    for (Strategy st : {Strategy::kOctree, Strategy::kNaive, Strategy::kGrid}) {
      MonitorOptions mo;
      mo.strategy = st;
      auto mon = MustCreate(sc, mo);
      Counters total;
      const auto t0 = std::chrono::steady_clock::now();
      for (std::size_t row = 0; row < mm.q.size(); ++row) total.Add(mon.Step(mm.q[row], {}, mm.time_s[row]).counters);
      const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / static_cast<double>(mm.q.size());
      const TreeStats ts = mon.index().Stats();
      const double c = static_cast<double>(mm.q.size());
      std::printf("%s: %.2f us/cycle; primitives %d, nodes %d, leaves %d, depth %d, leaves/prim %.2f, prims/leaf %.2f, N %d, "
                  "min edge %.4f m; per cycle: prim-node %.1f, prim-prim %.1f, neighbours %.1f, splits %.2f, merges %.2f, "
                  "reinsertions %.2f\n",
                  ToString(st), us, mon.index().NumPrimitives(), ts.nodes, ts.leaves, ts.depth, ts.mean_leaves_per_prim,
                  ts.mean_prims_per_nonempty_leaf, sc.split_threshold, mon.index().Config().min_edge_m,
                  static_cast<double>(total.prim_node_tests) / c, static_cast<double>(total.prim_prim_tests) / c,
                  static_cast<double>(total.neighbours) / c, static_cast<double>(total.splits) / c,
                  static_cast<double>(total.merges) / c, static_cast<double>(total.reinsertions) / c);
    }
    return 0;
  }
  if (profile_crowded) {  // the crowded cell, 1 000 spread statics, 400 cycles
    const Scene sc = CrowdedScene(scene, 4, 1000, Placement::kSpread, 8000u);
    const Motion mm = Dithered(CrowdedMotion({traces[0], traces[2]}, 4, 400));
    auto mon = MustCreate(sc);
    long events = 0;
    for (std::size_t row = 0; row < mm.q.size(); ++row) events += static_cast<long>(mon.Step(mm.q[row], {}, mm.time_s[row]).events.size());
    std::printf("profile: %ld events\n", events);
    return 0;
  }
  const int sub = std::max(1, reps / 2);

  // 1. The paper's workspace: every strategy and peer.
  Times octree_paper;
  SceneResult paper = RunScene(scene, tasks, reps, true, &octree_paper);
  Out("## Cycle time per strategy and peer, the paper's workspace (35 primitives), tasks 1-3\n\n");
  Out("Each row is `Monitor::Step` (or the peer's cycle): forward kinematics, the update, the collision check, over "
      "the 3 150 cycles of tasks 1-3. %d rounds; each round runs every method once to warm up and once timed, so a burst "
      "of load on this shared machine hits all alike. *mean* is the median over rounds of the round's mean; the "
      "quantiles pool every timed cycle.\n\n", reps);
  Out("| method | mean us | median us | p99 us | p99.9 us | max us | worst cycle us (after the first) | vs octree (mean) | allocations/cycle |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const Method& m : Methods(true)) {
    if (!paper.mean_us.count(m.name)) continue;
    Out("| %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f (%.2f) | %.2f | %.3f |\n", m.name.c_str(), paper.mean_us[m.name], paper.median_us[m.name],
        paper.p99_us[m.name], paper.p999_us[m.name], paper.max_us[m.name], paper.worst_us[m.name], paper.worst_steady_us[m.name],
        paper.mean_us[m.name] / paper.mean_us["octree"], paper.allocs[m.name]);
  }
  Out("\n*max* is the slowest timed cycle of any round; on this shared virtual machine it is set by interrupts and "
      "preemption (every method shows tens of microseconds). *worst cycle* is the slowest cycle after taking, for each "
      "cycle, its fastest round: the cost of the most expensive cycle itself.\n");
  {
    const double c = static_cast<double>(octree_paper.cycles);
    Out("\nPer cycle the octree made %.1f primitive-primitive tests and %.1f primitive-node tests.\n",
        static_cast<double>(octree_paper.counters.prim_prim_tests) / c, static_cast<double>(octree_paper.counters.prim_node_tests) / c);
  }
  Out("\n### Per task\n\n| task | cycles | method | mean us | median us | p99 us | p99.9 us | max us | worst cycle us |\n|---|---|---|---|---|---|---|---|---|\n");
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    SceneResult r = RunScene(scene, {tasks[k]}, reps, true);
    for (const Method& m : Methods(true)) {
      if (!r.mean_us.count(m.name)) continue;
      Out("| task%zu | %zu | %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |\n", k + 1, tasks[k].q.size(), m.name.c_str(), r.mean_us[m.name],
          r.median_us[m.name], r.p99_us[m.name], r.p999_us[m.name], r.max_us[m.name], r.worst_us[m.name]);
    }
  }

  // 1b. Every link moving every cycle.
  std::vector<Motion> dithered;
  for (const Motion& m : tasks) dithered.push_back(Dithered(m));
  SceneResult paper_moving = RunScene(scene, dithered, reps, true);
  Out("\n### Every link moving every cycle\n\nIn the paper's tasks most links stand still in most cycles (one arm waits "
      "while the other works), and octoguard carries the pairs of an unchanged primitive instead of retesting it "
      "(`carry_unchanged`). The same tasks with every joint offset by +-1 nrad on alternate cycles make every link "
      "change every cycle (all but each arm's first link, a capsule on its own joint axis, which a turn about that "
      "axis leaves unchanged), which defeats that; this is the cost when both arms move.\n\n"
      "| method | mean us | median us | p99 us | p99.9 us | max us | worst cycle us (after the first) | vs octree (mean) | allocations/cycle |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const Method& m : Methods(true)) {
    if (!paper_moving.mean_us.count(m.name)) continue;
    Out("| %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f (%.2f) | %.2f | %.3f |\n", m.name.c_str(), paper_moving.mean_us[m.name],
        paper_moving.median_us[m.name], paper_moving.p99_us[m.name], paper_moving.p999_us[m.name], paper_moving.max_us[m.name],
        paper_moving.worst_us[m.name], paper_moving.worst_steady_us[m.name], paper_moving.mean_us[m.name] / paper_moving.mean_us["octree"], paper_moving.allocs[m.name]);
  }

  // 1c. Both arms in continuous motion at 90 % of the speed bound.
  const Motion synthetic = AllJointsMoving(scene, quick ? 600 : 3000, 0.5, 0.9, 1.3);
  SceneResult paper_synth = RunScene(scene, {synthetic}, reps, true);
  Out("\n### Both arms in continuous motion\n\nA synthetic motion: every joint of both arms on a sine of 0.5 rad "
      "amplitude, the joint speeds split so that no point moves faster than 90 %% of the speed bound, %zu cycles. It "
      "checks that the dithered tasks above stand for real motion.\n\n"
      "| method | mean us | median us | p99 us | p99.9 us | max us | worst cycle us (after the first) | vs octree (mean) | allocations/cycle |\n|---|---|---|---|---|---|---|---|---|\n",
      synthetic.q.size());
  for (const Method& m : Methods(true)) {
    if (!paper_synth.mean_us.count(m.name)) continue;
    Out("| %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f (%.2f) | %.2f | %.3f |\n", m.name.c_str(), paper_synth.mean_us[m.name],
        paper_synth.median_us[m.name], paper_synth.p99_us[m.name], paper_synth.p999_us[m.name], paper_synth.max_us[m.name],
        paper_synth.worst_us[m.name], paper_synth.worst_steady_us[m.name], paper_synth.mean_us[m.name] / paper_synth.mean_us["octree"],
        paper_synth.allocs[m.name]);
  }

  // 2. Agreement with the peers, before any peer time is believed.
  std::string agreement = kAgreementHeader;
  agreement += AgreementRows("paper workspace, tasks 1-3", paper);
  agreement += AgreementRows("paper workspace, tasks 1-3, every link moving", paper_moving);
  agreement += AgreementRows("paper workspace, both arms in continuous motion", paper_synth);

  // 3. Structure.
  {
    const TreeStats st = probe.index().Stats();
    std::vector<Primitive> prims, no_floor;
    for (int id = 0; id < probe.index().NumPrimitives(); ++id) {
      prims.push_back(probe.index().Shape(id));
      if (probe.PrimitiveName(id) != "floor") no_floor.push_back(probe.index().Shape(id));
    }
    const long region = static_cast<long>(RegionOctreeLeafCount(prims, scene.origin_m, scene.edge_m, 1.2 * 0.0254));
    const long region_nf = static_cast<long>(RegionOctreeLeafCount(no_floor, scene.origin_m, scene.edge_m, 1.2 * 0.0254));
    long changes = 0, cycles = 0;
    for (const Motion& m : tasks) {
      auto mm = MustCreate(scene);
      for (std::size_t row = 0; row < m.q.size(); ++row) {
        const CycleReport r = mm.Step(m.q[row], {}, m.time_s[row]);
        changes += static_cast<long>(r.counters.splits + r.counters.merges);
        ++cycles;
      }
    }
    Out("\n## The structure, beside the paper's\n\n| quantity | octoguard | paper |\n|---|---|---|\n");
    Out("| initial nodes / leaves | %d / %d | 33 / 29 |\n", st.nodes, st.leaves);
    Out("| depth below the root | %d | 2 |\n", st.depth);
    Out("| empty leaves | %d | 15 |\n", st.empty_leaves);
    Out("| mean primitives per non-empty leaf (N = %d) | %.2f | about 5 (N = 10) |\n", scene.split_threshold,
        st.mean_prims_per_nonempty_leaf);
    Out("| mean leaves per primitive | %.2f | about 2 |\n", st.mean_leaves_per_prim);
    Out("| cycles per split or merge (tasks 1-3) | %s | about 600 |\n",
        changes ? std::to_string(cycles / changes).c_str() : "no split or merge");
    Out("| region octree leaves at 1.2 in | %ld (%ld without the 6 m x 6 m floor) | about 30 000 |\n", region, region_nf);
    Out("\nThe root is an 8 m cube (the paper's 250 in = 6.35 m rounded up to a power of two), so the first split is "
        "at 4 m rather than 3.2 m; the minimum node edge is 31.25 mm (the paper: 1.95 in = 49.5 mm).\n");
  }

  // 4. Fig. 4: N.
  Out("\n## Cycle time against N (the paper's Fig. 4), octree, tasks 1-3 with every link moving\n\n![Fig. 4](bench/fig4.svg)\n\n| N | mean us | vs N = 10 |\n|---|---|---|\n");
  {
    const std::vector<int> ns = {1, 2, 3, 5, 7, 10, 15, 20, 30, 40};
    std::vector<Variant> vs;
    for (int n : ns) {
      vs.push_back({scene, {}});
      vs.back().scene.split_threshold = n;
    }
    // N = 1 and 2 are slow (thousands of leaves): fewer rounds for the whole sweep.
    const std::vector<double> means = RunVariants(vs, dithered, std::max(1, sub / 2));
    std::vector<std::pair<int, double>> rows;
    double at10 = 0;
    for (std::size_t i = 0; i < ns.size(); ++i) {
      if (ns[i] == 10) at10 = means[i];
      rows.emplace_back(ns[i], means[i]);
    }
    std::FILE* f = OpenData(data_dir, "fig4.dat");
    for (const auto& [n, mean] : rows) {
      Out("| %d | %.2f | %.2f |\n", n, mean, mean / at10);
      if (f) std::fprintf(f, "%d %.4f\n", n, mean);
    }
    if (f) std::fclose(f);
  }

  // 5. Fig. 5: primitives added near the arms.
  double crossover = -1;
  Out("\n## Octree against naive as primitives are added near the arms (the paper's Fig. 5), task 3 with every link moving\n\n"
      "The paper's two arms and the front table top (15 primitives), then small static spheres and boxes placed within "
      "the arms' reach, up to 600 primitives in all.\n\n![Fig. 5](bench/fig5.svg)\n\n");
  {
    std::vector<Method> ms = Methods(false);
    MethodTableHeader({"primitives"}, ms, {"naive / octree", "pairs/cycle"});
    std::FILE* f = OpenDataWithHeader(data_dir, "fig5.dat", "primitives", ms);
    Motion task3 = dithered[2];
    if (quick) {
      task3.q.resize(400);
      task3.time_s.resize(400);
    }
    for (int total : {15, 20, 25, 35, 50, 75, 100, 150, 200, 300, 400, 600}) {
      const Scene sc = NearArmsScene(scene, total, 5000u + static_cast<std::uint32_t>(total));
      SceneResult r = RunScene(sc, {task3}, sub, false);
      long pairs = 0;
      {
        auto mon = MustCreate(sc);
        for (std::size_t row = 0; row < task3.q.size(); ++row) pairs += static_cast<long>(mon.Step(task3.q[row], {}, task3.time_s[row]).events.size());
      }
      Out("| %d |", total);
      for (const Method& m : ms) Out(" %.2f |", r.mean_us[m.name]);
      const double ratio = r.mean_us["naive"] / r.mean_us["octree"];
      Out(" %.2f | %.1f |\n", ratio, static_cast<double>(pairs) / static_cast<double>(task3.q.size()));
      if (crossover < 0 && ratio > 1) crossover = total;
      if (crossover >= 0 && ratio <= 1) crossover = -1;  // the crossover is where it stays ahead
      DataRow(f, total, ms, r);
      agreement += AgreementRows("Fig. 5, " + std::to_string(total) + " primitives, task 3", r);
    }
    if (f) std::fclose(f);
    Out("\nCrossover: %s.\n", crossover > 0 ? ("the octree is ahead of naive from " + std::to_string(static_cast<int>(crossover)) +
                                             " primitives on").c_str()
                                           : "the octree does not stay ahead of naive in this range");
  }

  // 6. Fig. 6: G.
  Out("\n## The grid against G (the paper's Fig. 6), tasks 1-3 with every link moving\n\n![Fig. 6](bench/fig6.svg)\n\n| G | mean us | vs octree |\n|---|---|---|\n");
  {
    std::FILE* f = OpenData(data_dir, "fig6.dat");
    const std::vector<int> gs = {4, 8, 16, 32, 64, 128};
    std::vector<Variant> vs = {{scene, {}}};  // the octree, in the same rounds
    for (int g : gs) {
      MonitorOptions mo;
      mo.strategy = Strategy::kGrid;
      mo.grid_cells = g;
      vs.push_back({scene, mo});
    }
    const std::vector<double> means = RunVariants(vs, dithered, sub);
    for (std::size_t i = 0; i < gs.size(); ++i) {
      Out("| %d | %.2f | %.2f |\n", gs[i], means[i + 1], means[i + 1] / means[0]);
      if (f) std::fprintf(f, "%d %.4f %.4f\n", gs[i], means[i + 1], means[0]);
    }
    if (f) std::fclose(f);
  }

  // 7. Ablation.
  Out("\n## Ablation: each optimization off (octree, tasks 1-3)\n\n| switched off | mean us, as recorded | change | mean us, every link moving | change | the paper's saving from it |\n|---|---|---|---|---|---|\n");
  {
    struct Ab {
      const char* name;
      bool Optimizations::*flag;
      const char* paper;
    };
    const std::vector<Ab> abs = {Ab{"redundant-test elimination", &Optimizations::redundant_test_elimination, "4 %"},
                                 Ab{"direction filter", &Optimizations::direction_filter, "8 %"},
                                 Ab{"inside-node check", &Optimizations::inside_node_check, "13 %"},
                                 Ab{"bounding-box prefilter", &Optimizations::bbox_prefilter, "80 %"},
                                 Ab{"carrying unchanged primitives' pairs", &Optimizations::carry_unchanged, "(not in the paper)"}};
    std::vector<Variant> vs = {{scene, {}}};
    for (const Ab& ab : abs) {
      MonitorOptions mo;
      mo.optimizations.*ab.flag = false;
      vs.push_back({scene, mo});
    }
    const std::vector<double> rec = RunVariants(vs, tasks, reps), mov = RunVariants(vs, dithered, reps);
    for (std::size_t i = 0; i < abs.size(); ++i)
      Out("| %s | %.2f | %+.1f %% | %.2f | %+.1f %% | %s |\n", abs[i].name, rec[i + 1], 100.0 * (rec[i + 1] - rec[0]) / rec[0],
          mov[i + 1], 100.0 * (mov[i + 1] - mov[0]) / mov[0], abs[i].paper);
    Out("| (none: all on) | %.2f | - | %.2f | - | - |\n", rec[0], mov[0]);
  }

  // 8. The crowded cell.
  const int crowded_cycles = quick ? 150 : 400;
  std::vector<Trace> long_tasks = {traces[0], traces[2]};
  std::map<std::string, std::map<int, SceneResult>> crowded;  // placement -> statics -> result
  const std::vector<int> static_counts = quick ? std::vector<int>{0, 1000, 10000} : std::vector<int>{0, 1000, 2500, 5000, 10000};
  Out("\n## The crowded cell: 8 arms (56 moving links) and static primitives\n\n"
      "Layout: %s. Each pair replays task 1 or task 3 of the paper (pair k starts 97 k rows late), with the +-1 nrad "
      "dither so that every link changes every cycle (the worst case for octoguard), %d cycles, %d "
      "rounds. Static primitives are spheres and boxes of 2-6 cm, *spread* through the workspace but at least "
      "0.15 m beyond every arm's reach, or *packed* within the arms' reach.\n\n![statics](bench/statics.svg)\n\n",
      CrowdedLayout().c_str(), crowded_cycles, sub);
  {
    const Motion motion = Dithered(CrowdedMotion(long_tasks, 4, crowded_cycles));
    std::vector<Method> ms = Methods(false);
    MethodTableHeader({"placement", "statics"}, ms, {"pairs/cycle", "FCL / octree", "Bullet / octree"});
    for (Placement pl : {Placement::kSpread, Placement::kPacked}) {
      std::FILE* f = OpenDataWithHeader(data_dir, std::string("statics_") + ToString(pl) + ".dat", "statics", ms);
      for (int n : static_counts) {
        if (pl == Placement::kPacked && n == 0) {
          crowded[ToString(pl)][0] = crowded["spread"][0];
        } else {
          const Scene sc = CrowdedScene(scene, 4, n, pl, 7000u + static_cast<std::uint32_t>(n));
          crowded[ToString(pl)][n] = RunScene(sc, {motion}, sub, false);
        }
        SceneResult& r = crowded[ToString(pl)][n];
        Out("| %s | %d |", ToString(pl), n);
        for (const Method& m : ms) Out(" %.2f |", r.mean_us[m.name]);
        Out(" %.1f | %.2f | %.2f |\n", PairsPerCycle(r), r.mean_us["FCL"] / r.mean_us["octree"],
            r.mean_us["Bullet"] / r.mean_us["octree"]);
        DataRow(f, n, ms, r);
        agreement += AgreementRows(std::string("crowded, ") + ToString(pl) + ", " + std::to_string(n) + " statics", r);
      }
      if (f) std::fclose(f);
    }
    Out("\nSlope of the mean cycle time in static primitives (least squares over the rows above, us per 1 000 statics):\n\n"
        "| method | spread | packed |\n|---|---|---|\n");
    for (const Method& m : ms) {
      std::vector<double> x, ys, yp;
      for (int n : static_counts) {
        x.push_back(n / 1000.0);
        ys.push_back(crowded["spread"][n].mean_us[m.name]);
        yp.push_back(crowded["packed"][n].mean_us[m.name]);
      }
      Out("| %s | %.3f | %.3f |\n", m.name.c_str(), Slope(x, ys), Slope(x, yp));
    }
    // Moving primitives: 1-4 pairs of arms, 1 000 spread statics.
    Out("\nCycle time against moving primitives (1-4 pairs of arms, 14-56 moving links, 1 000 spread statics):\n\n"
        "![moving](bench/moving.svg)\n\n");
    MethodTableHeader({"moving links"}, ms, {});
    std::FILE* f = OpenDataWithHeader(data_dir, "moving.dat", "moving_links", ms);
    std::map<std::string, std::vector<double>> ym;
    std::vector<double> xm;
    for (int pairs = 1; pairs <= 4; ++pairs) {
      const Scene sc = CrowdedScene(scene, pairs, 1000, Placement::kSpread, 8000u);
      const Motion mm = Dithered(CrowdedMotion(long_tasks, pairs, crowded_cycles));
      SceneResult r = RunScene(sc, {mm}, sub, false);
      xm.push_back(14.0 * pairs);
      Out("| %d |", 14 * pairs);
      for (const Method& m : ms) {
        Out(" %.2f |", r.mean_us[m.name]);
        ym[m.name].push_back(r.mean_us[m.name]);
      }
      Out("\n");
      DataRow(f, 14 * pairs, ms, r);
      agreement += AgreementRows("crowded, " + std::to_string(14 * pairs) + " moving links, 1000 statics", r);
    }
    if (f) std::fclose(f);
    Out("\nSlope in moving links (us per moving link):");
    for (const Method& m : ms) Out(" %s %.3f;", m.name.c_str(), Slope(xm, ym[m.name]));
    Out("\n");
  }

  // 8b. Users' cells with overlaps: a seeded family of random
  // multi-arm cells, octree against naive, as a user would run them.
  const int family = quick ? 40 : 200;
  std::vector<double> family_ratio, family_old_ratio;
  int family_worst_seed = -1, family_refused = 0;
  double family_worst = 0, family_old_worst = 0;
  {
    const int fam_cycles = quick ? 60 : 200;
    std::vector<std::pair<double, int>> by_ratio;
    for (int k = 0; k < family; ++k) {
      const Scene sc = OverlapFamilyScene(static_cast<std::uint32_t>(k));
      auto created = Monitor::Create(sc);
      if (!created) {
        ++family_refused;
        continue;
      }
      const Motion mm = AllJointsMoving(sc, fam_cycles, 1.0, 0.9, 0.61);
      MonitorOptions oct, nai, old;
      nai.strategy = Strategy::kNaive;
      old.optimizations.split_must_pay = false;
      const std::vector<double> t = RunVariants({{sc, oct}, {sc, nai}, {sc, old}}, {mm}, std::max(1, sub / 2 + 1));
      const double ratio = t[0] / t[1];
      family_ratio.push_back(ratio);
      family_old_ratio.push_back(t[2] / t[1]);
      family_old_worst = std::max(family_old_worst, t[2] / t[1]);
      by_ratio.emplace_back(ratio, k);
      if (ratio > family_worst) {
        family_worst = ratio;
        family_worst_seed = k;
      }
    }
    std::sort(family_ratio.begin(), family_ratio.end());
    std::sort(family_old_ratio.begin(), family_old_ratio.end());
    std::sort(by_ratio.rbegin(), by_ratio.rend());
    const auto qv = [](const std::vector<double>& v, double f) {
      return v.empty() ? 0.0 : v[static_cast<std::size_t>(f * static_cast<double>(v.size() - 1))];
    };
    const auto q = [&](double f) { return qv(family_ratio, f); };
    const auto qp = [&](double f) { return qv(family_old_ratio, f); };
    Out("\n## Users' cells with overlaps: a family of %d random cells, octree against naive\n\n"
        "`OverlapFamilyScene(seed)` for seeds 0-%d (`bench/scenes.cpp`): 1-4 arms of 3-7 capsule links whose "
        "consecutive links overlap at every joint, 5-30 static boxes, capsules and spheres near the arms (a third "
        "overlapping the one before, some at an arm's base), cycles of 1-10 ms, N = 2, 4 or 10 by the seed; every "
        "joint in continuous motion at 90 %% of the speed bound, %d cycles, octree and naive in interleaved rounds. "
        "The ratio is the octree's mean cycle over naive's (below 1: the octree is faster).%s\n\n"
        "The octree runs with the paying split rule (rule (d) of `docs/architecture.md`, the default: "
        "`Optimizations::split_must_pay`, a moving membership weighing `moving_membership_weight` = 20 pairs); the "
        "third column is the octree under the rule without (d) (`split_must_pay = false`, the default before this "
        "family was measured), in the same rounds.\n\n"
        "| quantile over scenes | octree / naive | octree without rule (d) / naive |\n|---|---|---|\n| best | %.2f | %.2f |\n"
        "| 10 %% | %.2f | %.2f |\n| median | %.2f | %.2f |\n"
        "| 90 %% | %.2f | %.2f |\n| worst | %.2f (seed %d) | %.2f |\n\nThe five slowest scenes (default rule), relative to naive:\n\n"
        "| seed | arms | links | statics | N | cycle ms | octree / naive |\n|---|---|---|---|---|---|---|\n",
        family, family - 1, fam_cycles,
        family_refused ? (" " + std::to_string(family_refused) + " scenes were refused at set-up and are not counted.").c_str() : "",
        q(0), qp(0), q(0.1), qp(0.1), q(0.5), qp(0.5), q(0.9), qp(0.9), family_worst, family_worst_seed, qp(1.0));
    for (std::size_t i = 0; i < by_ratio.size() && i < 5; ++i) {
      const Scene sc = OverlapFamilyScene(static_cast<std::uint32_t>(by_ratio[i].second));
      std::size_t links = 0;
      for (const auto& r : sc.robots) links += r.links.size();
      Out("| %d | %zu | %zu | %zu | %d | %.0f | %.2f |\n", by_ratio[i].second, sc.robots.size(), links, sc.objects.size(),
          sc.split_threshold, 1000 * sc.timing.cycle_s, by_ratio[i].first);
    }
  }

  // 8c. Scaling: 2 to 64 arms in one cell.
  std::map<std::string, double> scaling_slope;
  {
    const std::vector<int> arm_counts = quick ? std::vector<int>{2, 8, 32} : std::vector<int>{2, 4, 8, 16, 32, 64};
    const int sc_cycles = quick ? 40 : 150;
    Out("\n## Scaling: 2 to 64 arms in one cell\n\n`ScalingScene(arms)`: copies of the paper's left arm (7 links) on a "
        "square grid 1.6 m apart in a 32 m root, every joint in continuous motion at 90 %% of the speed bound, %d "
        "cycles, %d rounds; up to %d moving links. No peer result covered this yet.\n\n![scaling](bench/scaling.svg)\n\n",
        sc_cycles, sub, 7 * arm_counts.back());
    std::vector<Method> ms = Methods(false);
    MethodTableHeader({"arms", "moving links"}, ms, {});
    std::FILE* f = OpenDataWithHeader(data_dir, "scaling.dat", "moving_links", ms);
    std::map<std::string, std::vector<double>> ys;
    std::vector<double> xs;
    for (int arms : arm_counts) {
      const Scene sc = ScalingScene(scene, arms);
      const Motion mm = AllJointsMoving(sc, sc_cycles, 0.5, 0.9, 0.37);
      SceneResult r = RunScene(sc, {mm}, sub, false);
      xs.push_back(7.0 * arms);
      Out("| %d | %d |", arms, 7 * arms);
      for (const Method& m : ms) {
        Out(" %.2f |", r.mean_us[m.name]);
        ys[m.name].push_back(r.mean_us[m.name]);
      }
      Out("\n");
      DataRow(f, 7 * arms, ms, r);
      agreement += AgreementRows("scaling, " + std::to_string(arms) + " arms", r);
    }
    if (f) std::fclose(f);
    Out("\nSlope of the mean cycle in moving links (least squares, us per moving link):\n\n| method | us per moving link |\n|---|---|\n");
    for (const Method& m : ms) {
      scaling_slope[m.name] = Slope(xs, ys[m.name]);
      Out("| %s | %.4f |\n", m.name.c_str(), scaling_slope[m.name]);
    }
  }

  // 8d. The paying split rule's weight: W, a moving membership against a
  // pair, swept on the workloads it trades between.
  {
    const std::vector<int> weights = {1, 5, 10, 20, 40};
    const int fam = quick ? 20 : 60, fam_cycles = quick ? 60 : 120, wc = quick ? 60 : 150;
    Out("\n## The paying split rule's weight\n\nRule (d) weighs a moving primitive's membership as W candidate pairs "
        "(`Optimizations::moving_membership_weight`). Each row is one W, in the same rounds as the others: the family of "
        "users' cells (seeds 0-%d, %d cycles; octree / naive), the scaling cell with 32 arms, the crowded cell with 5 000 "
        "packed statics and the paper's tasks with every link moving (octree mean cycle). The rule without (d) is the "
        "last row. The default is W = 20.\n\n"
        "| W | family median | family worst | scaling, 32 arms us | crowded, 5 000 packed us | paper, every link moving us |\n"
        "|---|---|---|---|---|---|\n", fam - 1, fam_cycles);
    std::vector<MonitorOptions> opts;
    for (int w : weights) {
      MonitorOptions o;
      o.optimizations.moving_membership_weight = w;
      opts.push_back(o);
    }
    MonitorOptions without;
    without.optimizations.split_must_pay = false;
    opts.push_back(without);
    MonitorOptions nai;
    nai.strategy = Strategy::kNaive;
    std::vector<std::vector<double>> fam_ratio(opts.size());
    for (int k = 0; k < fam; ++k) {
      const Scene sc = OverlapFamilyScene(static_cast<std::uint32_t>(k));
      if (!Monitor::Create(sc)) continue;
      const Motion mm = AllJointsMoving(sc, fam_cycles, 1.0, 0.9, 0.61);
      std::vector<Variant> vs;
      for (const MonitorOptions& o : opts) vs.push_back({sc, o});
      vs.push_back({sc, nai});
      const std::vector<double> t = RunVariants(vs, {mm}, std::max(1, sub / 2 + 1));
      for (std::size_t i = 0; i < opts.size(); ++i) fam_ratio[i].push_back(t[i] / t.back());
    }
    const Scene sc32 = ScalingScene(scene, 32);
    const Motion m32 = AllJointsMoving(sc32, wc, 0.5, 0.9, 0.37);
    const Scene packed = CrowdedScene(scene, 4, 5000, Placement::kPacked, 7000u + 5000u);
    const Motion mp = Dithered(CrowdedMotion(long_tasks, 4, quick ? 60 : 150));
    std::vector<Variant> v32, vp, vpaper;
    for (const MonitorOptions& o : opts) {
      v32.push_back({sc32, o});
      vp.push_back({packed, o});
      vpaper.push_back({scene, o});
    }
    const std::vector<double> t32 = RunVariants(v32, {m32}, sub), tp = RunVariants(vp, {mp}, sub),
                              tpaper = RunVariants(vpaper, dithered, sub);
    for (std::size_t i = 0; i < opts.size(); ++i) {
      std::vector<double>& r = fam_ratio[i];
      std::sort(r.begin(), r.end());
      const std::string label = i < weights.size() ? std::to_string(weights[i]) + (weights[i] == 20 ? " (default)" : "")
                                                   : std::string("without (d)");
      Out("| %s | %.2f | %.2f | %.2f | %.2f | %.2f |\n", label.c_str(), r.empty() ? 0.0 : r[r.size() / 2],
          r.empty() ? 0.0 : r.back(), t32[i], tp[i], tpaper[i]);
    }
    // Which W is best in each column (this run; the differences between
    // neighbouring weights are often within the machine's noise).
    const auto best = [&](auto value) {
      std::size_t b = 0;
      for (std::size_t i = 1; i < weights.size(); ++i)
        if (value(i) < value(b)) b = i;
      return weights[b];
    };
    Out("\nLowest in this run: family median at W = %d, family worst at W = %d, scaling at W = %d, crowded at W = %d, "
        "paper at W = %d.\n",
        best([&](std::size_t i) { return fam_ratio[i].empty() ? 0.0 : fam_ratio[i][fam_ratio[i].size() / 2]; }),
        best([&](std::size_t i) { return fam_ratio[i].empty() ? 0.0 : fam_ratio[i].back(); }),
        best([&](std::size_t i) { return t32[i]; }), best([&](std::size_t i) { return tp[i]; }),
        best([&](std::size_t i) { return tpaper[i]; }));
  }

  // 9. Allocations.
  Out("\n## Heap allocations per cycle\n\nCounted by replacing `operator new` in the benchmark (and, for Bullet, its "
      "`btAlignedAllocSetCustom` hook), over every timed cycle.\n\n| scene | ");
  {
    std::vector<Method> ms = Methods(true);
    for (const Method& m : ms) Out("%s | ", m.name.c_str());
    Out("\n|---|");
    for (std::size_t i = 0; i < ms.size(); ++i) Out("---|");
    Out("\n| paper workspace |");
    for (const Method& m : ms) Out(" %s |", paper.allocs.count(m.name) ? std::to_string(paper.allocs[m.name]).substr(0, 6).c_str() : "-");
    for (const char* pl : {"spread", "packed"}) {
      SceneResult& r = crowded[pl][static_counts.back()];
      Out("\n| crowded, %s, %d statics |", pl, static_counts.back());
      for (const Method& m : ms) Out(" %s |", r.allocs.count(m.name) ? std::to_string(r.allocs[m.name]).substr(0, 6).c_str() : "-");
    }
    Out("\n");
  }

  // 10. Time shares (from callgrind, written by scripts/bench.sh), and a
  // measured cross-check: forward kinematics and the primitive poses alone.
  if (!shares_file.empty()) {
    std::ifstream in(shares_file);
    std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    Out("\n%s", s.c_str());
  }
  {
    std::vector<Primitive> shapes(static_cast<std::size_t>(probe.index().NumPrimitives()));
    std::vector<double> means;
    for (int round = 0; round < reps; ++round) {
      PeerKinematics kin(scene);
      double sum = 0;
      long n = 0;
      for (const Motion& m : dithered)
        for (const auto& q : m.q) {
          const auto t0 = Clock::now();
          kin.Update(q);
          std::size_t i = 0;
          for (std::size_t r = 0; r < scene.robots.size(); ++r)
            for (std::size_t l = 1; l < scene.robots[r].links.size(); ++l)
              for (const LinkPrimitive& lp : scene.robots[r].links[l].primitives)
                shapes[i++] = Transformed(lp.shape_L, kin.X_WL(static_cast<int>(r), static_cast<int>(l)));
          const auto t1 = Clock::now();
          sum += std::chrono::duration<double, std::micro>(t1 - t0).count();
          ++n;
        }
      means.push_back(sum / static_cast<double>(n));
    }
    std::sort(means.begin(), means.end());
    const double fk = means[means.size() / 2];
    Out("\nMeasured, not counted: forward kinematics and the primitive poses alone (the same `Forward` and "
        "`Transformed`, every link moving) take %.2f us per cycle, %.0f %% of the octree's mean cycle with every link "
        "moving (%.2f us).\n", fk, 100.0 * fk / paper_moving.mean_us["octree"], paper_moving.mean_us["octree"]);
  }

  Out("\n## Do the peers report the same pairs?\n\nBefore a peer's time is shown, the monitor and the peer run side by side "
      "on the same samples and their pairs are compared cycle by cycle. A pair only one of them reports is *at the "
      "boundary* when the distance between its extended shapes is within 1 um of zero (the peers' GJK has a tolerance; "
      "octoguard reports a pair whose certified lower bound reaches the buffer).\n\n%s", agreement.c_str());

  // The page: summary first.
  std::printf("# Benchmarks\n\nGenerated by `scripts/bench.sh` (`octoguard_bench scenarios/paper --reps %d%s`); every number "
              "on this page comes from one run.\n\n", reps, quick ? " --quick" : "");
  std::printf("Machine: %s. Wall-clock time per cycle, measured with `steady_clock` around each call; the first repetition "
              "warms up and is not counted. The machine is shared and noisy: compare ratios within this page, not across "
              "runs.\n\n", Machine().c_str());
  // The targets, by workload: one table, every row measured in this run.
  std::printf("## Targets by workload\n\nEach row is one workload's target, measured in this run. A missed target's "
              "factor is how far it is from the target: measured / target for times, target / measured for ratios. Rows "
              "in parentheses are reported for reference, without a target.\n\n"
              "| workload | target | measured | verdict |\n|---|---|---|---|\n");
  auto verdict = [](bool ok, double by) {
    char b[64];
    if (ok) return std::string("met");
    std::snprintf(b, sizeof b, "missed (x%.1f)", by);
    return std::string(b);
  };
  // A ratio of means against a target that it must reach.
  const auto ratio_row = [&](const char* workload, const char* what, double x, double target) {
    std::printf("| %s | %s / octree >= %.1f | %.2f | %s |\n", workload, what, target, x, verdict(x >= target, target / x).c_str());
  };
  // Worst cycle after the first against the workload's mean.
  const auto worst_mean_row = [&](const char* workload, SceneResult& r, double target) {
    const double x = r.worst_steady_us["octree"] / r.mean_us["octree"];
    std::printf("| %s | worst cycle / mean <= %.0f | %.1f (worst %.2f us, mean %.2f us) | %s |\n", workload, target, x,
                r.worst_steady_us["octree"], r.mean_us["octree"], verdict(x <= target, x / target).c_str());
  };
  {
    const char* w = "paper, tasks as recorded";
    SceneResult& r = paper;
    std::printf("| %s | median cycle about 1 us (at most 1.5 us) | %.2f us (p99 %.2f us) | %s |\n", w, r.median_us["octree"],
                r.p99_us["octree"], verdict(r.median_us["octree"] <= 1.5, r.median_us["octree"] / 1.0).c_str());
    std::printf("| %s | worst cycle under 10 us | %.2f us (raw max %.2f us, naive's %.2f us: interrupts) | %s |\n", w,
                r.worst_us["octree"], r.max_us["octree"], r.max_us["naive"],
                verdict(r.worst_us["octree"] < 10, r.worst_us["octree"] / 10).c_str());
    if (r.mean_us.count("FCL")) ratio_row(w, "FCL", r.mean_us["FCL"] / r.mean_us["octree"], 5);
    ratio_row(w, "naive", r.mean_us["naive"] / r.mean_us["octree"], 1.0);
    if (r.mean_us.count("Bullet"))
      std::printf("| (%s) | (Bullet / octree) | %.2f | - |\n", w, r.mean_us["Bullet"] / r.mean_us["octree"]);
    worst_mean_row(w, r, 2);
  }
  {
    const char* w = "paper, every link moving";
    SceneResult& r = paper_moving;
    std::printf("| %s | median cycle <= 1 us | %.2f us (p99 %.2f us) | %s |\n", w, r.median_us["octree"], r.p99_us["octree"],
                verdict(r.median_us["octree"] <= 1.0, r.median_us["octree"] / 1.0).c_str());
    std::printf("| %s | worst cycle under 10 us | %.2f us (raw max %.2f us, naive's %.2f us: interrupts) | %s |\n", w,
                r.worst_us["octree"], r.max_us["octree"], r.max_us["naive"],
                verdict(r.worst_us["octree"] < 10, r.worst_us["octree"] / 10).c_str());
    ratio_row(w, "naive", r.mean_us["naive"] / r.mean_us["octree"], 1.5);
    if (r.mean_us.count("FCL")) ratio_row(w, "FCL", r.mean_us["FCL"] / r.mean_us["octree"], 5);
    if (r.mean_us.count("Bullet")) ratio_row(w, "Bullet", r.mean_us["Bullet"] / r.mean_us["octree"], 3);
    worst_mean_row(w, r, 2);
  }
  {
    const char* w = "paper, both arms in continuous motion";
    SceneResult& r = paper_synth;
    worst_mean_row(w, r, 2);
    if (r.mean_us.count("FCL"))
      std::printf("| (%s) | (median; FCL, Bullet and naive / octree) | %.2f us; %.2f, %.2f, %.2f | - |\n", w, r.median_us["octree"],
                  r.mean_us["FCL"] / r.mean_us["octree"],
                  r.mean_us.count("Bullet") ? r.mean_us["Bullet"] / r.mean_us["octree"] : 0.0,
                  r.mean_us["naive"] / r.mean_us["octree"]);
  }
  std::printf("| primitives added near the arms (Fig. 5), every link moving | ahead of naive from at most 15 primitives | %s | %s |\n",
              crossover > 0 ? ("from " + std::to_string(static_cast<int>(crossover)) + " primitives").c_str() : "not ahead up to 600",
              crossover > 0 && crossover <= 15 ? "met" : "missed");
  for (const char* pl : {"spread", "packed"}) {
    SceneResult& r = crowded[pl][static_counts.back()];
    const std::string w = "crowded, " + std::to_string(static_counts.back()) + " statics " + pl + ", every link moving";
    for (const char* peer : {"FCL", "Bullet"})
      if (r.mean_us.count(peer)) ratio_row(w.c_str(), peer, r.mean_us[peer] / r.mean_us["octree"], 3);
    worst_mean_row(w.c_str(), r, 3);
  }
  {
    const double c0 = crowded["spread"][0].mean_us["octree"], c1 = crowded["spread"][static_counts.back()].mean_us["octree"];
    std::printf("| crowded, 0 to %d statics spread | nearly flat in far statics (at most +25 %%) | %.2f us at 0, %.2f us at %d (%+.0f %%) | %s |\n",
                static_counts.back(), c0, c1, static_counts.back(), 100 * (c1 - c0) / c0, c1 <= 1.25 * c0 ? "met" : "missed");
  }
  {
    double worst = 0;
    std::string where;
    const auto consider = [&](const std::string& name, SceneResult& r) {
      if (r.worst_steady_us["octree"] > worst) {
        worst = r.worst_steady_us["octree"];
        where = name;
      }
    };
    consider("paper, as recorded", paper);
    consider("paper, every link moving", paper_moving);
    consider("paper, continuous motion", paper_synth);
    for (const char* pl : {"spread", "packed"})
      for (auto& [n, r] : crowded[pl]) consider(std::string("crowded, ") + pl + ", " + std::to_string(n) + " statics", r);
    std::printf("| (every workload) | (the slowest cycle after the first) | %.2f us (%s) | - |\n", worst, where.c_str());
    // Where the worst cycle comes from: per workload, the worst cycle beside
    // the mean, and the peers' worst on the same cycles (the appended table).
    std::string t =
        "\n### The worst cycle per workload\n\nThe slowest cycle after the first (the fastest round of each cycle), per workload and "
        "method, beside the octree's mean. Where the worst cycle is a small multiple of the mean and the peers' worst grows alike, "
        "the worst cycle is the workload's own cost (the pairs it reports), not a stall of the structure.\n\n"
        "| workload | pairs/cycle | octree mean us | octree worst us | worst / mean | naive worst us | FCL worst us | Bullet worst us |\n"
        "|---|---|---|---|---|---|---|---|\n";
    const auto row = [&](const std::string& name, SceneResult& r) {
      char buf[400];
      const auto w = [&](const char* m) {
        char v[32] = "-";
        if (r.worst_steady_us.count(m)) std::snprintf(v, sizeof v, "%.2f", r.worst_steady_us[m]);
        return std::string(v);
      };
      std::snprintf(buf, sizeof buf, "| %s | %.1f | %.2f | %.2f | %.1f | %s | %s | %s |\n", name.c_str(), PairsPerCycle(r),
                    r.mean_us["octree"], r.worst_steady_us["octree"], r.worst_steady_us["octree"] / r.mean_us["octree"], w("naive").c_str(),
                    w("FCL").c_str(), w("Bullet").c_str());
      t += buf;
    };
    row("paper, as recorded", paper);
    row("paper, every link moving", paper_moving);
    row("paper, continuous motion", paper_synth);
    for (const char* pl : {"spread", "packed"})
      for (auto& [n, r] : crowded[pl])
        if (n > 0 || std::string(pl) == "spread") row(std::string("crowded, ") + pl + ", " + std::to_string(n) + " statics", r);
    g_worst_table = t;
  }
  {
    // Timing evidence (proofs/work-bound.md, docs/safety-buffer.md): per
    // workload, the cost model t <= t0 + c W fitted over its cycles, and the
    // bound's prediction beside the measured worst cycle.
    std::string t =
        "\n### The work bound's predicted worst cycle against the measured one\n\nPer workload, the octree with the "
        "default options: the fixed cost *t0* (the cheapest cycle), the largest cost *c* of a work unit above it (a "
        "counted operation, or a joint or moving primitive), each fitted over the workload's cycles after the first "
        "(each cycle's fastest of 3 rounds), as `octoguard budget` fits them. *predicted, per cycle* is the largest "
        "`t0 + c W` with `W` the bound of the cycle's own inputs; *predicted, scene* uses the scene's bound "
        "(`Index::SceneWork`), the compute budget it implies; *scene bound* is its work units. Every prediction is at "
        "least the measured worst cycle.\n\n"
        "| workload | t0 us | c ns | measured mean us | measured worst us | predicted, per cycle us | predicted, scene us | "
        "scene bound (work units) | prediction >= worst |\n|---|---|---|---|---|---|---|---|---|\n";
    const auto rows_of = [](const std::vector<Motion>& ms) {
      std::vector<std::vector<std::vector<double>>> out;
      for (const Motion& m : ms) out.push_back(m.q);
      return out;
    };
    const auto row = [&](const std::string& name, const Scene& sc, const std::vector<Motion>& ms) {
      const TimingModel tm = CalibrateTiming(sc, MonitorOptions{}, rows_of(ms), 3);
      char buf[512];
      std::snprintf(buf, sizeof buf, "| %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.0f | %llu | %s |\n", name.c_str(),
                    tm.fixed_s * 1e6, tm.cost_per_unit_s * 1e9, tm.mean_s * 1e6, tm.worst_s * 1e6,
                    tm.predicted_step_s * 1e6, tm.predicted_scene_s * 1e6,
                    static_cast<unsigned long long>(tm.scene_bound.Total() + tm.fixed_units),
                    tm.predicted_step_s >= tm.worst_s && tm.predicted_scene_s >= tm.worst_s ? "yes" : "NO");
      t += buf;
    };
    row("paper, as recorded", scene, tasks);
    row("paper, every link moving", scene, dithered);
    row("paper, continuous motion", scene, {synthetic});
    const Motion cm = Dithered(CrowdedMotion(long_tasks, 4, crowded_cycles));
    for (Placement pl : {Placement::kSpread, Placement::kPacked})
      row(std::string("crowded, ") + ToString(pl) + ", 1000 statics", CrowdedScene(scene, 4, 1000, pl, 7000u + 1000u), {cm});
    for (std::uint32_t seed : {0u, 71u}) {
      const Scene sc = OverlapFamilyScene(seed);
      if (Monitor::Create(sc).ok()) row("users' cell, seed " + std::to_string(seed), sc, {AllJointsMoving(sc, 200, 1.0, 0.9, 0.61)});
    }
    g_timing_table = t;
  }
  if (!family_ratio.empty()) {
    const double med = family_ratio[family_ratio.size() / 2];
    const std::string w = "users' cells with overlaps (" + std::to_string(family_ratio.size()) + " seeded scenes)";
    std::printf("| %s | octree / naive mean cycle, median <= 0.8 | %.2f | %s |\n", w.c_str(), med,
                verdict(med <= 0.8, med / 0.8).c_str());
    std::printf("| %s | octree / naive mean cycle, worst scene <= 1.2 | %.2f (seed %d) | %s |\n", w.c_str(), family_worst,
                family_worst_seed, verdict(family_worst <= 1.2, family_worst / 1.2).c_str());
    const double pmed = family_old_ratio[family_old_ratio.size() / 2];
    std::printf("| (%s) | (the same under the split rule without (d): median, worst) | %.2f, %.2f | - |\n", w.c_str(), pmed,
                family_old_worst);
  }
  std::printf("| (scaling, 2 to 64 arms) | (slope per moving link) | octoguard %.4f us, FCL %s us, Bullet %s us | - |\n",
              scaling_slope["octree"],
              scaling_slope.count("FCL") ? std::to_string(scaling_slope["FCL"]).substr(0, 6).c_str() : "-",
              scaling_slope.count("Bullet") ? std::to_string(scaling_slope["Bullet"]).substr(0, 6).c_str() : "-");
  std::printf("| every workload | the peers report the same pairs | %ld of %ld scene-peer comparisons identical in every cycle | %s |\n",
              g_compared - g_different, g_compared, g_different == 0 ? "met" : "differences listed");
  std::printf("| paper and crowded, 10 000 spread | no allocation in a steady-state cycle | %.3f (paper), %.3f (crowded) | %s |\n\n",
              paper.allocs["octree"], crowded["spread"][static_counts.back()].allocs["octree"],
              paper.allocs["octree"] == 0 && crowded["spread"][static_counts.back()].allocs["octree"] == 0 ? "met" : "missed");
  std::printf("The instructions per cycle are in *Where the octree's cycle goes (callgrind)* below, with each phase's "
              "share.\n\n");
  std::fputs(g_worst_table.c_str(), stdout);
  std::fputs(g_timing_table.c_str(), stdout);
  std::fputs("\n", stdout);
  std::fputs(g_out.c_str(), stdout);
  return 0;
}
