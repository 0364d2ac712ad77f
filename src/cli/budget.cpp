// `octoguard budget SCENE [--trace FILE] [--cycles N] [--rounds R]`: the
// compute budget a scene needs on this machine (docs/safety-buffer.md, "The
// compute budget"). It prints the work bound of one cycle for the scene
// (proofs/work-bound.md, contract X8) per counted operation, fits this
// machine's cost model t <= t0 + c W over a calibration motion (the trace
// given, or every joint sweeping within its velocity limit), and evaluates
// it at the bound: the predicted worst cycle, which a declared
// timing.compute_budget_s must cover. The measured worst cycle is printed
// beside it.
#include <cstdio>
#include <string>
#include <vector>

#include "commands.h"
#include "octoguard/core/monitor.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/timing.h"
#include "octoguard/io/trace.h"

namespace octoguard::cli {

int RunBudget(const BudgetOptions& o) {
  auto scene = LoadScene(o.scene);
  if (!scene) {
    std::fprintf(stderr, "octoguard: %s\n", scene.error().message.c_str());
    return 2;
  }
  const Scene& s = scene.value();
  auto created = Monitor::Create(s);
  if (!created) {
    std::fprintf(stderr, "octoguard: %s\n", created.error().message.c_str());
    return 2;
  }
  std::vector<std::vector<double>> rows;
  if (!o.trace.empty()) {
    auto t = LoadTrace(o.trace, created.value().JointNames(), created.value().MovableObjects());
    if (!t) {
      std::fprintf(stderr, "octoguard: %s\n", t.error().message.c_str());
      return 2;
    }
    for (std::size_t r = 0; r < t.value().rows(); ++r) rows.push_back(t.value().joints[r]);
  } else {
    rows = SweepMotion(s, o.cycles);
  }
  if (rows.size() < 2) {
    std::fprintf(stderr, "octoguard: %s: budget needs a calibration motion of at least 2 cycles\n",
                 o.trace.empty() ? o.scene.c_str() : o.trace.c_str());
    return 2;
  }
  const TimingModel tm = CalibrateTiming(s, MonitorOptions{}, rows, o.rounds);
  const WorkInputs& w = tm.scene_work;
  const WorkBound& b = tm.scene_bound;
  std::printf("budget %s: %lld primitives (%lld moving), %llu joints + movers; octree depth %lld, nodes up to %lld, "
              "memberships of the updated primitives up to %lld, restructuring allowance %lld\n",
              o.scene.c_str(), static_cast<long long>(w.primitives), static_cast<long long>(w.movers),
              static_cast<unsigned long long>(tm.fixed_units), static_cast<long long>(w.depth),
              static_cast<long long>(w.nodes), static_cast<long long>(w.memberships_before),
              static_cast<long long>(w.allowance));
  std::printf("work bound of one cycle (proofs/work-bound.md):\n");
  const auto row = [](const char* name, std::uint64_t v) {
    std::printf("  %-20s %12llu\n", name, static_cast<unsigned long long>(v));
  };
  row("cell tests", b.prim_node_tests);
  row("pair tests", b.prim_prim_tests);
  row("decision tests", b.decision_tests);
  row("neighbour look-ups", b.neighbours);
  row("node visits", b.node_visits);
  row("splits and merges", b.restructurings);
  row("membership changes", b.membership_changes);
  row("queue pops", b.queue_pops);
  row("entry reads", b.entry_reads);
  row("joints + movers", tm.fixed_units);
  row("work units", b.Total() + tm.fixed_units);
  std::printf("calibration: %zu cycles (%s), %d rounds, each cycle's fastest round\n", rows.size(),
              o.trace.empty() ? "every joint sweeping at 90 % of its velocity limit" : o.trace.c_str(), o.rounds);
  std::printf("  fixed cost t0               %.3f us (the cheapest cycle)\n", tm.fixed_s * 1e6);
  std::printf("  cost per work unit c        %.3f ns (the largest above t0)\n", tm.cost_per_unit_s * 1e9);
  std::printf("  measured cycle              mean %.2f us, worst %.2f us (after the first)\n", tm.mean_s * 1e6,
              tm.worst_s * 1e6);
  std::printf("  predicted worst cycle       %.2f us (each cycle's own bound), %.2f us (the scene's bound)\n",
              tm.predicted_step_s * 1e6, tm.predicted_scene_s * 1e6);
  std::printf("  with the budget reached     %.2f us (every primitive may be re-inserted from the fallback)\n",
              tm.predicted_fallback_s * 1e6);
  std::printf("  structure at its largest    %lld nodes, %lld memberships (octree.node_budget and entry_budget "
              "near these tighten the bound)\n",
              static_cast<long long>(tm.peak_nodes), static_cast<long long>(tm.peak_memberships));
  const double cycle = s.timing.cycle_s;
  std::printf("compute budget: timing.compute_budget_s >= %.6g s covers the scene's bound on this machine "
              "(%.2f %% of cycle_s %.6g s)\n",
              tm.predicted_scene_s, 100.0 * tm.predicted_scene_s / cycle, cycle);
  if (s.timing.compute_budget_s > 0)
    std::printf("declared compute_budget_s %.6g s: %s\n", s.timing.compute_budget_s,
                s.timing.compute_budget_s >= tm.predicted_scene_s ? "covers the prediction" : "BELOW the prediction");
  if (tm.predicted_scene_s > cycle) {
    std::printf("the predicted worst cycle does not fit in cycle_s: lower the node and membership budgets, raise "
                "the cycle, or use a faster target\n");
    return 1;
  }
  if (s.timing.compute_budget_s > 0 && s.timing.compute_budget_s < tm.predicted_scene_s) return 1;
  return 0;
}

}  // namespace octoguard::cli
