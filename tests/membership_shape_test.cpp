// The octree's enlarged memberships and candidate lists (X2, and
// proofs/octree-completeness.md, "Enlarged memberships" and "Candidate
// lists"): each rule's rare paths, each against a naive index fed the same
// moves, with Validate after every step.
#include <catch2/catch.hpp>

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "octoguard/core/index.h"

using namespace octoguard;

namespace {

Primitive Ball(double x, double y, double z, double r) { return Primitive::Sphere(Vec3(x, y, z), r).value(); }

IndexConfig Config(Strategy s) {
  IndexConfig c;
  c.strategy = s;
  c.origin_m = Vec3(0, 0, 0);
  c.root_edge_m = 8;
  c.min_edge_m = 0.5;
  c.split_threshold = 2;
  c.buffer_m = 0.01;
  return c;
}

std::vector<std::pair<PrimId, PrimId>> PairsOf(const StepReport& r) {
  std::vector<std::pair<PrimId, PrimId>> v;
  for (const PairHit& h : r.pairs) v.emplace_back(h.a, h.b);
  return v;
}

// The octree and naive over the same set-up and moves: the same pairs, and
// Validate, after every step. Returns the octree's summed counters.
struct Twin {
  Index tree, naive;
  explicit Twin(const IndexConfig& c) : tree(Index::Create(c).value()), naive(Index::Create(Naive(c)).value()) {}
  static IndexConfig Naive(IndexConfig c) {
    c.strategy = Strategy::kNaive;
    return c;
  }
  PrimId Add(const Primitive& p, Mobility m) {
    const PrimId a = tree.Add(p, m).value();
    REQUIRE(naive.Add(p, m).value() == a);
    return a;
  }
  StepReport Step(const std::vector<Move>& moves) {
    const StepReport r = tree.Step(moves);
    const auto mine = PairsOf(r);
    CHECK(mine == PairsOf(naive.Step(moves)));
    std::string why;
    CHECK(tree.Validate(&why));
    INFO(why);
    return r;
  }
};

}  // namespace

TEST_CASE("membership shape: the margin is checked, and only the octree enlarges", "[index][fat]") {
  for (const double bad : {-0.01, 1.0, 2.0, std::numeric_limits<double>::quiet_NaN()}) {
    IndexConfig c = Config(Strategy::kOctree);
    c.optimizations.fat_margin_edges = bad;
    INFO("margin " << bad);
    const auto e = Index::Check(c);
    REQUIRE(e.has_value());
    CHECK_THAT(e->message, Catch::Contains("fat_margin_edges must be in [0, 1)"));
  }
  IndexConfig c = Config(Strategy::kOctree);
  c.optimizations.fat_margin_edges = 0.999;
  CHECK_FALSE(Index::Check(c).has_value());
  for (const Strategy s : kAllStrategies) {
    auto ix = Index::Create(Config(s)).value();
    const PrimId m = ix.Add(Ball(2, 2, 2, 0.1), Mobility::kMoving).value();
    const PrimId f = ix.Add(Ball(5, 5, 5, 0.1), Mobility::kStatic).value();
    INFO(ToString(s));
    // The octree holds each primitive by an axis-aligned box: its bounds,
    // widened by the margin for a moving one. Every other strategy holds
    // the shape itself.
    if (s == Strategy::kOctree) {
      const Primitive& fm = ix.MembershipShape(f);
      const Primitive& mm = ix.MembershipShape(m);
      CHECK(fm.kind == CoreKind::kBox);
      CHECK(mm.kind == CoreKind::kBox);
      CHECK(fm.radius == 0.0);
      CHECK(fm.R == Mat3::Identity());
      for (int k = 0; k < 3; ++k) {
        CHECK(fm.half[k] == Approx(ix.Shape(f).radius).epsilon(1e-12));
        CHECK(mm.half[k] == Approx(ix.Shape(m).radius + 0.25 * 0.5).epsilon(1e-12));
        CHECK(mm.a[k] == Approx(2.0).epsilon(1e-12));
      }
    } else {
      CHECK(ix.MembershipShape(f).radius == ix.Shape(f).radius);
      CHECK(ix.MembershipShape(m).radius == ix.Shape(m).radius);
    }
  }
}

TEST_CASE("membership shape: a move inside costs no update, one outside is refitted, by re-insertion past the guard",
          "[index][fat]") {
  // Margin 0.25 x 0.5 m = 0.125 m; the guard's bound is just under 0.5 m.
  Twin t(Config(Strategy::kOctree));
  const PrimId m = t.Add(Ball(2.2, 2.2, 2.2, 0.1), Mobility::kMoving);
  for (int i = 0; i < 6; ++i) (void)t.Add(Ball(1.0 + 0.5 * i, 3.0, 2.2, 0.1), Mobility::kStatic);
  // Inside the enlarged shape (0.1 m of 0.125 m): no refit, no update.
  StepReport r = t.Step({{m, Ball(2.3, 2.2, 2.2, 0.1)}});
  CHECK(r.counters.refits == 0);
  CHECK(r.counters.prim_node_tests == 0);
  CHECK(r.counters.reinsertions == 0);
  // 0.1 m further: outside, refitted, moved by the incremental update.
  r = t.Step({{m, Ball(2.4, 2.2, 2.2, 0.1)}});
  CHECK(r.counters.refits == 1);
  CHECK(r.counters.reinsertions == 0);
  CHECK(t.tree.MembershipShape(m).a.isApprox(Vec3(2.4, 2.2, 2.2), 1e-12));
  // 0.1 m inside again, then 0.45 m in one step (within the guard): the
  // enlarged shape would move 0.55 m, past the guard, so it is re-inserted.
  r = t.Step({{m, Ball(2.5, 2.2, 2.2, 0.1)}});
  CHECK(r.counters.refits == 0);
  r = t.Step({{m, Ball(2.95, 2.2, 2.2, 0.1)}});
  CHECK(r.events.empty());  // no speed-bound event: the move itself is within the guard
  CHECK(r.counters.refits == 1);
  CHECK(r.counters.reinsertions == 1);
  // A change of radius alone leaves the enlarged shape when it outgrows the
  // margin (0.11 + 0.125 m enlarged, 0.31 m now), and one within it does not.
  r = t.Step({{m, Ball(2.95, 2.2, 2.2, 0.2)}});
  CHECK(r.counters.refits == 0);
  r = t.Step({{m, Ball(2.95, 2.2, 2.2, 0.3)}});
  CHECK(r.counters.refits == 1);
  // A jump past the guard: a speed-bound event, re-inserted and refitted.
  r = t.Step({{m, Ball(4.5, 2.2, 2.2, 0.3)}});
  REQUIRE(r.events.size() == 1);
  CHECK(r.events[0].kind == EventKind::kSpeedBound);
  CHECK(r.counters.reinsertions == 1);
  CHECK(t.tree.MembershipShape(m).a.isApprox(Vec3(4.5, 2.2, 2.2), 1e-12));
}

TEST_CASE("candidate lists: made again when a leaf changes, and a pool that runs out starts again or lets the walk serve",
          "[index][fat][cache]") {
  // A small pool (2 x 16 + 64 entries): 40 statics in one dense region and
  // three movers among them, each with about 40 candidates, so the third
  // list does not fit beside the first two and the pool starts again; with
  // 120 statics no list fits at all and the walk serves.
  for (const int statics : {40, 120}) {
    INFO(statics << " statics");
    IndexConfig c = Config(Strategy::kOctree);
    c.split_threshold = 1000;  // one leaf: every mover meets every static
    c.reserve_entries = 16;
    c.entry_budget = 4096;
    c.reserve_primitives = 256;
    Twin t(c);
    std::vector<PrimId> movers;
    for (int i = 0; i < 3; ++i) movers.push_back(t.Add(Ball(1.0 + i, 1.0, 1.0, 0.2), Mobility::kMoving));
    for (int i = 0; i < statics; ++i)
      (void)t.Add(Ball(0.5 + 0.05 * (i % 60), 1.0 + 0.3 * (i / 60), 1.0, 0.1), Mobility::kStatic);
    for (int step = 0; step < 6; ++step) {
      std::vector<Move> moves;
      for (int i = 0; i < 3; ++i) moves.push_back({movers[i], Ball(1.0 + i + 0.01 * step, 1.0, 1.0, 0.2)});
      const StepReport r = t.Step(moves);
      CHECK(r.counters.prim_prim_tests > 0);
    }
    // A static removed: the lists are made again without it.
    const auto first_static = static_cast<PrimId>(movers.size());
    REQUIRE(t.tree.Remove(first_static + 1).ok());
    REQUIRE(t.naive.Remove(first_static + 1).ok());
    (void)t.Step({{movers[0], Ball(1.05, 1.0, 1.0, 0.2)}});
  }
}

TEST_CASE("candidate lists: a compatibility change and a change of N are seen at the next step", "[index][fat][cache]") {
  Twin t(Config(Strategy::kOctree));
  const PrimId m = t.Add(Ball(2.0, 2.0, 2.0, 0.2), Mobility::kMoving);
  const PrimId s = t.Add(Ball(2.3, 2.0, 2.0, 0.2), Mobility::kStatic);
  CHECK(PairsOf(t.Step({{m, Ball(2.01, 2.0, 2.0, 0.2)}})) == std::vector<std::pair<PrimId, PrimId>>{{m, s}});
  REQUIRE(t.tree.SetCompatible(m, s).ok());
  REQUIRE(t.naive.SetCompatible(m, s).ok());
  CHECK(PairsOf(t.Step({{m, Ball(2.02, 2.0, 2.0, 0.2)}})).empty());
  REQUIRE(t.tree.ClearCompatible(m, s).ok());
  REQUIRE(t.naive.ClearCompatible(m, s).ok());
  CHECK(PairsOf(t.Step({{m, Ball(2.03, 2.0, 2.0, 0.2)}})).size() == 1);
  REQUIRE(t.tree.SetSplitThreshold(1).ok());
  CHECK(PairsOf(t.Step({{m, Ball(2.04, 2.0, 2.0, 0.2)}})).size() == 1);
}

TEST_CASE("membership shape: the octree without candidate lists, and a refit past the bound with the guard off",
          "[index][fat]") {
  IndexConfig c = Config(Strategy::kOctree);
  c.optimizations.candidate_cache = false;  // the walk of the leaves serves every mover
  Twin t(c);
  const PrimId m = t.Add(Ball(2.0, 2.0, 2.0, 0.2), Mobility::kMoving);
  for (int i = 0; i < 5; ++i) (void)t.Add(Ball(1.6 + 0.2 * i, 2.25, 2.0, 0.1), Mobility::kStatic);
  for (int k = 1; k <= 8; ++k) CHECK_FALSE(PairsOf(t.Step({{m, Ball(2.0 + 0.05 * k, 2.0, 2.0, 0.2)}})).empty());
  // The guard off (a test-only switch): a move of 0.6 m, past the bound, is
  // refitted and moved by the incremental update, not re-inserted. Alone in
  // the root, that update is still complete.
  IndexConfig g = Config(Strategy::kOctree);
  g.speed_guard = false;
  auto ix = Index::Create(g).value();
  const PrimId a = ix.Add(Ball(2.0, 2.0, 2.0, 0.1), Mobility::kMoving).value();
  const Move far{a, Ball(2.6, 2.0, 2.0, 0.1)};
  const StepReport r = ix.Step({&far, 1});
  CHECK(r.events.empty());
  CHECK(r.counters.refits == 1);
  CHECK(r.counters.reinsertions == 0);
  CHECK(ix.MembershipShape(a).a.isApprox(Vec3(2.6, 2.0, 2.0), 1e-12));
  std::string why;
  CHECK(ix.Validate(&why));
}

TEST_CASE("membership shape: Validate sees a shape outside its membership shape (the planted containment bug)",
          "[index][fat][validate][negative]") {
  for (const bool planted : {false, true}) {
    INFO("planted " << planted);
    IndexConfig c = Config(Strategy::kOctree);
    c.planted_fat_ignores_radius = planted;
    auto ix = Index::Create(c).value();
    const PrimId m = ix.Add(Ball(2.0, 2.0, 2.0, 0.1), Mobility::kMoving).value();
    // The core moves 0.2 m: past the 0.125 m margin, within the enlarged
    // radius 0.235 m, so only the shape's own radius (0.11 m) tells that it
    // left its membership shape, and the planted test forgets it.
    const Move move{m, Ball(2.2, 2.0, 2.0, 0.1)};
    const StepReport r = ix.Step({&move, 1});
    CHECK(r.counters.refits == (planted ? 0u : 1u));
    std::string why;
    CHECK(ix.Validate(&why) == !planted);
    if (planted) CHECK_THAT(why, Catch::Contains("primitive 0 is not inside its membership shape"));
  }
}
