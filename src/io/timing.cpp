// The cost model of include/octoguard/io/timing.h.
#include "octoguard/io/timing.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace octoguard {

std::uint64_t WorkUnits(const Counters& c, std::uint64_t fixed) noexcept {
  return c.prim_node_tests + c.prim_prim_tests + c.decision_tests + c.neighbours + c.node_visits + c.splits +
         c.merges + c.membership_changes + c.queue_pops + c.entry_reads + fixed;
}

std::vector<std::vector<double>> SweepMotion(const Scene& s, int cycles) {
  std::vector<std::vector<double>> rows(static_cast<std::size_t>(std::max(cycles, 0)));
  std::size_t k = 0;
  for (const RobotSpec& r : s.robots)
    for (const JointSpec& j : r.joints) {
      const double lo = std::isfinite(j.lower) ? j.lower : -M_PI, hi = std::isfinite(j.upper) ? j.upper : M_PI;
      const double mid = 0.5 * (lo + hi), amp = std::min(0.5 * (hi - lo), M_PI) * 0.95;
      // A joint without a known velocity limit (NaN) sweeps at 0.5 rad/s or m/s.
      const double v = j.velocity > 0 && std::isfinite(j.velocity) ? j.velocity : 0.5;
      const double w = amp > 0 ? 0.9 * v / amp : 0.0;
      for (std::size_t t = 0; t < rows.size(); ++t) {
        const double x = mid + amp * std::sin(w * s.timing.cycle_s * static_cast<double>(t) + 0.7 * static_cast<double>(k)) +
                         (t % 2 ? 1e-9 : -1e-9);
        rows[t].push_back(std::clamp(x, lo, hi));
      }
      ++k;
    }
  return rows;
}

TimingModel CalibrateTiming(const Scene& scene, const MonitorOptions& options,
                            const std::vector<std::vector<double>>& rows, int rounds) {
  return CalibrateTiming(scene, options, std::vector<std::vector<std::vector<double>>>{rows}, rounds);
}

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

TimingModel CalibrateTiming(const Scene& scene, const MonitorOptions& options,
                            const std::vector<std::vector<std::vector<double>>>& motions, int rounds) {
  return CalibrateTiming(scene, options, motions, rounds, SteadySeconds);
}

TimingModel CalibrateTiming(const Scene& scene, const MonitorOptions& options,
                            const std::vector<std::vector<std::vector<double>>>& motions, int rounds,
                            const TimingClock& clock) {
  TimingModel tm;
  tm.rounds = rounds;
  auto probe = Monitor::Create(scene, options);
  if (!probe || rounds < 1) return tm;
  tm.scene_work = probe.value().index().SceneWork(false);
  tm.scene_bound = BoundWork(tm.scene_work);
  const WorkBound fallback = BoundWork(probe.value().index().SceneWork(true));
  tm.fixed_units = static_cast<std::uint64_t>(probe.value().JointNames().size()) +
                   static_cast<std::uint64_t>(tm.scene_work.movers);
  // Per cycle after each motion's first: the fastest round, its work units,
  // and the bound of its own inputs.
  std::vector<double> fastest;
  std::vector<std::uint64_t> units, step_bound;
  std::size_t base = 0;
  for (const auto& rows : motions) {
    if (rows.size() < 2) continue;
    const std::size_t n = rows.size() - 1;
    fastest.resize(base + n, 1e300);
    units.resize(base + n, 0);
    step_bound.resize(base + n, 0);
    for (int round = 0; round < rounds; ++round) {
      Monitor m = Monitor::Create(scene, options).value();
      for (std::size_t r = 0; r < rows.size(); ++r) {
        const double t0 = clock();
        const CycleReport rep = m.Step(rows[r]);
        const double sec = clock() - t0;
        if (round == 0) {
          const TreeStats st = m.index().Stats();
          tm.peak_nodes = std::max<std::int64_t>(tm.peak_nodes, st.nodes);
          tm.peak_memberships = std::max<std::int64_t>(
              tm.peak_memberships,
              std::llround(st.mean_leaves_per_prim * static_cast<double>(tm.scene_work.primitives)));
        }
        if (r == 0) continue;  // the first cycle places everything: set-up, not a cycle's work
        const std::size_t i = base + r - 1;
        fastest[i] = std::min(fastest[i], sec);
        units[i] = WorkUnits(rep.counters, tm.fixed_units);
        step_bound[i] = BoundWork(m.index().LastStepWork()).Total() + tm.fixed_units;
      }
    }
    base += n;
  }
  tm.cycles = fastest.size();
  if (fastest.empty()) return tm;
  // t0 is the cheapest cycle (the fixed cost), c the largest cost of a work
  // unit above it: every calibration cycle satisfies t <= t0 + c W.
  tm.fixed_s = *std::min_element(fastest.begin(), fastest.end());
  for (std::size_t i = 0; i < fastest.size(); ++i)
    tm.cost_per_unit_s = std::max(tm.cost_per_unit_s, (fastest[i] - tm.fixed_s) / static_cast<double>(units[i]));
  const auto model = [&tm](std::uint64_t w) { return tm.fixed_s + tm.cost_per_unit_s * static_cast<double>(w); };
  for (std::size_t i = 0; i < fastest.size(); ++i) {
    tm.worst_s = std::max(tm.worst_s, fastest[i]);
    tm.mean_s += fastest[i];
    tm.predicted_step_s = std::max(tm.predicted_step_s, model(step_bound[i]));
  }
  tm.mean_s /= static_cast<double>(fastest.size());
  tm.predicted_scene_s = model(tm.scene_bound.Total() + tm.fixed_units);
  tm.predicted_fallback_s = model(fallback.Total() + tm.fixed_units);
  return tm;
}

}  // namespace octoguard
