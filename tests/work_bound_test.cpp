// X8, the work bound (proofs/work-bound.md): every step of the benchmark's
// workloads does no more of each counted operation than BoundWork allows for
// the step's own inputs, and those inputs never exceed the scene's
// (Index::SceneWork), so every step is within the scene's bound. The
// deferred restructuring makes at most the allowance of decisions per step.
// The negative control plants a bug that ignores the allowance and is
// caught. Counted operations, not time: nothing here depends on load.
#include <catch2/catch.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "../bench/scenes.h"
#include "support/paper.h"
#include "octoguard/core/monitor.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/trace.h"

using namespace octoguard;
using octoguard::test::Paper;
using octoguard::test::PaperTasks;

namespace {

struct Outcome {
  std::uint64_t steps = 0, over = 0, over_scene = 0, restructurings = 0, max_pending = 0;
  std::string first;  // the first operation over its bound, with the step
};

bool WithinScene(const WorkInputs& w, const WorkInputs& s) {
  return w.primitives <= s.primitives && w.movers <= s.movers && w.updated <= s.updated &&
         w.memberships_before <= s.memberships_before && w.memberships_after <= s.memberships_after &&
         w.nodes <= s.nodes && w.depth <= s.depth && w.allowance <= s.allowance &&
         w.queue_capacity <= s.queue_capacity && w.each_pair_once == s.each_pair_once;
}

Outcome Run(const Scene& scene, const bench::Motion& motion, const MonitorOptions& o = {}) {
  auto created = Monitor::Create(scene, o);
  REQUIRE(created.ok());
  Monitor m = std::move(created.value());
  const WorkInputs scene_work = m.index().SceneWork(false);
  const WorkBound scene_bound = BoundWork(scene_work);
  Outcome out;
  for (std::size_t i = 0; i < motion.q.size(); ++i) {
    const CycleReport r = m.Step(motion.q[i]);
    ++out.steps;
    const WorkInputs& w = m.index().LastStepWork();
    const char* op = ExceedsBound(r.counters, BoundWork(w));
    out.restructurings += r.counters.splits + r.counters.merges;
    out.max_pending = std::max<std::uint64_t>(out.max_pending, static_cast<std::uint64_t>(m.index().PendingDecisions()));
    if (op) {
      ++out.over;
      if (out.first.empty()) out.first = std::string(op) + " at step " + std::to_string(i);
    }
    if (!WithinScene(w, scene_work) || ExceedsBound(r.counters, scene_bound)) ++out.over_scene;
  }
  return out;
}

std::vector<std::pair<int, int>> Pairs(const CycleReport& r) {
  std::vector<std::pair<int, int>> out;
  for (const MonitorEvent& e : r.events)
    if (e.kind == MonitorEventKind::kImminentCollision) out.emplace_back(e.a, e.b);
  return out;
}

void RequireWithin(const Outcome& o) {
  INFO("first over its bound: " << o.first);
  CHECK(o.steps > 0);
  CHECK(o.over == 0);
  CHECK(o.over_scene == 0);
}

}  // namespace

TEST_CASE("X8 work bound: the paper's tasks, as recorded and with every link moving", "[work-bound]") {
  const Scene scene = Paper();
  auto probe = Monitor::Create(scene).value();
  for (const Trace& t : PaperTasks(probe)) {
    RequireWithin(Run(scene, bench::FromTrace(t)));
    RequireWithin(Run(scene, bench::Dithered(bench::FromTrace(t))));
  }
  RequireWithin(Run(scene, bench::AllJointsMoving(scene, 600, 0.5, 0.9, 1.3)));
}

TEST_CASE("X8 work bound: crowded cells, spread and packed", "[work-bound]") {
  const Scene paper = Paper();
  auto probe = Monitor::Create(paper).value();
  const std::vector<Trace> tasks = PaperTasks(probe);
  const bench::Motion motion = bench::Dithered(bench::CrowdedMotion({tasks[0], tasks[2]}, 4, 150));
  for (const bench::Placement pl : {bench::Placement::kSpread, bench::Placement::kPacked})
    RequireWithin(Run(bench::CrowdedScene(paper, 4, 1000, pl, 7), motion));
}

TEST_CASE("X8 work bound: users' cells with overlaps and the scaling cells", "[work-bound]") {
  int run = 0;
  for (std::uint32_t seed = 0; seed < 12; ++seed) {
    const Scene sc = bench::OverlapFamilyScene(seed);
    if (!Monitor::Create(sc).ok()) continue;
    RequireWithin(Run(sc, bench::AllJointsMoving(sc, 60, 1.0, 0.9, 0.61)));
    ++run;
  }
  CHECK(run >= 6);
  const Scene paper = Paper();
  for (const int arms : {2, 16}) {
    const Scene sc = bench::ScalingScene(paper, arms);
    RequireWithin(Run(sc, bench::AllJointsMoving(sc, 120, 0.5, 0.9, 1.3)));
  }
}

TEST_CASE("X8 work bound: the restructuring waits for its allowance, and decides once it comes", "[work-bound]") {
  const Scene scene = Paper();
  auto probe = Monitor::Create(scene).value();
  const std::vector<Trace> tasks = PaperTasks(probe);
  for (const int allowance : {1, 3}) {
    MonitorOptions o;
    o.optimizations.restructure_allowance = allowance;
    auto m = Monitor::Create(scene, o).value();
    MonitorOptions naive_o;
    naive_o.strategy = Strategy::kNaive;
    auto naive = Monitor::Create(scene, naive_o).value();
    const bench::Motion motion = bench::Dithered(bench::FromTrace(tasks[1]));
    std::uint64_t decided = 0, mismatched = 0, invalid = 0;
    for (const auto& q : motion.q) {
      const CycleReport r = m.Step(q);
      const CycleReport n = naive.Step(q);
      CHECK(r.counters.splits + r.counters.merges <= static_cast<std::uint64_t>(allowance));
      decided += r.counters.splits + r.counters.merges;
      if (Pairs(r) != Pairs(n)) ++mismatched;
      std::string why;
      if (!m.index().Validate(&why)) ++invalid;
    }
    INFO("allowance " << allowance);
    CHECK(decided > 0);
    CHECK(mismatched == 0);
    CHECK(invalid == 0);
  }
}

TEST_CASE("X8 work bound, negative control: a restructuring that ignores its allowance is caught", "[work-bound]") {
  const Scene scene = Paper();
  auto probe = Monitor::Create(scene).value();
  const std::vector<Trace> tasks = PaperTasks(probe);
  MonitorOptions o;
  o.planted_ignore_allowance = true;
  std::uint64_t over = 0;
  for (const Trace& t : tasks) over += Run(scene, bench::Dithered(bench::FromTrace(t)), o).over;
  CHECK(over > 0);
}

TEST_CASE("X8 work bound: the scene's inputs follow the index's budgets and primitives", "[work-bound]") {
  for (const int budget : {0, 64, 1000}) {
    IndexConfig c;
    c.origin_m = Vec3::Zero();
    c.root_edge_m = 8;
    c.min_edge_m = 0.5;
    c.node_budget = budget;
    c.entry_budget = budget == 0 ? 0 : 4 * budget;
    auto ix = Index::Create(c).value();
    (void)ix.Add(Primitive::Sphere(Vec3(1, 1, 1), 0.1).value(), Mobility::kMoving).value();
    (void)ix.Add(Primitive::Capsule(Vec3(2, 2, 2), Vec3(3, 2, 2), 0.1).value(), Mobility::kMoving).value();
    (void)ix.Add(Primitive::Sphere(Vec3(6, 6, 6), 0.2).value(), Mobility::kStatic).value();
    const WorkInputs w = ix.SceneWork(false);
    INFO("node budget " << budget);
    const int nodes = budget == 0 ? c.reserve_nodes : budget;  // 0: the reservation
    CHECK(w.nodes == 1 + 8 * ((nodes - 1) / 8));
    CHECK(w.primitives == 3);
    CHECK(w.movers == 2);
    CHECK(w.updated == 2);
    CHECK(ix.SceneWork(true).updated == 3);
    CHECK(w.depth == 4);
    CHECK(w.allowance == 1);
    // Per mover (floor(d / e) + 3)^3 minimum cells, d the diameter plus twice
    // the margin (0.125 m): the sphere 0.45 m (27 cells), the capsule 1.45 m
    // (125 cells); at most the membership budget.
    const std::int64_t entries = budget == 0 ? c.reserve_entries : 4 * budget;
    CHECK(w.memberships_before == std::min<std::int64_t>(entries, 27 + 125));
    CHECK(ix.SceneWork(true).memberships_before == entries);
  }
}

TEST_CASE("X8 work bound: Total is the sum of every counted operation, each term once", "[work-bound]") {
  // Each term a distinct power of two: a term left out, counted twice or
  // subtracted gives another total (a survivor of the mutation sample: the
  // sum's `+ neighbours` made `-`).
  WorkBound b;
  b.prim_node_tests = 1u << 0;
  b.prim_prim_tests = 1u << 1;
  b.decision_tests = 1u << 2;
  b.neighbours = 1u << 3;
  b.node_visits = 1u << 4;
  b.restructurings = 1u << 5;
  b.membership_changes = 1u << 6;
  b.queue_pops = 1u << 7;
  b.entry_reads = 1u << 8;
  CHECK(b.Total() == (1u << 9) - 1);
  b.neighbours = 0;
  CHECK(b.Total() == (1u << 9) - 1 - (1u << 3));
}
