// The N-objects octree and its rivals: unit tests of insertion, split, merge,
// neighbour finding, visit marks, location links, compatibility and the
// extension rule; seeded differential tests of every strategy against naive.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iterator>
#include <limits>
#include <random>
#include <set>
#include <string>

#include "../src/core/index/grid.h"
#include "../src/core/index/octree.h"
#include "octoguard/core/index.h"
#include "support/random_world.h"

using namespace octoguard;

namespace {

// The 26 neighbour directions, z then y then x from -1 to +1 (the order of
// detail::ForEachReachedDirection without its filter). Test support only:
// the kernel enumerates them itself.
const std::array<detail::Dir, 26> kDirs = [] {
  std::array<detail::Dir, 26> d{};
  std::size_t n = 0;
  for (int z = -1; z <= 1; ++z)
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x)
        if (x != 0 || y != 0 || z != 0) d[n++] = detail::Dir{x, y, z};
  return d;
}();

Primitive Sph(double x, double y, double z, double r) { return Primitive::Sphere(Vec3(x, y, z), r).value(); }

IndexConfig SmallConfig(Strategy s = Strategy::kOctree, int n = 2) {
  IndexConfig c;
  c.strategy = s;
  c.origin_m = Vec3(0, 0, 0);
  c.root_edge_m = 8;
  c.min_edge_m = 0.5;
  c.split_threshold = n;
  c.grid_cells = 8;
  return c;
}

std::string Why(const Index& ix) {
  std::string why;
  (void)ix.Validate(&why);
  return why;
}

std::vector<std::pair<PrimId, PrimId>> Pairs(const StepReport& r) {
  std::vector<std::pair<PrimId, PrimId>> v;
  for (const PairHit& h : r.pairs) v.emplace_back(h.a, h.b);
  return v;
}

// How many leaves (octree) or cells (grid) list primitive id, read from the
// leaves' own lists (not the primitive's location links).
std::size_t LeafMemberships(const Index& ix, PrimId id) {
  std::size_t n = 0;
  for (const auto& [cell, prims] : ix.Leaves()) n += std::count(prims.begin(), prims.end(), id);
  return n;
}

}  // namespace

TEST_CASE("configuration errors are clear", "[index][errors]") {
  IndexConfig c = SmallConfig();
  c.root_edge_m = 6.35;
  auto r = Index::Create(c);
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error().message, Catch::Contains("power of two"));
  c = SmallConfig();
  c.min_edge_m = 0.3;
  REQUIRE_FALSE(Index::Create(c).ok());
  CHECK_THAT(Index::Create(c).error().message, Catch::Contains("root_edge_m / 2^k"));
  c = SmallConfig();
  c.origin_m = Vec3(0.1, 0, 0);
  CHECK_THAT(Index::Create(c).error().message, Catch::Contains("multiple of min_edge_m"));
  c = SmallConfig();
  c.split_threshold = 0;
  CHECK_FALSE(Index::Create(c).ok());
  CHECK_FALSE(ParseStrategy("quadtree").ok());
  CHECK(ParseStrategy("grid").value() == Strategy::kGrid);
  auto ix = Index::Create(SmallConfig()).value();
  CHECK_THAT(ix.Add(Sph(9, 1, 1, 0.1), Mobility::kStatic).error().message, Catch::Contains("workspace"));
}

TEST_CASE("configuration: every field is checked at its boundary, on both sides", "[index][errors]") {
  // Found by mutation analysis and MC/DC: each condition of Index::Create is
  // shown to decide alone (a bad value is refused with its field's message,
  // the boundary value next to it is accepted).
  // Each case goes through Index::Check, the check Create makes first, and,
  // where it allocates little, through Create too: both must agree.
  const auto err = [](const IndexConfig& c) {
    auto r = Index::Create(c);
    const auto checked = Index::Check(c);
    const std::string created = r.ok() ? std::string("(accepted)") : r.error().message;
    CHECK(created == (checked ? checked->message : std::string("(accepted)")));
    return created;
  };
  const auto ok = [&err](const IndexConfig& c) { return err(c) == "(accepted)"; };
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  IndexConfig c = SmallConfig();
  REQUIRE(ok(c));
  c.origin_m = Vec3(nan, 0, 0);
  CHECK_THAT(err(c), Catch::Contains("origin_m must be finite"));
  for (double e : {0.0, -8.0, inf, 6.35}) {
    c = SmallConfig();
    c.root_edge_m = e;
    CHECK_THAT(err(c), Catch::Contains("root_edge_m must be a power of two"));
  }
  for (double e : {0.0, -0.5, inf, nan, 16.0}) {
    c = SmallConfig();
    c.min_edge_m = e;
    CHECK_THAT(err(c), Catch::Contains("min_edge_m must be in (0, root_edge_m]"));
  }
  c = SmallConfig();
  c.min_edge_m = 8.0;  // = root edge: one leaf
  CHECK(ok(c));
  c.min_edge_m = 8.0 / double(1 << 24);
  CHECK(ok(c));
  c.min_edge_m = 8.0 / double(1 << 25);
  CHECK_THAT(err(c), Catch::Contains("k <= 24"));
  c = SmallConfig();
  c.origin_m = Vec3(0, 0.25, 0);  // not a multiple of 0.5
  CHECK_THAT(err(c), Catch::Contains("multiple of min_edge_m"));
  c.origin_m = Vec3(0, 0, -0.5);
  CHECK(ok(c));
  c.origin_m = Vec3(0, 0, 0.5 * 2e16);  // a multiple, but past exact integers
  CHECK_THAT(err(c), Catch::Contains("multiple of min_edge_m"));
  c = SmallConfig();
  c.split_threshold = 0;
  CHECK_THAT(err(c), Catch::Contains("split_threshold (N) must be >= 1"));
  c.split_threshold = 1;
  CHECK(ok(c));
  for (int g : {0, 513}) {
    c = SmallConfig();
    c.grid_cells = g;
    CHECK_THAT(err(c), Catch::Contains("grid_cells (G) must be in [1, 512]"));
  }
  c = SmallConfig(Strategy::kGrid);
  c.grid_cells = 1;
  CHECK(ok(c));
  // G = 512, the largest accepted: Check only, since Create would then
  // reserve 512^3 cells (over a gigabyte, 28 s of the kill suite's 35).
  c.grid_cells = 512;
  CHECK_FALSE(Index::Check(c).has_value());
  for (double b : {-1e-12, inf, nan}) {
    c = SmallConfig();
    c.buffer_m = b;
    CHECK_THAT(err(c), Catch::Contains("buffer_m must be finite and >= 0"));
  }
  c = SmallConfig();
  c.buffer_m = 0.0;
  CHECK(ok(c));
  for (int k = 0; k < 4; ++k) {
    c = SmallConfig();
    (k == 0 ? c.reserve_primitives : k == 1 ? c.reserve_nodes : k == 2 ? c.reserve_entries : c.reserve_pairs) = -1;
    CHECK_THAT(err(c), Catch::Contains("reserve_* must be >= 0"));
    (k == 0 ? c.reserve_primitives : k == 1 ? c.reserve_nodes : k == 2 ? c.reserve_entries : c.reserve_pairs) = 0;
    CHECK(ok(c));  // nothing reserved: the pools grow on the slow path
  }
  for (int k = 0; k < 2; ++k) {
    c = SmallConfig();
    (k == 0 ? c.node_budget : c.entry_budget) = -1;
    CHECK_THAT(err(c), Catch::Contains("node_budget and entry_budget must be >= 0"));
    (k == 0 ? c.node_budget : c.entry_budget) = 0;
    CHECK(ok(c));  // 0: the budget is the reservation
  }
}

// SetSplitThreshold refuses N < 1 as Create does, and leaves the index as it
// was; N = 1 is accepted and rebuilds the tree under it (found by the full
// mutation run: the refusal at 0 was unchecked).
TEST_CASE("SetSplitThreshold: N = 0 refused with the index unchanged, N = 1 accepted", "[index][errors]") {
  auto ix = Index::Create(SmallConfig()).value();
  for (int i = 0; i < 6; ++i) REQUIRE(ix.Add(Sph(0.5 + i, 1, 1, 0.1), Mobility::kStatic).ok());
  const TreeStats before = ix.Stats();
  for (const int n : {0, -1}) {
    const auto r = ix.SetSplitThreshold(n);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("split_threshold (N) must be >= 1"));
    CHECK(ix.Stats().nodes == before.nodes);
  }
  std::string why;
  CHECK(ix.Validate(&why));
  REQUIRE(ix.SetSplitThreshold(1).ok());
  INFO(why);
  CHECK(ix.Validate(&why));
  CHECK(ix.Stats().nodes > before.nodes);  // six spheres in a row, at most one per leaf now
}

TEST_CASE("compatible pairs: each bad id is refused on its own", "[index][errors]") {
  // Found by mutation analysis: one condition of the id check could be
  // dropped unseen.
  auto ix = Index::Create(SmallConfig()).value();
  const PrimId a = ix.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).value();
  const PrimId b = ix.Add(Sph(2, 1, 1, 0.1), Mobility::kMoving).value();
  for (const auto& [x, y] : {std::pair{-1, b}, std::pair{a, -1}, std::pair{2, b}, std::pair{a, 2}, std::pair{a, a}}) {
    INFO(x << ", " << y);
    const auto r = ix.SetCompatible(x, y);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("unknown primitive"));
  }
  CHECK(ix.SetCompatible(a, b).ok());
}

TEST_CASE("a compatible pair cleared warns again at once, carried pairs or not", "[index][compatible]") {
  // The index_ops operations set and clear compatibility.
  for (const Strategy st : kAllStrategies) {
    for (const bool carry : {false, true}) {
      INFO(ToString(st) << ", carry_unchanged " << carry);
      IndexConfig c = SmallConfig(st);
      c.optimizations.carry_unchanged = carry;
      auto ix = Index::Create(c).value();
      const PrimId a = ix.Add(Sph(1, 1, 1, 0.2), Mobility::kMoving).value();
      const PrimId b = ix.Add(Sph(1.3, 1, 1, 0.2), Mobility::kMoving).value();
      const std::vector<Move> same{{a, ix.Shape(a)}, {b, ix.Shape(b)}};
      const std::vector<std::pair<PrimId, PrimId>> both{{a, b}};
      // Unextended shapes for the moves (the index holds them extended; buffer 0 here).
      CHECK(Pairs(ix.Step(same)) == both);
      REQUIRE(ix.SetCompatible(a, b).ok());
      CHECK(Pairs(ix.Step(same)).empty());
      CHECK(Pairs(ix.Step(same)).empty());  // listed unchanged: carried, still none
      REQUIRE(ix.ClearCompatible(b, a).ok());
      CHECK_FALSE(ix.IsCompatible(a, b));
      CHECK(Pairs(ix.Step(same)) == both);
      CHECK(Pairs(ix.Step(same)) == both);
      // Clearing a pair that is not compatible changes nothing; bad ids are refused.
      CHECK(ix.ClearCompatible(a, b).ok());
      CHECK(Pairs(ix.Step(same)) == both);
      for (const auto& [x, y] : {std::pair{-1, b}, std::pair{a, 2}, std::pair{a, a}}) {
        INFO(x << ", " << y);
        CHECK_THAT(ix.ClearCompatible(x, y).error().message, Catch::Contains("unknown primitive"));
      }
      std::string why;
      CHECK(ix.Validate(&why));
    }
  }
}

TEST_CASE("a primitive that only grows or shrinks in place is not carried as unchanged", "[index][carry]") {
  // Found by MC/DC: SameShape's radius and half-extent terms never decided
  // alone. A sphere whose radius grows at the same centre, or a box whose
  // half extents grow at the same pose, must be re-tested, not carried.
  const Primitive box0 = Primitive::Box(Vec3(1, 1, 1), Mat3::Identity(), Vec3::Constant(0.1)).value();
  const Primitive box1 = Primitive::Box(Vec3(1, 1, 1), Mat3::Identity(), Vec3::Constant(0.45)).value();
  for (const Strategy st : kAllStrategies) {
    for (const auto& [small, large, what] : {std::tuple{Sph(1, 1, 1, 0.1), Sph(1, 1, 1, 0.45), "sphere"},
                                             std::tuple{box0, box1, "box"}}) {
      INFO(ToString(st) << ", " << what);
      IndexConfig c = SmallConfig(st);
      c.optimizations.carry_unchanged = true;
      auto ix = Index::Create(c).value();
      const PrimId a = ix.Add(small, Mobility::kMoving).value();
      const PrimId b = ix.Add(Sph(1.5, 1, 1, 0.1), Mobility::kStatic).value();
      const std::vector<Move> same{{a, small}};
      CHECK(Pairs(ix.Step(same)).empty());
      const StepReport carried = ix.Step(same);
      CHECK(Pairs(carried).empty());
      CHECK(carried.counters.unchanged == 1);  // listed in the step before and unchanged: carried
      const std::vector<Move> grown{{a, large}};
      const StepReport r = ix.Step(grown);
      CHECK(r.counters.unchanged == 0);
      CHECK(Pairs(r) == std::vector<std::pair<PrimId, PrimId>>{{a, b}});
      CHECK(ix.Shape(a).radius == large.radius);
      CHECK(ix.Shape(a).half == large.half);
      std::string why;
      CHECK(ix.Validate(&why));
    }
  }
}

TEST_CASE("remove and the id queries: each id that names nothing is refused on its own", "[index][errors]") {
  // Found by MC/DC: no test removed a bad id, nor asked about one.
  for (const Strategy st : kAllStrategies) {
    INFO(ToString(st));
    auto ix = Index::Create(SmallConfig(st)).value();
    const PrimId a = ix.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).value();
    const PrimId b = ix.Add(Sph(2, 1, 1, 0.1), Mobility::kMoving).value();
    REQUIRE(ix.Remove(a).ok());
    for (const PrimId id : {-1, 2, a}) {  // below the ids, past them, removed already
      INFO("id " << id);
      const auto r = ix.Remove(id);
      REQUIRE_FALSE(r.ok());
      CHECK_THAT(r.error().message, Catch::Contains("no such primitive to remove"));
      CHECK_FALSE(ix.IsActive(id));
      CHECK_FALSE(ix.OnFallback(id));
      CHECK_FALSE(ix.IsCompatible(id, b));
      CHECK_FALSE(ix.IsCompatible(b, id));
    }
    CHECK(ix.IsActive(b));
    CHECK_FALSE(ix.OnFallback(b));
    CHECK_FALSE(ix.BudgetReached());
    std::string why;
    CHECK(ix.Validate(&why));
    CHECK(ix.Remove(b).ok());
    CHECK(ix.NumPrimitives() == 2);  // ids are never reused
  }
}

TEST_CASE("a compatible pair naming nothing is refused on its own, set or cleared", "[index][errors]") {
  // Found by MC/DC: no test cleared a pair whose second id, or first id past
  // the last, names nothing.
  auto ix = Index::Create(SmallConfig(Strategy::kOctree)).value();
  const PrimId a = ix.Add(Sph(1, 1, 1, 0.1), Mobility::kMoving).value();
  const PrimId b = ix.Add(Sph(2, 1, 1, 0.1), Mobility::kMoving).value();
  const std::pair<PrimId, PrimId> bad[] = {{-1, b}, {a, -1}, {2, a}, {a, 2}, {a, a}};
  for (const auto& [x, y] : bad) {
    INFO("pair " << x << ", " << y);
    const auto set = ix.SetCompatible(x, y);
    REQUIRE_FALSE(set.ok());
    CHECK_THAT(set.error().message, Catch::Contains("names an unknown primitive"));
    const auto cleared = ix.ClearCompatible(x, y);
    REQUIRE_FALSE(cleared.ok());
    CHECK_THAT(cleared.error().message, Catch::Contains("names an unknown primitive"));
  }
  REQUIRE(ix.SetCompatible(a, b).ok());
  CHECK(ix.IsCompatible(a, b));
  // Asked about an unknown id (negative or past the end), IsCompatible says
  // no and reads nothing out of range. Found by the full mutation run of
  // index.cpp: its range check's first || made && survived, which reads
  // partners_[-1] for (-1, b) once any pair is named.
  for (const auto& [x, y] : bad) {
    INFO("pair " << x << ", " << y);
    CHECK_FALSE(ix.IsCompatible(x, y));
  }
  REQUIRE(ix.ClearCompatible(b, a).ok());  // either order
  CHECK_FALSE(ix.IsCompatible(a, b));
}

TEST_CASE("each bad move is refused on its own, and the good moves of its step still count", "[index][errors]") {
  // Found by MC/DC: no step listed a negative id, a removed primitive or
  // one primitive twice next to good moves. Each bad move is a kBadInput
  // event naming its id; the good move of the same step is still made.
  for (const Strategy st : kAllStrategies) {
    INFO(ToString(st));
    auto ix = Index::Create(SmallConfig(st)).value();
    const PrimId m = ix.Add(Sph(1, 1, 1, 0.1), Mobility::kMoving).value();
    const PrimId gone = ix.Add(Sph(6, 6, 6, 0.1), Mobility::kMoving).value();
    const PrimId fixed = ix.Add(Sph(1.3, 1, 1, 0.1), Mobility::kStatic).value();
    REQUIRE(ix.Remove(gone).ok());
    const Primitive near = Sph(1.15, 1, 1, 0.1);  // overlaps `fixed`
    const Primitive nan_radius = [] {
      Primitive p = Sph(1, 1, 1, 0.1);
      p.radius = std::nan("");
      return p;
    }();
    const Primitive capsule = Primitive::Capsule(Vec3(1, 1, 1), Vec3(1.1, 1, 1), 0.1).value();
    const std::pair<Move, const char*> bad[] = {
        {{-1, near}, "a negative id"},          {{3, near}, "an id past the last"},
        {{gone, near}, "a removed primitive"},  {{fixed, near}, "a static primitive"},
        {{m, nan_radius}, "a malformed shape"}, {{m, capsule}, "another kind of shape"}};
    int step = 0;
    for (const auto& [mv, what] : bad) {
      INFO(what);
      // The bad move first, then (unless it names m itself) m's good move.
      std::vector<Move> moves = {mv};
      const bool names_m = mv.id == m;
      if (!names_m) moves.push_back({m, step % 2 ? Sph(1, 1, 1, 0.1) : near});
      const StepReport r = ix.Step(moves);
      REQUIRE(r.events.size() == 1);
      CHECK(r.events[0].kind == EventKind::kBadInput);
      CHECK(r.events[0].id == mv.id);
      CHECK(r.events[0].value_m == 0.0);  // a bad input carries no value and no bound
      CHECK(r.events[0].bound_m == 0.0);
      if (!names_m) CHECK(r.pairs.size() == (step % 2 ? 0u : 1u));
      std::string why;
      CHECK(ix.Validate(&why));
      ++step;
    }
    // One primitive listed twice in a step: the first is made, the second refused.
    const Move twice[] = {{m, near}, {m, Sph(1, 1, 1, 0.1)}};
    const StepReport r = ix.Step(twice);
    REQUIRE(r.events.size() == 1);
    CHECK(r.events[0].kind == EventKind::kBadInput);
    CHECK(r.events[0].id == m);
    REQUIRE(r.pairs.size() == 1);  // the first move, into `fixed`
    CHECK(ix.Shape(m).a == near.a);
  }
}

TEST_CASE("X7: the grid's membership budget puts a primitive on the fallback, and BudgetReached says so", "[index][budget]") {
  // Found by MC/DC: BudgetReached had never been asked while a primitive was
  // on the fallback of a structure that is not a tree (the grid).
  IndexConfig c = SmallConfig(Strategy::kGrid);
  c.entry_budget = 3;  // three memberships; the grid's cells are 1 m
  auto ix = Index::Create(c).value();
  const PrimId small = ix.Add(Sph(4.25, 4.25, 4.25, 0.1), Mobility::kStatic).value();  // one cell
  const PrimId big = ix.Add(Sph(3.5, 3.5, 3.5, 0.4), Mobility::kMoving).value();       // one cell
  CHECK_FALSE(ix.BudgetReached());
  CHECK_FALSE(ix.OnFallback(big));
  // Onto the corner of eight cells: eight memberships, the budget holds two more.
  const Move mv{big, Sph(4, 4, 4, 0.4)};
  const StepReport r = ix.Step({&mv, 1});
  CHECK(ix.OnFallback(big));
  CHECK_FALSE(ix.OnFallback(small));
  CHECK(ix.BudgetReached());
  CHECK(std::any_of(r.events.begin(), r.events.end(), [&](const IndexEvent& e) { return e.kind == EventKind::kBudget && e.id == big; }));
  // Still complete: the mover on the fallback is tested against everything.
  REQUIRE(r.pairs.size() == 1);
  CHECK(r.pairs[0].a == small);
  REQUIRE(ix.Remove(big).ok());
  CHECK_FALSE(ix.OnFallback(big));
  CHECK_FALSE(ix.BudgetReached());
  // A primitive the budget cannot hold at set-up is refused, and leaves
  // nothing on the fallback behind it (found by the full mutation run: the
  // refusal's clean-up of the fallback list could be dropped unseen).
  const auto refused = ix.Add(Sph(2, 2, 2, 0.4), Mobility::kStatic);  // eight cells
  REQUIRE_FALSE(refused.ok());
  CHECK_THAT(refused.error().message, Catch::Contains("membership budget"));
  CHECK_FALSE(ix.BudgetReached());
  CHECK_FALSE(ix.OnFallback(ix.NumPrimitives() - 1));
}

TEST_CASE("X6: a pool reserved below its budget grows on the slow path, counted, and the pairs stay naive's", "[index][alloc]") {
  // Found by MC/DC: no test let the membership pool fill its reservation.
  // The budget (here 4096) bounds the pool; the reservation (here 4) is
  // what set-up allocates. Growing between them is the counted slow path.
  for (const Strategy st : {Strategy::kOctree, Strategy::kGrid}) {
    INFO(ToString(st));
    IndexConfig c = SmallConfig(st, 1);
    c.reserve_entries = 4;
    c.entry_budget = 4096;
    auto ix = Index::Create(c).value();
    IndexConfig cn = SmallConfig(Strategy::kNaive, 1);
    auto ref = Index::Create(cn).value();
    for (int i = 0; i < 12; ++i) {
      const Primitive p = Sph(1 + 0.5 * i, 2 + 0.3 * (i % 3), 3, 0.2);
      const Mobility mob = i % 2 ? Mobility::kMoving : Mobility::kStatic;
      REQUIRE(ix.Add(p, mob).value() == ref.Add(p, mob).value());
    }
    CHECK(ix.Totals().capacity_growths > 0);
    std::string why;
    CHECK(ix.Validate(&why));
    std::size_t pairs = 0;
    for (int t = 0; t < 20; ++t) {
      std::vector<Move> moves;
      for (int i = 1; i < 12; i += 2) moves.push_back({i, Sph(1 + 0.5 * i + 0.02 * t, 2 + 0.3 * (i % 3), 3, 0.2)});
      const StepReport a = ix.Step(moves);
      const StepReport b = ref.Step(moves);
      REQUIRE(a.pairs.size() == b.pairs.size());
      pairs += b.pairs.size();
      for (std::size_t k = 0; k < b.pairs.size(); ++k) {
        CHECK(a.pairs[k].a == b.pairs[k].a);
        CHECK(a.pairs[k].b == b.pairs[k].b);
      }
    }
    CHECK(pairs > 0);  // the movers do reach the statics beside them
    CHECK(ix.Validate(&why));
  }
}

TEST_CASE("insertion splits a leaf holding more than N, merge undoes it", "[index][octree]") {
  auto ix = Index::Create(SmallConfig(Strategy::kOctree, 2)).value();
  CHECK(ix.Stats().nodes == 1);
  const PrimId a = ix.Add(Sph(0.75, 0.75, 0.75, 0.1), Mobility::kStatic).value();
  const PrimId b = ix.Add(Sph(1.75, 0.75, 0.75, 0.1), Mobility::kStatic).value();
  CHECK(ix.Stats().nodes == 1);  // two fit in the root (N = 2)
  REQUIRE(ix.Validate());
  const PrimId c = ix.Add(Sph(0.75, 1.75, 0.75, 0.1), Mobility::kStatic).value();
  // Three apart in one octant: the root splits (all in one child), then
  // octant 0 (edge 4, all in its child 0 again), then [0, 2]^3, whose
  // children separate the three.
  const TreeStats s = ix.Stats();
  INFO("nodes " << s.nodes << " leaves " << s.leaves << " depth " << s.depth);
  CHECK(s.nodes > 1);
  CHECK(s.leaves == s.nodes - (s.nodes - 1) / 8);
  CHECK(ix.Totals().splits >= 1);
  REQUIRE(ix.Validate());
  // Every leaf above the minimum edge holds at most N.
  for (const auto& [cell, members] : ix.Leaves())
    if (cell.edge > 0.5) CHECK(members.size() <= 2);
  REQUIRE(ix.Remove(c).ok());
  CHECK(ix.Validate());
  CHECK(ix.Stats().nodes == 1);  // merged all the way back
  (void)a;
  (void)b;
}

TEST_CASE("X7 split rule: primitives that all overlap stay in one dense leaf", "[index][octree][budget]") {
  // Five spheres around one point, each overlapping every other (N = 1):
  // the paper's rule would split the overlap down to the minimum edge; the
  // split rule keeps them whole once they spread over several children.
  // Clauses (a) to (c) alone: the paying rule (d) is off here (it is tested
  // on the same scene below).
  IndexConfig cfg = SmallConfig(Strategy::kOctree, 1);
  cfg.min_edge_m = 1.0 / 1024;
  cfg.optimizations.split_must_pay = false;
  auto ix = Index::Create(cfg).value();
  for (int i = 0; i < 5; ++i) (void)ix.Add(Sph(4 + 0.01 * i, 4, 4, 0.3), Mobility::kStatic).value();
  REQUIRE(ix.Validate());
  CHECK(ix.Stats().nodes == 1);  // they straddle the root's centre: no child separates any pair
  CHECK(ix.Totals().splits == 0);
  // A small sphere far away is separated from the cluster by finer cells
  // (clause c: both are smaller than a child, and they do not overlap): the
  // root splits, and the cluster's cells stop once it is wider than half a
  // cell, however deep the minimum edge would allow.
  const PrimId far = ix.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).value();
  REQUIRE(ix.Validate());
  CHECK(ix.Stats().nodes > 1);
  CHECK(ix.Stats().nodes < 100);
  for (const auto& [cell, members] : ix.Leaves())
    if (members.size() >= 5) CHECK(cell.edge >= 1.0);  // the 0.6 m cluster is wider than half a 1 m cell
  // The mirror image of the split rule: removing it merges back.
  REQUIRE(ix.Remove(far).ok());
  REQUIRE(ix.Validate());
  CHECK(ix.Stats().nodes == 1);
}

TEST_CASE("split rule (d): a split that costs more than it saves is refused, one that pays is made", "[index][octree][budget]") {
  // The scene of the test before, under the paying rule (the default). Six
  // statics: cost W m + s + (m + s)(m + s - 1) / 2 = 0 + 6 + 15 = 21 in the
  // root. Splitting it would copy the cluster (it straddles the root's
  // centre) into all eight children: 40 memberships and 80 pairs, far more.
  // So the root stays one leaf, dense, with the far sphere in it.
  IndexConfig cfg = SmallConfig(Strategy::kOctree, 1);
  cfg.min_edge_m = 1.0 / 1024;
  REQUIRE(cfg.optimizations.split_must_pay);  // the default
  auto ix = Index::Create(cfg).value();
  for (int i = 0; i < 5; ++i) (void)ix.Add(Sph(4 + 0.01 * i, 4, 4, 0.3), Mobility::kStatic).value();
  const PrimId far = ix.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).value();
  REQUIRE(ix.Validate());
  CHECK(ix.Stats().nodes == 1);
  CHECK(ix.Totals().splits == 0);
  // Small spheres apart from each other, all in one octant: every split
  // separates them (each child's cost is its own few members), so the
  // tree follows them down; the first split puts every member in one and
  // the same child, which costs nothing and passes the decision down.
  REQUIRE(ix.Remove(far).ok());
  auto iy = Index::Create(cfg).value();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) (void)iy.Add(Sph(0.125 + 0.25 * i, 0.125 + 0.25 * j, 0.625, 0.05), Mobility::kStatic).value();
  REQUIRE(iy.Validate());
  CHECK(iy.Stats().depth == 5);  // [0, 4]^3, [0, 2]^3, [0, 1]^3 (one child each), then cells of 0.5 and 0.25
  for (const auto& [cell, members] : iy.Leaves()) CHECK(members.size() <= 1);
  // A long moving capsule across the same spheres: separating them would
  // copy the capsule into every child it crosses, W = 20 per membership, so
  // the paying rule stops sooner than with every membership weighed alike.
  int memberships[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    IndexConfig ck = cfg;
    ck.optimizations.moving_membership_weight = k == 0 ? 20 : 1;
    auto iz = Index::Create(ck).value();
    (void)iz.Add(Primitive::Capsule(Vec3(0.1, 0.1, 0.625), Vec3(0.9, 0.9, 0.625), 0.05).value(), Mobility::kMoving).value();
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) (void)iz.Add(Sph(0.125 + 0.25 * i, 0.125 + 0.25 * j, 0.625, 0.05), Mobility::kStatic).value();
    REQUIRE(iz.Validate());
    memberships[k] = static_cast<int>(iz.LocationsOf(0).size());
  }
  INFO("the capsule's leaves: W = 20 " << memberships[0] << ", W = 1 " << memberships[1]);
  CHECK(memberships[0] < memberships[1]);
}

TEST_CASE("X7 split rule: a cluster inside one child is followed down until it spreads", "[index][octree][budget]") {
  // Overlapping spheres around (1, 1, 1): all in octant 0, then in its
  // octant 0, until they straddle a boundary; then they stay together. The
  // same at each corner of the root, around (1 or 7, 1 or 7, 1 or 7): rule
  // (b) finds the one child by its number, every number. (Found by the full
  // mutation run of octree.cpp: the child's corner made (c & 1) / half, and
  // the child's number read from the wrong entry, survived at corner 0.)
  for (int corner = 0; corner < 8; ++corner) {
    INFO("corner " << corner);
    const Vec3 p(corner & 1 ? 7 : 1, corner & 2 ? 7 : 1, corner & 4 ? 7 : 1);
    IndexConfig cfg = SmallConfig(Strategy::kOctree, 1);
    cfg.min_edge_m = 1.0 / 1024;
    auto ix = Index::Create(cfg).value();
    for (int i = 0; i < 3; ++i) (void)ix.Add(Sph(p.x() + 0.01 * i, p.y(), p.z(), 0.05), Mobility::kStatic).value();
    REQUIRE(ix.Validate());
    bool found = false;
    for (const auto& [cell, members] : ix.Leaves())
      if (members.size() == 3) {
        found = true;
        CHECK(cell.edge == 2.0);  // root, an octant of 4 m, then one of 2 m, whose centre p the cluster straddles
      }
    CHECK(found);
    CHECK(ix.Stats().depth <= 3);
  }
}

// Rule (a) asks whether two members share no child at all: two overlapping
// members that share child 0 alone (one across children 0 and 1, the other
// across 0 and 2) share one, so nothing separates them and the leaf stays
// whole (rule (c): they overlap). Found by the full mutation run of
// octree.cpp: the test `== 0` made `== 1` (sharing child 0 alone taken as
// sharing none) survived.
TEST_CASE("split rule (a): two overlapping members that share child 0 alone do not split the leaf", "[index][octree]") {
  IndexConfig c = SmallConfig(Strategy::kOctree, 1);
  c.optimizations.split_must_pay = false;  // rules (a) to (c) alone
  auto ix = Index::Create(c).value();
  REQUIRE(ix.Add(Primitive::Capsule(Vec3(2, 2, 1), Vec3(5, 2, 1), 0.2).value(), Mobility::kStatic).ok());  // children 0, 1
  REQUIRE(ix.Add(Primitive::Capsule(Vec3(2, 2, 1), Vec3(2, 5, 1), 0.2).value(), Mobility::kStatic).ok());  // children 0, 2
  CHECK(ix.Leaves().size() == 1);  // a dense root
  CHECK(ix.Validate());
}

TEST_CASE("a leaf at the minimum edge keeps any number", "[index][octree]") {
  IndexConfig cfg = SmallConfig(Strategy::kOctree, 1);
  cfg.min_edge_m = 2;
  auto ix = Index::Create(cfg).value();
  for (int i = 0; i < 5; ++i) (void)ix.Add(Sph(0.5 + 0.1 * i, 0.5, 0.5, 0.05), Mobility::kStatic).value();
  REQUIRE(ix.Validate());
  const auto leaves = ix.Leaves();
  const auto full = std::find_if(leaves.begin(), leaves.end(), [](const auto& l) { return l.second.size() == 5; });
  REQUIRE(full != leaves.end());
  CHECK(full->first.edge == 2.0);
}

TEST_CASE("location links name exactly the leaves that hold the primitive", "[index][octree]") {
  auto ix = Index::Create(SmallConfig(Strategy::kOctree, 1)).value();
  (void)ix.Add(Sph(2, 2, 2, 0.1), Mobility::kStatic).value();  // a cell corner: 8 leaves once split
  const PrimId b = ix.Add(Sph(6, 6, 6, 0.1), Mobility::kStatic).value();
  const PrimId a = ix.Add(Sph(4, 4, 4, 0.2), Mobility::kStatic).value();  // the centre: meets 8 octants
  REQUIRE(ix.Validate());
  const auto locs = ix.LocationsOf(a);
  CHECK(locs.size() >= 8);
  for (const Cell& c : locs) CHECK(MayIntersectCell(ix.Shape(a), c));
  std::set<std::tuple<double, double, double, double>> from_leaves;
  for (const auto& [cell, members] : ix.Leaves())
    if (std::count(members.begin(), members.end(), a))
      from_leaves.insert({cell.lo.x(), cell.lo.y(), cell.lo.z(), cell.edge});
  CHECK(from_leaves.size() == locs.size());
  (void)b;
}

TEST_CASE("neighbour finding: all 26 directions, neighbours of different sizes", "[index][octree]") {
  // A tree with cells of three sizes around node X, checked against a brute
  // force search: the deepest node no deeper than X that contains the centre
  // of X's equal-size neighbour.
  detail::Table table;
  Counters counters;
  table.counters = &counters;
  detail::Octree tree;
  tree.Init(&table, Vec3(0, 0, 0), 8, 5, 1, 512, 4096, 64);
  // Scatter small spheres so that some regions split deeper than others.
  std::mt19937_64 rng(7);
  for (int i = 0; i < 24; ++i) {
    detail::PrimRecord r;
    const Vec3 c = i < 16 ? Vec3(testing::D(rng, 0.2, 3.8), testing::D(rng, 0.2, 3.8), testing::D(rng, 0.2, 3.8))
                          : Vec3(testing::D(rng, 4.2, 7.8), testing::D(rng, 0.2, 7.8), testing::D(rng, 0.2, 7.8));
    r.shape = Sph(c.x(), c.y(), c.z(), 0.05);
    r.box = BoundsOf(r.shape);
    r.fat = r.shape;  // the membership shape: the shape itself (no margin)
    r.fat_box = r.box;
    r.active = true;
    table.prims.push_back(r);
    tree.EnsurePrims(i + 1);
    tree.Insert(i);
  }
  std::string why;
  REQUIRE(tree.Validate(&why));
  int checked = 0, larger = 0, smaller_split = 0, equal_leaf = 0;
  std::set<int> depths;
  for (int i = 0; i < tree.NumNodeSlots(); ++i) {
    const auto& n = tree.node(i);
    if (!n.in_use) continue;
    depths.insert(n.depth);
    for (const auto& d : kDirs) {
      const Vec3 centre = n.lo + n.edge * (Vec3(d[0], d[1], d[2]) + Vec3::Constant(0.5));
      int expected = -1;
      const bool inside = (centre.array() > 0).all() && (centre.array() < 8).all();
      if (inside) {
        for (int j = 0; j < tree.NumNodeSlots(); ++j) {
          const auto& m = tree.node(j);
          if (!m.in_use || m.depth > n.depth) continue;
          if ((centre.array() > m.lo.array()).all() && (centre.array() < (m.lo.array() + m.edge)).all())
            if (expected < 0 || m.depth > tree.node(expected).depth) expected = j;
        }
      }
      const int got = tree.Neighbour(i, d);
      INFO("node " << i << " depth " << int(n.depth) << " dir " << d[0] << d[1] << d[2]);
      REQUIRE(got == expected);
      ++checked;
      if (got >= 0) {
        if (tree.node(got).depth < n.depth) ++larger;
        else if (tree.node(got).IsSplit()) ++smaller_split;
        else ++equal_leaf;
      }
    }
  }
  CHECK(depths.size() >= 3);
  CHECK(checked > 26 * 20);
  CHECK(larger > 0);         // a larger leaf neighbour
  CHECK(smaller_split > 0);  // an equal-size neighbour that is split (smaller leaves)
  CHECK(equal_leaf > 0);
}

TEST_CASE("a primitive moving into each of the 26 neighbours is found there", "[index][octree]") {
  for (const auto& d : kDirs) {
    auto ix = Index::Create(SmallConfig(Strategy::kOctree, 1)).value();
    // Split the region around cell [2,4]^3 by crowding it.
    (void)ix.Add(Sph(3, 3, 3, 0.05), Mobility::kStatic).value();
    (void)ix.Add(Sph(3.2, 3.1, 2.9, 0.05), Mobility::kStatic).value();
    (void)ix.Add(Sph(1.3, 1.2, 1.1, 0.05), Mobility::kStatic).value();
    const PrimId m = ix.Add(Sph(3, 3, 3, 0.1), Mobility::kMoving).value();
    Primitive p = ix.Shape(m);
    for (int step = 0; step < 30; ++step) {  // 30 steps of 0.1 m towards d
      p.a = p.b = p.a + 0.1 * Vec3(d[0], d[1], d[2]).normalized() * 0.999;
      const Move mv{m, p};
      (void)ix.Step({&mv, 1});
      INFO("direction " << d[0] << d[1] << d[2] << " step " << step << ": " << Why(ix));
      REQUIRE(ix.Validate());
    }
  }
}

TEST_CASE("visit marks survive the counter's wrap", "[index][octree]") {
  // From 4 below the largest count (it wraps in the second step), and from
  // the largest count itself (the first update wraps). (Found by the full
  // mutation run of octree.cpp: the wrap's == made != survived, resetting
  // every mark in every update, so that only a start at the largest count
  // itself wraps the counter to 0 unreset.)
  for (const std::uint64_t start : {std::numeric_limits<std::uint64_t>::max() - 4, std::numeric_limits<std::uint64_t>::max()}) {
  INFO("start " << start);
  IndexConfig c = SmallConfig(Strategy::kOctree, 2);
  c.origin_m = Vec3::Constant(-4);
  auto ix = Index::Create(c).value();
  c.strategy = Strategy::kNaive;
  auto naive = Index::Create(c).value();
  std::mt19937_64 rng(11);
  testing::WorldSpec w{3, 6, 2.5, 0.6};
  std::vector<Primitive> shapes;
  for (int i = 0; i < 9; ++i) {
    shapes.push_back(testing::RandomPrimitive(rng, w));
    const Primitive& p = shapes.back();
    const Mobility mob = i < 3 ? Mobility::kMoving : Mobility::kStatic;
    (void)ix.Add(p, mob).value();
    (void)naive.Add(p, mob).value();
  }
  ix.SetCheckCounterForTest(start);
  for (int step = 0; step < 40; ++step) {  // 3 updates a step
    std::vector<Move> moves;
    for (int i = 0; i < 3; ++i) {
      shapes[i] = testing::Step(rng, shapes[i], 0.45, 2.5);
      moves.push_back({i, shapes[i]});
    }
    const auto p1 = Pairs(ix.Step(moves));
    const auto p2 = Pairs(naive.Step(moves));
    INFO("step " << step << ": " << Why(ix));
    REQUIRE(ix.Validate());
    REQUIRE(p1 == p2);
  }
  }
  // At the largest count itself, the next update wraps: a mover crossing
  // into the next octant in that update is found there.
  IndexConfig c = SmallConfig(Strategy::kOctree, 1);
  auto ix = Index::Create(c).value();
  (void)ix.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).value();
  (void)ix.Add(Sph(7, 7, 7, 0.1), Mobility::kStatic).value();  // the root splits
  const PrimId m = ix.Add(Sph(3.7, 1, 1, 0.1), Mobility::kMoving).value();
  ix.SetCheckCounterForTest(std::numeric_limits<std::uint64_t>::max());
  const Move across{m, Sph(4.15, 1, 1, 0.1)};  // 0.45 m, into octant 1
  (void)ix.Step({&across, 1});
  bool in_octant_1 = false;
  for (const Cell& cell : ix.LocationsOf(m)) in_octant_1 = in_octant_1 || cell.lo.x() == 4.0;
  CHECK(in_octant_1);
  CHECK(ix.Validate());
}

TEST_CASE("extension rule: moving primitives carry the full buffer, static ones none", "[index]") {
  for (Strategy s : kAllStrategies) {
    IndexConfig cfg = SmallConfig(s, 10);
    cfg.buffer_m = 0.05;
    auto ix = Index::Create(cfg).value();
    const PrimId st = ix.Add(Sph(2, 2, 2, 0.1), Mobility::kStatic).value();
    const PrimId mv = ix.Add(Sph(4, 4, 4, 0.1), Mobility::kMoving).value();
    const PrimId mv2 = ix.Add(Sph(6, 6, 6, 0.1), Mobility::kMoving).value();
    CHECK(ix.Shape(st).radius == 0.1);
    CHECK(ix.Shape(mv).radius == Approx(0.15));
    // Moving 0.04 m from the static sphere's surface: inside the buffer.
    std::vector<Move> moves{{mv, Sph(2.24, 2, 2, 0.1)}, {mv2, Sph(6, 6, 6, 0.1)}};
    INFO(ToString(s));
    auto r = ix.Step(moves);
    REQUIRE(r.pairs.size() == 1);
    CHECK(r.pairs[0].a == st);
    CHECK(r.pairs[0].b == mv);
    CHECK(r.pairs[0].distance_m == Approx(-0.01));
    // 0.06 m: outside the buffer (steps of at most min_edge 0.5 m).
    moves = {{mv, Sph(2.26, 2, 2, 0.1)}, {mv2, Sph(6, 6, 6, 0.1)}};
    CHECK(ix.Step(moves).pairs.empty());
    // Two moving spheres 0.09 m apart: within two buffers (mv2 jumps there:
    // a speed-bound event, and still exact).
    moves = {{mv, Sph(2.26, 2.4, 2, 0.1)}, {mv2, Sph(2.26 + 0.29, 2.4, 2, 0.1)}};
    r = ix.Step(moves);
    REQUIRE(r.pairs.size() == 1);
    CHECK(r.pairs[0].a == mv);
    CHECK(r.pairs[0].b == mv2);
  }
}

TEST_CASE("compatible pairs never warn, nor static-static pairs", "[index]") {
  for (Strategy s : kAllStrategies) {
    auto ix = Index::Create(SmallConfig(s, 10)).value();
    const PrimId a = ix.Add(Sph(2, 2, 2, 0.5), Mobility::kStatic).value();
    const PrimId b = ix.Add(Sph(2.5, 2, 2, 0.5), Mobility::kStatic).value();  // overlapping statics
    const PrimId m = ix.Add(Sph(2, 2.5, 2, 0.5), Mobility::kMoving).value();
    REQUIRE(ix.SetCompatible(a, m).ok());
    CHECK(ix.IsCompatible(m, a));
    const Move mv{m, Sph(2, 2.5, 2, 0.5)};
    const auto r = ix.Step({&mv, 1});
    INFO(ToString(s));
    REQUIRE(r.pairs.size() == 1);
    CHECK(r.pairs[0].a == b);
    CHECK(r.pairs[0].b == m);
  }
}

TEST_CASE("bad input in a step becomes an event and changes nothing", "[index][errors]") {
  auto ix = Index::Create(SmallConfig()).value();
  const PrimId s = ix.Add(Sph(2, 2, 2, 0.5), Mobility::kStatic).value();
  const PrimId m = ix.Add(Sph(4, 4, 4, 0.5), Mobility::kMoving).value();
  Primitive nan = Sph(4, 4, 4, 0.5);
  nan.a.x() = std::numeric_limits<double>::quiet_NaN();
  const Primitive cap = Primitive::Capsule(Vec3(4, 4, 4), Vec3(4, 4, 5), 0.1).value();
  std::vector<Move> moves{{99, Sph(4, 4, 4, 0.5)}, {s, Sph(2, 2, 2, 0.5)}, {m, nan}, {m, cap}};
  const auto r = ix.Step(moves);
  REQUIRE(r.events.size() == 4);
  for (const auto& e : r.events) CHECK(e.kind == EventKind::kBadInput);
  CHECK(ix.Shape(m).a == Vec3(4, 4, 4));
  CHECK(ix.Validate());
}

// --- Differential: every strategy against naive, Validate after each step ---

namespace {

struct Run {
  std::vector<std::vector<std::pair<PrimId, PrimId>>> pairs;  // per strategy, last step
  int steps = 0;
  long total_pairs = 0;
  long speed_events = 0;
};

// Builds one seeded world in every strategy, drives them with the same moves,
// and checks agreement and validity at every step.
struct BudgetSeen {
  long refusals = 0, fallback = 0, worlds = 0, skipped = 0;
};

// With `budget`, every strategy but the reference runs under a tight node
// and membership budget (X7): refused splits and primitives on the fallback
// must not change a single pair.
void DifferentialRun(std::uint64_t seed, int steps, double step_scale, long* total_pairs, long* events,
                     long* unchanged_seen, BudgetSeen* budget = nullptr) {
  std::mt19937_64 rng(seed);
  IndexConfig base;
  base.origin_m = Vec3::Constant(-4);
  base.root_edge_m = 8;
  const int k = 3 + static_cast<int>(rng() % 4);  // min edge 1 .. 1/8 m
  base.min_edge_m = std::ldexp(8.0, -k);
  base.split_threshold = 1 + static_cast<int>(rng() % 12);
  base.grid_cells = 4 + static_cast<int>(rng() % 12);
  base.buffer_m = testing::D(rng, 0, 0.1);
  testing::WorldSpec w;
  w.moving = 2 + static_cast<int>(rng() % 6);
  w.statics = static_cast<int>(rng() % 20);
  w.extent_m = 1.25;
  w.size_m = 0.3 + testing::U(rng, 0, 0.6);
  const int nprims = w.moving + w.statics;
  const int node_budget = 9 + static_cast<int>(rng() % 120);
  const int entry_budget = nprims + 1 + static_cast<int>(rng() % (3 * nprims + 8));
  // Every optimization switch, on or off at random per strategy: none may
  // change the result.
  std::vector<Index> ix;
  for (Strategy s : kAllStrategies) {
    IndexConfig c = base;
    c.strategy = s;
    if (seed % 2 == 0) {
      c.optimizations.redundant_test_elimination = rng() % 2;
      c.optimizations.direction_filter = rng() % 2;
      c.optimizations.inside_node_check = rng() % 2;
      c.optimizations.bbox_prefilter = rng() % 2;
      c.optimizations.carry_unchanged = rng() % 2;
    }
    // The paying split rule (d) in one world in four (no rng draw: the other
    // worlds stay as they were).
    c.optimizations.split_must_pay = !budget && seed % 4 == 2;
    if (budget) {
      c.node_budget = node_budget;
      c.entry_budget = entry_budget;
    }
    ix.push_back(Index::Create(c).value());
  }
  {  // the reference: naive with every optimization off (no carried pairs)
    IndexConfig c = base;
    c.strategy = Strategy::kNaive;
    c.optimizations = Optimizations{false, false, false, false, false};
    ix.push_back(Index::Create(c).value());
  }
  std::vector<Primitive> shapes;
  for (int i = 0; i < w.moving + w.statics; ++i) {
    shapes.push_back(testing::RandomPrimitive(rng, w));
    const Mobility mob = i < w.moving ? Mobility::kMoving : Mobility::kStatic;
    for (auto& x : ix) {
      const auto added = x.Add(shapes.back(), mob);
      if (budget && !added.ok()) {  // the budget refused the set-up: a located error, not a world to run
        CHECK(added.error().budget);
        ++budget->skipped;
        return;
      }
      REQUIRE(added.ok());
    }
  }
  if (budget) ++budget->worlds;
  // Consecutive movers are compatible, like consecutive links of an arm.
  for (int i = 1; i < w.moving; i += 2)
    for (auto& x : ix) REQUIRE(x.SetCompatible(i - 1, i).ok());
  for (int t = 0; t < steps; ++t) {
    std::vector<Move> moves;
    for (int i = 0; i < w.moving; ++i) {
      const auto what = rng() % 5;
      if (what == 0) continue;  // not every primitive is listed every step
      if (what > 1) shapes[i] = testing::Step(rng, shapes[i], base.min_edge_m * step_scale, w.extent_m);
      moves.push_back({i, shapes[i]});  // what == 1: listed, unchanged (its pairs may be carried)
    }
    std::vector<std::pair<PrimId, PrimId>> ref;
    for (std::size_t s = 0; s < ix.size(); ++s) {
      const StepReport r = ix[s].Step(moves);
      const auto got = Pairs(r);
      std::string why;
      const bool valid = ix[s].Validate(&why);
      const std::size_t n_strategies = std::size(kAllStrategies);
      INFO("seed " << seed << " step " << t << " strategy "
                   << (s < n_strategies ? ToString(kAllStrategies[s]) : "naive, no optimizations (reference)") << ": " << why);
      REQUIRE(valid);
      if (s == n_strategies) {  // the reference
        for (const auto& e : r.events) *events += e.kind == EventKind::kSpeedBound;
      }
      if (s == 0) ref = got;
      else REQUIRE(got == ref);
      if (s == 0) *unchanged_seen += static_cast<long>(r.counters.unchanged);
      if (budget && s < n_strategies) {
        budget->refusals += static_cast<long>(r.counters.budget_refusals);
        budget->fallback += static_cast<long>(r.counters.fallback_prims);
        const bool reported = std::any_of(r.events.begin(), r.events.end(),
                                          [](const IndexEvent& e) { return e.kind == EventKind::kBudget; });
        REQUIRE(reported == (r.counters.budget_refusals > 0 || r.counters.fallback_prims > 0));
      }
    }
    *total_pairs += static_cast<long>(ref.size());
  }
}

}  // namespace

TEST_CASE("X1 X2: every strategy reports the same pairs as naive, Validate after every step", "[index][differential]") {
  long pairs = 0, events = 0, unchanged = 0;
  int cycles = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    DifferentialRun(seed, 150, 1.0, &pairs, &events, &unchanged);
    cycles += 150;
  }
  WARN("differential: " << cycles << " cycles x 5 strategies and a reference without optimizations, " << pairs
       << " imminent pairs, " << events << " speed events, " << unchanged << " unchanged primitives carried (octree)");
  CHECK(unchanged > 1000);  // carried pairs are exercised
  CHECK(cycles >= 6000);
  CHECK(pairs > 2000);  // the worlds are not trivially empty
  CHECK(events == 0);  // within the bound: no speed events
}

TEST_CASE("X7: under tight node and membership budgets every strategy still reports naive's pairs", "[index][differential][budget]") {
  long pairs = 0, events = 0, unchanged = 0;
  BudgetSeen seen;
  for (std::uint64_t seed = 201; seed <= 260; ++seed) DifferentialRun(seed, 100, 1.0, &pairs, &events, &unchanged, &seen);
  WARN("budget: " << seen.worlds << " worlds run, " << seen.skipped << " refused at set-up, " << seen.refusals
       << " splits refused, " << seen.fallback << " primitive-steps on the naive fallback, " << pairs << " pairs");
  CHECK(seen.worlds >= 20);
  CHECK(seen.refusals > 100);  // the node budget bites
  CHECK(seen.fallback > 100);  // the membership budget bites
  CHECK(pairs > 1000);
}

TEST_CASE("X4: beyond the speed bound the violation is reported and nothing is missed", "[index][differential]") {
  long pairs = 0, events = 0, unchanged = 0;
  for (std::uint64_t seed = 101; seed <= 112; ++seed) DifferentialRun(seed, 60, 3.0, &pairs, &events, &unchanged);
  WARN("beyond the bound: 720 cycles x 5 strategies, " << pairs << " imminent pairs, " << events << " speed events");
  CHECK(events > 0);
  CHECK(pairs > 20);
}

TEST_CASE("carried pairs: an unchanged primitive keeps its pairs, and a set-up change is seen", "[index]") {
  using P = std::vector<std::pair<PrimId, PrimId>>;
  for (Strategy st : kAllStrategies) {
    INFO(ToString(st));
    auto ix = Index::Create(SmallConfig(st, 2)).value();
    const Primitive m = Sph(1, 1, 1, 0.3);
    REQUIRE(ix.Add(m, Mobility::kMoving).ok());                     // 0
    REQUIRE(ix.Add(Sph(1.5, 1, 1, 0.3), Mobility::kStatic).ok());   // 1: overlaps 0
    REQUIRE(ix.Add(Sph(3, 3, 3, 0.3), Mobility::kStatic).ok());     // 2: far
    const Move hold{0, m};
    CHECK(Pairs(ix.Step({&hold, 1})) == P{{0, 1}});
    StepReport r = ix.Step({&hold, 1});
    CHECK(r.counters.unchanged == 1);  // carried, not retested
    CHECK(r.counters.prim_prim_tests == 0);
    CHECK(Pairs(r) == P{{0, 1}});
    // Not listed: no pair reported (only listed primitives report).
    CHECK(Pairs(ix.Step({})).empty());
    // Listed again after a gap: tested afresh, not carried.
    r = ix.Step({&hold, 1});
    CHECK(r.counters.unchanged == 0);
    CHECK(Pairs(r) == P{{0, 1}});
    // A static added next to the unchanged primitive is found.
    REQUIRE(ix.Add(Sph(0.6, 1, 1, 0.2), Mobility::kStatic).ok());   // 3
    CHECK(Pairs(ix.Step({&hold, 1})) == P{{0, 1}, {0, 3}});
    CHECK(Pairs(ix.Step({&hold, 1})) == P{{0, 1}, {0, 3}});
    // A pair made compatible disappears at once; a removed primitive too.
    REQUIRE(ix.SetCompatible(0, 1).ok());
    CHECK(Pairs(ix.Step({&hold, 1})) == P{{0, 3}});
    REQUIRE(ix.Remove(3).ok());
    CHECK(Pairs(ix.Step({&hold, 1})).empty());
    CHECK(Why(ix).empty());
  }
}

TEST_CASE("X5: the same input gives the same report stream", "[index]") {
  const auto stream = [](std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    IndexConfig c;
    c.buffer_m = 0.05;
    auto ix = Index::Create(c).value();
    testing::WorldSpec w;
    w.extent_m = 1.0;
    std::vector<Primitive> shapes;
    for (int i = 0; i < 12; ++i) {
      shapes.push_back(testing::RandomPrimitive(rng, w));
      (void)ix.Add(shapes.back(), i < 5 ? Mobility::kMoving : Mobility::kStatic).value();
    }
    std::vector<PairHit> all;
    for (int t = 0; t < 200; ++t) {
      std::vector<Move> moves;
      for (int i = 0; i < 5; ++i) {
        shapes[i] = testing::Step(rng, shapes[i], 1.0 / 32, 2.0);
        moves.push_back({i, shapes[i]});
      }
      const auto r = ix.Step(moves);
      all.insert(all.end(), r.pairs.begin(), r.pairs.end());
    }
    return all;
  };
  const auto a = stream(5), b = stream(5);
  CHECK(!a.empty());
  CHECK(a == b);  // bit-identical distances too (PairHit compares doubles exactly)
}

TEST_CASE("speed guard off: a jump past the minimum edge corrupts the index (negative control)", "[index][negative]") {
  // The guard is what keeps the incremental update exact when its assumption
  // breaks. With it switched off, a primitive that jumps several cells is not
  // found in the leaves it jumped into, and Validate catches it.
  IndexConfig c = SmallConfig(Strategy::kOctree, 1);
  c.min_edge_m = 0.5;
  c.speed_guard = false;
  // A row of small statics along x splits the region down to 0.5 m leaves.
  const auto build = [](Index& ix) {
    for (int k = 0; k < 12; ++k) (void)ix.Add(Sph(0.25 + 0.5 * k, 0.25, 0.25, 0.05), Mobility::kStatic).value();
    return ix.Add(Sph(0.25, 0.75, 0.25, 0.1), Mobility::kMoving).value();
  };
  auto ix = Index::Create(c).value();
  const PrimId m = build(ix);
  REQUIRE(ix.Validate());
  const Move mv{m, Sph(3.25, 0.75, 0.25, 0.1)};  // 3 m: six leaves in one step
  const auto r = ix.Step({&mv, 1});
  CHECK(r.events.empty());  // nothing reported
  std::string why;
  CHECK_FALSE(ix.Validate(&why));
  CHECK_THAT(why, Catch::Contains("but is not in it"));
  // The same jump with the guard on: reported, repaired.
  c.speed_guard = true;
  auto guarded = Index::Create(c).value();
  (void)build(guarded);
  const auto g = guarded.Step({&mv, 1});
  REQUIRE(g.events.size() == 1);
  CHECK(g.events[0].kind == EventKind::kSpeedBound);
  CHECK(g.events[0].value_m == Approx(3.0));
  CHECK(guarded.Validate());
}

TEST_CASE("speed guard off: the grid's incremental update misses a jump too, and Validate names it (negative control)",
          "[index][negative][grid]") {
  // Found by mutation analysis: no test made the grid's Validate fail, so a
  // Validate that always passed went unnoticed. The grid's incremental
  // update moves a primitive between neighbouring cells (edge 1 m here); a
  // jump of three cells with the guard off leaves it out of the cell it
  // reached.
  IndexConfig c = SmallConfig(Strategy::kGrid, 1);
  c.speed_guard = false;
  auto ix = Index::Create(c).value();
  const PrimId m = ix.Add(Sph(0.5, 0.5, 0.5, 0.1), Mobility::kMoving).value();
  (void)ix.Add(Sph(3.5, 0.5, 0.5, 0.1), Mobility::kStatic).value();
  REQUIRE(ix.Validate());
  const Move mv{m, Sph(3.5, 0.5, 0.5, 0.1)};
  (void)ix.Step({&mv, 1});
  std::string why;
  CHECK_FALSE(ix.Validate(&why));
  CHECK_THAT(why, Catch::Contains("meets grid cell") && Catch::Contains("but is not in it"));
  c.speed_guard = true;
  auto guarded = Index::Create(c).value();
  const PrimId g = guarded.Add(Sph(0.5, 0.5, 0.5, 0.1), Mobility::kMoving).value();
  (void)guarded.Add(Sph(3.5, 0.5, 0.5, 0.1), Mobility::kStatic).value();
  const Move gm{g, Sph(3.5, 0.5, 0.5, 0.1)};
  const auto r = guarded.Step({&gm, 1});
  CHECK(guarded.Validate());
  bool collision = false;
  for (const auto& p : r.pairs) collision = collision || p.a == g || p.b == g;
  CHECK(collision);  // it now overlaps the static one
}

// The same jump back into cell 0 leaves the primitive in no cell at all (its
// old cell left, the new one no neighbour of it): Validate checks cell 0 as
// well, and the next move, finding no membership, inserts it afresh. Found by
// the full mutation run of grid.cpp: Validate's loop could start at cell 1,
// and that insert be dropped, unseen.
TEST_CASE("grid, guard off: a jump into cell 0 leaves it in no cell, Validate says so, the next move inserts it", "[index][grid][guard]") {
  IndexConfig c = SmallConfig(Strategy::kGrid, 1);
  c.speed_guard = false;
  auto ix = Index::Create(c).value();
  const PrimId m = ix.Add(Sph(3.5, 0.5, 0.5, 0.1), Mobility::kMoving).value();
  const auto members = [&] { return LeafMemberships(ix, m); };
  REQUIRE(members() == 1);
  REQUIRE(ix.Validate());
  const Move jump{m, Sph(0.5, 0.5, 0.5, 0.1)};  // three cells in one step
  (void)ix.Step({&jump, 1});
  CHECK(members() == 0);
  std::string why;
  CHECK_FALSE(ix.Validate(&why));
  CHECK_THAT(why, Catch::Contains("meets grid cell 0 but is not in it"));
  const Move nudge{m, Sph(0.625, 0.5, 0.5, 0.1)};
  (void)ix.Step({&nudge, 1});
  CHECK(members() == 1);
  CHECK(ix.Validate());
}

// A table of 20 spheres of radius 0.1 m spread over [0.3, 7.7]^3 (seed 11),
// for the tests that build a standalone octree or grid over it and corrupt
// it behind its back.
struct TwentySpheres {
  detail::Table table;
  Counters counters;
  TwentySpheres() {
    table.counters = &counters;
    std::mt19937_64 rng(11);
    for (int i = 0; i < 20; ++i) {
      detail::PrimRecord r;
      r.shape = Sph(testing::D(rng, 0.3, 7.7), testing::D(rng, 0.3, 7.7), testing::D(rng, 0.3, 7.7), 0.1);
      r.box = BoundsOf(r.shape);
      r.fat = r.shape;  // the membership shape: the shape itself (no margin)
      r.fat_box = r.box;
      r.active = true;
      table.prims.push_back(r);
    }
  }
};

TEST_CASE("Validate sees each corruption a bug could leave: the octree's and the grid's self-checks can fail",
          "[index][validate][negative]") {
  // Found by mutation analysis: Validate's failure paths never ran (no
  // public operation corrupts the structure), so a Validate weakened to
  // pass anything survived. Here the table under a standalone octree and
  // grid is corrupted behind their backs, one way at a time, and each
  // corruption is named.
  using World = TwentySpheres;
  const auto move_away = [](detail::PrimRecord& r) {
    r.shape = Sph(r.shape.a.x() < 4 ? 7.5 : 0.5, r.shape.a.y() < 4 ? 7.5 : 0.5, r.shape.a.z() < 4 ? 7.5 : 0.5, 0.1);
    r.box = BoundsOf(r.shape);
    r.fat = r.shape;  // the membership shape: the shape itself (no margin)
    r.fat_box = r.box;
  };
  const auto unlisted = [](detail::Table& t) {
    detail::PrimRecord r = t.prims[0];
    r.shape = Sph(4.1, 4.1, 4.1, 0.1);
    r.box = BoundsOf(r.shape);
    r.fat = r.shape;  // the membership shape: the shape itself (no margin)
    r.fat_box = r.box;
    t.prims.push_back(r);  // active, in no leaf
  };
  for (int which = 0; which < 2; ++which) {
    const bool grid = which == 1;
    INFO((grid ? "grid" : "octree"));
    for (int corruption = 0; corruption < (grid ? 3 : 4); ++corruption) {
      INFO("corruption " << corruption);
      World w;
      detail::Octree tree;
      detail::Grid g;
      if (grid) {
        g.Init(&w.table, Vec3(0, 0, 0), 1.0, 8, 4096, 64);
        g.EnsurePrims(21);
      } else {
        tree.Init(&w.table, Vec3(0, 0, 0), 8, 5, 1, 512, 4096, 64);
        tree.EnsurePrims(21);
      }
      for (int i = 0; i < 20; ++i) grid ? g.Insert(i) : tree.Insert(i);
      std::string why;
      REQUIRE((grid ? g.Validate(&why) : tree.Validate(&why)));
      std::string want;
      switch (corruption) {
        case 0:  // removed without being taken out of its leaves
          w.table.prims[3].active = false;
          want = grid ? "holds primitive 3 wrongly" : "holds a removed primitive 3";
          break;
        case 1:  // moved without an update
          move_away(w.table.prims[5]);
          want = grid ? "wrongly" : "primitive 5";
          break;
        case 2:  // added without an insertion
          unlisted(w.table);
          want = "primitive 20 meets";
          break;
        default:  // the table lost a primitive a leaf still lists (octree only: the grid indexes by id)
          w.table.prims.pop_back();
          want = "holds a removed primitive 19";
          break;
      }
      why.clear();
      CHECK_FALSE((grid ? g.Validate(&why) : tree.Validate(&why)));
      CHECK_THAT(why, Catch::Contains(want));
    }
  }
}

// The test-only access that octree.h and membership.h befriend: the octree's
// nodes and the membership pool, writable, so that one invariant at a time can
// be broken behind the structure's back.
namespace octoguard::detail {
struct OctreeTestAccess {
  static std::vector<Octree::Node>& Nodes(Octree& t) { return t.nodes_; }
  static Membership& Links(Octree& t) { return t.m_; }
};
struct MembershipTestAccess {
  static Membership::Entry& At(Membership& m, std::int32_t e) { return m.e_[e]; }
  static std::int32_t& CountIn(Membership& m, std::int32_t c) { return m.c_[c].count; }
  static std::int32_t& CountOf(Membership& m, std::int32_t p) { return m.p_[p].count; }
  static std::int32_t& HeadOf(Membership& m, std::int32_t p) { return m.p_[p].head; }
  static std::int32_t Push(Membership& m, const Membership::Entry& x) {
    m.e_.push_back(x);
    return static_cast<std::int32_t>(m.e_.size()) - 1;
  }
};
}  // namespace octoguard::detail

TEST_CASE("Validate names every broken invariant of the octree: its nodes and their tiling and the leaf lists and the location links",
          "[index][validate][negative]") {
  // Each check of Octree::Validate, shown failing alone (MC/DC of its
  // decisions; mutation analysis found them never failing): a tree of 20
  // spheres (N = 1, root edge 8 m, minimum edge 0.25 m), seven of them
  // removed so that merges leave free node slots, then one field broken.
  using detail::MembershipTestAccess;
  using detail::Octree;
  using detail::OctreeTestAccess;
  using MA = MembershipTestAccess;
  using detail::Membership;
  struct Case {
    const char* what;
    std::function<void(Octree&, detail::Table&)> corrupt;
    std::string want;  // a part of Validate's message; "" = any
  };
  // Nodes the cases need, found in the tree they corrupt.
  const auto leaf_with_members = [](Octree& t, int at_least) {
    auto& nodes = OctreeTestAccess::Nodes(t);
    for (int i = 0; i < static_cast<int>(nodes.size()); ++i)
      if (nodes[i].in_use && !nodes[i].IsSplit() && t.links().CountIn(i) >= at_least) return i;
    return -1;
  };
  const auto free_slot = [](Octree& t) {
    auto& nodes = OctreeTestAccess::Nodes(t);
    for (int i = 0; i < static_cast<int>(nodes.size()); ++i)
      if (!nodes[i].in_use) return i;
    return -1;
  };
  const auto tile = [](const char* what, std::function<void(Octree::Node&)> f) {
    return Case{what,
                [f](Octree& t, detail::Table&) {
                  auto& nodes = OctreeTestAccess::Nodes(t);
                  f(nodes[nodes[0].first_child + 3]);
                },
                "children of node 0 do not tile it (child 3)"};
  };
  // A location entry of primitive 2 naming container c, put first on its list.
  const auto location_to = [](std::function<std::int32_t(Octree&)> container) {
    return [container](Octree& t, detail::Table&) {
      Membership& m = OctreeTestAccess::Links(t);
      const std::int32_t c = container(t);
      REQUIRE(c != -2);
      Membership::Entry x;
      x.prim = 2;
      x.container = c;
      x.next_p = MA::HeadOf(m, 2);
      MA::HeadOf(m, 2) = MA::Push(m, x);
    };
  };
  const std::vector<Case> cases = {
      {"root not in use", [](Octree& t, detail::Table&) { OctreeTestAccess::Nodes(t)[0].in_use = false; },
       "the root is not in use or has a parent (in use 0, parent -1)"},
      {"root with a parent", [](Octree& t, detail::Table&) { OctreeTestAccess::Nodes(t)[0].parent = 1; },
       "the root is not in use or has a parent (in use 1, parent 1)"},
      {"an internal node holds a primitive",
       [](Octree& t, detail::Table&) { OctreeTestAccess::Links(t).Add(0, 4, nullptr); }, "internal node 0 holds 1 primitives"},
      tile("a child not in use", [](Octree::Node& c) { c.in_use = false; }),
      tile("a child with another parent", [](Octree::Node& c) { c.parent = 12345; }),
      tile("a child with another number", [](Octree::Node& c) { c.child_no = 4; }),
      tile("a child at another depth", [](Octree::Node& c) { c.depth += 1; }),
      tile("a child of another edge", [](Octree::Node& c) { c.edge *= 2; }),
      tile("a child moved", [](Octree::Node& c) { c.lo.y() += 1e-9; }),
      tile("a child with another x index", [](Octree::Node& c) { c.ix += 1; }),
      tile("a child with another y index", [](Octree::Node& c) { c.iy += 1; }),
      tile("a child with another z index", [](Octree::Node& c) { c.iz += 1; }),
      {"a split node that should have merged", [](Octree& t, detail::Table&) { t.SetSplitThreshold(1000); }, "is mergeable"},
      {"a leaf above N, not dense, above the minimum edge", [](Octree& t, detail::Table&) { t.SetSplitThreshold(0); },
       "> N primitives above the minimum edge"},
      {"an entry on the wrong leaf's list",
       [&](Octree& t, detail::Table&) {
         const int l = leaf_with_members(t, 1);
         REQUIRE(l >= 0);
         MA::At(OctreeTestAccess::Links(t), t.links().FirstIn(l)).container = l == 1 ? 2 : 1;
       },
       "in the wrong leaf list"},
      {"a leaf lists a negative id",
       [&](Octree& t, detail::Table&) {
         // A leaf with members whose parent also has a split child, so the
         // parent stays unmergeable whatever the leaf lists.
         int l = -1;
         for (int i = 1; i < t.NumNodeSlots() && l < 0; ++i) {
           if (!t.node(i).in_use || t.node(i).IsSplit() || t.links().CountIn(i) == 0) continue;
           const Octree::Node& parent = t.node(t.node(i).parent);
           for (int c = 0; c < 8; ++c)
             if (t.node(parent.first_child + c).IsSplit()) l = i;
         }
         REQUIRE(l >= 0);
         MA::At(OctreeTestAccess::Links(t), t.links().FirstIn(l)).prim = -1;
       },
       "holds a removed primitive -1"},
      {"a leaf lists a primitive twice",
       [&](Octree& t, detail::Table&) {
         const int l = leaf_with_members(t, 1);
         REQUIRE(l >= 0);
         Membership& m = OctreeTestAccess::Links(t);
         m.Add(l, m.At(m.FirstIn(l)).prim, nullptr);
       },
       "twice"},
      {"a leaf's count is wrong",
       [&](Octree& t, detail::Table&) {
         const int l = leaf_with_members(t, 1);
         REQUIRE(l >= 0);
         MA::CountIn(OctreeTestAccess::Links(t), l) -= 1;
       },
       "count mismatch"},
      {"a location list holds another primitive's entry",
       [](Octree& t, detail::Table&) {
         Membership& m = OctreeTestAccess::Links(t);
         MA::HeadOf(m, 2) = m.FirstOf(3);
       },
       "location link of 2 names another primitive"},
      {"a location link to a negative node", location_to([](Octree&) { return -1; }), "location link of 2 names a node -1"},
      {"a location link past the pool",
       location_to([](Octree& t) { return static_cast<std::int32_t>(OctreeTestAccess::Nodes(t).size()); }),
       "that is not a leaf"},
      {"a location link to a free node slot", location_to([&](Octree& t) { return free_slot(t) < 0 ? -2 : free_slot(t); }),
       "that is not a leaf"},
      {"a location link to a split node", location_to([](Octree&) { return 0; }), "location link of 2 names a node 0"},
      {"a location count is wrong", [](Octree& t, detail::Table&) { MA::CountOf(OctreeTestAccess::Links(t), 2) += 1; },
       "location count of 2 is wrong"},
      // Primitive 0, the first of each per-primitive loop (mutation analysis:
      // a loop starting at 1 survived with every case on primitive 2).
      {"primitive 0's location count is wrong",
       [](Octree& t, detail::Table&) { MA::CountOf(OctreeTestAccess::Links(t), 0) += 1; }, "location count of 0 is wrong"},
      {"primitive 0 left out of a leaf it meets",
       [](Octree& t, detail::Table&) {
         // One of its leaves whose parent also has a split child, so that no
         // parent becomes mergeable when the leaf forgets it.
         Membership& m = OctreeTestAccess::Links(t);
         std::int32_t entry = -1;
         for (std::int32_t e = m.FirstOf(0); e != -1 && entry < 0; e = m.At(e).next_p) {
           const Octree::Node& parent = t.node(t.node(m.At(e).container).parent);
           for (int c = 0; c < 8; ++c)
             if (t.node(parent.first_child + c).IsSplit()) entry = e;
         }
         REQUIRE(entry >= 0);
         m.Erase(entry);
       },
       "primitive 0 meets leaf"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    TwentySpheres w;
    detail::Table& table = w.table;
    Octree tree;
    tree.Init(&table, Vec3(0, 0, 0), 8, 5, 1, 512, 4096, 64);
    tree.EnsurePrims(20);
    for (int i = 0; i < 20; ++i) tree.Insert(i);
    for (int i = 7; i < 20; i += 2) {  // merges free node slots
      tree.Remove(i);
      table.prims[i].active = false;
    }
    std::string why;
    REQUIRE(tree.Validate(&why));
    REQUIRE(tree.node(0).IsSplit());
    REQUIRE(free_slot(tree) >= 0);
    c.corrupt(tree, table);
    why.clear();
    CHECK_FALSE(tree.Validate(&why));
    INFO(why);
    CHECK_THAT(why, Catch::Contains(c.want));
    CHECK_FALSE(tree.Validate(nullptr));  // no message asked for: the verdict alone
    std::string earlier = "an earlier message";
    CHECK_FALSE(tree.Validate(&earlier));
    CHECK(earlier == "an earlier message");  // the first message is kept
  }
}

TEST_CASE("Validate's mergeable check: each primitive of the children counted once, and exactly N is mergeable",
          "[index][validate][negative]") {
  // Found by mutation analysis (octree.cpp, Validate): the distinct count
  // starting at 1, counting a primitive once per child it meets, or
  // comparing with < instead of <=, all survived. Three spheres under a
  // root split once: one in child 0, one straddling x = 4 between children
  // 2 and 3, one in child 7; four memberships, three distinct primitives.
  using detail::Octree;
  detail::Table table;
  Counters counters;
  table.counters = &counters;
  for (const Primitive& p : {Sph(1, 1, 1, 0.1), Sph(4, 6, 1, 0.1), Sph(5, 5, 5, 0.1)}) {
    detail::PrimRecord r;
    r.shape = p;
    r.box = BoundsOf(p);
    r.fat = r.shape;  // the membership shape: the shape itself (no margin)
    r.fat_box = r.box;
    r.active = true;
    table.prims.push_back(r);
  }
  Octree tree;
  tree.Init(&table, Vec3(0, 0, 0), 8, 5, 1, 512, 4096, 64);
  tree.EnsurePrims(3);
  for (int i = 0; i < 3; ++i) tree.Insert(i);
  std::string why;
  REQUIRE(tree.Validate(&why));
  REQUIRE(tree.node(0).IsSplit());
  int memberships = 0;
  for (int c = 0; c < 8; ++c) {
    REQUIRE_FALSE(tree.node(tree.node(0).first_child + c).IsSplit());
    memberships += tree.links().CountIn(tree.node(0).first_child + c);
  }
  REQUIRE(memberships == 4);
  tree.SetSplitThreshold(2);  // 3 > 2: the split is due
  CHECK(tree.Validate(&why));
  CHECK(why.empty());
  tree.SetSplitThreshold(3);  // 3 <= 3: the children should have merged
  CHECK_FALSE(tree.Validate(&why));
  CHECK(why == "node 0 is mergeable: its children hold 3");
}

TEST_CASE("Stats counts the tree: nodes, leaves, depth, empty leaves and both means, by hand and against Leaves()",
          "[index][octree]") {
  // Found by mutation analysis: no test read TreeStats beyond `nodes`, so
  // every other field's arithmetic survived.
  auto ix = Index::Create(SmallConfig(Strategy::kOctree, 1)).value();
  const auto check = [&](int nodes, int leaves, int depth, int empty, double per_leaf, double per_prim) {
    const TreeStats s = ix.Stats();
    CHECK(s.nodes == nodes);
    CHECK(s.leaves == leaves);
    CHECK(s.depth == depth);
    CHECK(s.empty_leaves == empty);
    CHECK(s.mean_prims_per_nonempty_leaf == per_leaf);
    CHECK(s.mean_leaves_per_prim == per_prim);
  };
  check(1, 1, 0, 1, 0.0, 0.0);  // the empty root
  const PrimId a = ix.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).value();
  check(1, 1, 0, 0, 1.0, 1.0);
  REQUIRE(ix.Add(Sph(5, 5, 5, 0.1), Mobility::kStatic).ok());
  check(9, 8, 1, 6, 1.0, 1.0);  // N = 1: the root splits; children 0 and 7 hold one each
  REQUIRE(ix.Add(Sph(4, 6, 1, 0.1), Mobility::kStatic).ok());
  check(9, 8, 1, 4, 1.0, 4.0 / 3);  // straddles x = 4: children 2 and 3
  REQUIRE(ix.Remove(a).ok());
  // The root merges back: for the two static primitives left the split
  // does not pay (the split rule's (d): cost 2 + 1 = 3 as one leaf, 1 + 1 +
  // 1 in three children). The removed primitive is not counted: 2
  // memberships of the 2 active primitives, of 3 in the table.
  check(1, 1, 0, 0, 2.0, 1.0);
  REQUIRE(ix.Validate());

  // A deeper tree, against its own leaves.
  std::mt19937_64 rng(7);
  for (int i = 0; i < 30; ++i)
    REQUIRE(ix.Add(Sph(testing::D(rng, 0.7, 7.3), testing::D(rng, 0.7, 7.3), testing::D(rng, 0.7, 7.3),
                       testing::D(rng, 0.05, 0.6)),
                   Mobility::kMoving)
                .ok());
  const auto leaves = ix.Leaves();
  int empty = 0, nonempty = 0, depth = 0;
  long members = 0;
  for (const auto& [cell, prims] : leaves) {
    if (prims.empty()) ++empty;
    else ++nonempty;
    members += static_cast<long>(prims.size());
    depth = std::max(depth, static_cast<int>(std::lround(std::log2(8.0 / cell.edge))));
  }
  const int n = static_cast<int>(leaves.size());
  REQUIRE(depth >= 2);
  REQUIRE((n - 1) % 7 == 0);  // each split turns one leaf into eight
  check(n + (n - 1) / 7, n, depth, empty, double(members) / nonempty, double(members) / 32);
}

TEST_CASE("a move of exactly the guard bound is an incremental update: one beyond it is reported and re-inserted",
          "[index][guard]") {
  // Found by mutation analysis (index.cpp: the update's `displacement >
  // limit` made >= survived): the bound is inclusive, as Octree::Update's
  // contract (a change of at most the minimum edge) and the speed event are.
  // At x = 0 the displacement of a sphere moved by b along x is b exactly.
  IndexConfig c = SmallConfig(Strategy::kOctree, 1);
  c.optimizations.fat_margin_edges = 0;  // the rule for exact-shape memberships (box memberships: membership_shape_test.cpp)
  c.origin_m = Vec3(-4, -4, -4);
  const double b = GuardBound(c);
  REQUIRE(b > 0);
  REQUIRE(b < c.min_edge_m);
  for (const double d : {b, std::nextafter(b, 1.0)}) {
    INFO("move of " << d << " m, bound " << b << " m");
    auto ix = Index::Create(c).value();
    const PrimId s = ix.Add(Sph(0, 0.1, 0.1, 0.05), Mobility::kMoving).value();
    REQUIRE(ix.Add(Sph(0.3, 0.1, 0.1, 0.05), Mobility::kStatic).ok());  // a leaf-mate: the tree is split
    Move m{s, Sph(0, 0.1, 0.1, 0.05)};
    (void)ix.Step({&m, 1});
    m.shape = Sph(d, 0.1, 0.1, 0.05);
    const auto r = ix.Step({&m, 1});
    int speed_events = 0;
    for (const auto& e : r.events) speed_events += e.kind == EventKind::kSpeedBound;
    const bool beyond = d > b;
    CHECK(speed_events == (beyond ? 1 : 0));
    CHECK(r.counters.reinsertions == (beyond ? 1u : 0u));
    CHECK(ix.Validate());
  }
}

TEST_CASE("region octree leaf count", "[index][region]") {
  CHECK(RegionOctreeLeafCount({}, Vec3::Zero(), 2, 1) == 1);
  const Primitive big = Primitive::Box(Vec3(1, 1, 1), Mat3::Identity(), Vec3::Constant(5)).value();
  CHECK(RegionOctreeLeafCount({&big, 1}, Vec3::Zero(), 2, 0.25) == 1);  // full
  const Primitive s = Sph(0.5, 0.5, 0.5, 0.1);
  CHECK(RegionOctreeLeafCount({&s, 1}, Vec3::Zero(), 2, 1) == 8);  // one mixed child at the resolution
  CHECK(RegionOctreeLeafCount({&s, 1}, Vec3::Zero(), 2, 0.5) == 15);
  // Found by mutation analysis: no case had a cell whose corners were all
  // inside but one, so a fullness test that skipped a corner, or read one
  // corner's y wrongly, survived. A ball of radius 1.5 about the root's
  // centre (1, 1, 1): each child [0, 1]^3 + offset has its far corner at
  // sqrt(3) > 1.5 from the centre and its other seven within sqrt(2) < 1.5;
  // so no child is full, each splits into eight at the resolution: 64.
  const Primitive ball = Sph(1, 1, 1, 1.5);
  CHECK(RegionOctreeLeafCount({&ball, 1}, Vec3::Zero(), 2, 0.5) == 64);
  // A ball about (1.5, 1.5, 1.5) of radius 1 holds the child [1, 2]^3
  // (its corners at sqrt(0.75)) and no other (each has a corner at least
  // sqrt(2.75) away), and meets them all: 1 + 7 * 8.
  const Primitive off = Sph(1.5, 1.5, 1.5, 1.0);
  CHECK(RegionOctreeLeafCount({&off, 1}, Vec3::Zero(), 2, 0.5) == 57);
}

// Assumption A-GRID of proofs/grid_gap_lemma.smt2, theorem_case_split.smt2,
// inside_node_tiling.smt2 and dyadic_grid_and_min_edge.smt2: every leaf is a
// dyadic cell of the root whose edge is a power-of-two multiple (>= 1) of the
// minimum edge and whose low corner is a multiple of its own edge from the
// origin; the leaves tile the root (their volumes add up to its volume).
TEST_CASE("A-GRID every leaf of the octree lies on the dyadic grid of the minimum edge", "[index][octree][proof]") {
  std::mt19937_64 rng(20261216);
  int leaves_checked = 0;
  for (int world = 0; world < 40; ++world) {
    IndexConfig c = SmallConfig(Strategy::kOctree, 1 + world % 4);
    c.origin_m = Vec3(-4, -2, 0);
    c.min_edge_m = world % 2 ? 0.25 : 0.5;
    c.optimizations.direction_filter = world % 3 != 0;
    c.optimizations.inside_node_check = world % 5 != 0;
    c.optimizations.split_must_pay = world % 4 >= 2;  // both split rules
    auto ix = Index::Create(c).value();
    std::vector<Primitive> shapes;
    for (int i = 0; i < 12; ++i) {
      const Vec3 p = c.origin_m + Vec3(testing::D(rng, 0.5, 7.5), testing::D(rng, 0.5, 7.5), testing::D(rng, 0.5, 7.5));
      shapes.push_back(Sph(p.x(), p.y(), p.z(), testing::D(rng, 0, 0.4)));
      REQUIRE(ix.Add(shapes.back(), Mobility::kMoving).ok());
    }
    for (int step = 0; step < 30; ++step) {
      std::vector<Move> moves;
      for (int i = 0; i < 12; ++i) {
        shapes[i] = testing::Step(rng, shapes[i], 0.9 * c.min_edge_m, 0.0);
        const Vec3 lo = c.origin_m + Vec3::Constant(0.5), hi = c.origin_m + Vec3::Constant(7.5);
        shapes[i].a = shapes[i].a.cwiseMax(lo).cwiseMin(hi);
        shapes[i].b = shapes[i].a;
        moves.push_back({i, shapes[i]});
      }
      (void)ix.Step(moves);
      double volume = 0;
      for (const auto& [cell, members] : ix.Leaves()) {
        const double k = cell.edge / c.min_edge_m;
        INFO("world " << world << " step " << step << " leaf at " << cell.lo.transpose() << " edge " << cell.edge);
        REQUIRE(k >= 1);
        REQUIRE(std::exp2(std::round(std::log2(k))) == k);  // a power of two
        for (int a = 0; a < 3; ++a) {
          const double q = (cell.lo[a] - c.origin_m[a]) / cell.edge;
          REQUIRE(q == std::floor(q));  // dyadic: a multiple of its own edge (hence of e)
          REQUIRE(q >= 0);
          REQUIRE(cell.lo[a] + cell.edge <= c.origin_m[a] + c.root_edge_m);
        }
        volume += cell.edge * cell.edge * cell.edge;
        ++leaves_checked;
      }
      REQUIRE(volume == c.root_edge_m * c.root_edge_m * c.root_edge_m);  // exact: dyadic volumes
    }
  }
  CHECK(leaves_checked > 10000);
}

// Compatible pairs are each primitive's list of partners, and a lookup
// scans the shorter list: clearing a pair must take it out of both lists
// (found by the full mutation run: with b's list left stale, a lookup that
// scanned it still answered "compatible").
TEST_CASE("compatible pairs: clearing one takes it out of both partners' lists", "[index]") {
  auto ix = Index::Create(SmallConfig()).value();
  std::vector<PrimId> p;
  for (int i = 0; i < 5; ++i) p.push_back(ix.Add(Sph(1 + 0.5 * i, 1, 1, 0.1), Mobility::kMoving).value());
  const PrimId a = p[0], b = p[1];
  for (int i = 1; i < 5; ++i) REQUIRE(ix.SetCompatible(a, p[i]).ok());  // a has four partners, b one
  REQUIRE(ix.ClearCompatible(a, b).ok());
  CHECK_FALSE(ix.IsCompatible(a, b));
  CHECK_FALSE(ix.IsCompatible(b, a));
  for (int i = 2; i < 5; ++i) {
    CHECK(ix.IsCompatible(a, p[i]));
    CHECK(ix.IsCompatible(p[i], a));
  }
  REQUIRE(ix.ClearCompatible(p[4], a).ok());  // cleared from the other side
  CHECK_FALSE(ix.IsCompatible(a, p[4]));
  CHECK_FALSE(ix.IsCompatible(p[4], a));
  CHECK(ix.IsCompatible(a, p[2]));
}

// Counters::Add sums every field (found by the full mutation run: dropping
// the sum of merges or of budget refusals went unseen).
TEST_CASE("counters: Add sums every field", "[index]") {
  Counters a, o;
  std::uint64_t* const fields_o[] = {&o.prim_node_tests, &o.prim_prim_tests, &o.bbox_rejections, &o.neighbours, &o.splits,
                                     &o.merges, &o.reinsertions, &o.unchanged, &o.capacity_growths, &o.budget_refusals,
                                     &o.fallback_prims};
  for (std::size_t i = 0; i < std::size(fields_o); ++i) *fields_o[i] = 10 + i;
  a.Add(o);
  a.Add(o);
  const std::uint64_t fields_a[] = {a.prim_node_tests, a.prim_prim_tests, a.bbox_rejections, a.neighbours, a.splits,
                                    a.merges, a.reinsertions, a.unchanged, a.capacity_growths, a.budget_refusals,
                                    a.fallback_prims};
  for (std::size_t i = 0; i < std::size(fields_a); ++i) {
    INFO("field " << i);
    CHECK(fields_a[i] == 2 * (10 + i));
  }
}

// A moving primitive that leaves the root cube is reported at each step it
// is outside, moved or carried unchanged, with no value and the root's edge
// as its bound (found by the full mutation run: the event's value made 1.0
// went unseen on both paths).
TEST_CASE("outside the workspace: reported when moved out and while carried, value 0 and bound the root edge", "[index]") {
  for (const bool carry : {true, false}) {
    INFO("carry_unchanged " << carry);
    IndexConfig c = SmallConfig();
    c.optimizations.carry_unchanged = carry;
    auto ix = Index::Create(c).value();
    const PrimId m = ix.Add(Sph(7.7, 1, 1, 0.1), Mobility::kMoving).value();
    const Move out[] = {{m, Sph(8.05, 1, 1, 0.1)}};  // 0.35 m: within the 0.5 m bound
    for (int step = 0; step < 3; ++step) {
      INFO("step " << step);
      const StepReport r = ix.Step(out);
      REQUIRE(r.events.size() == 1);
      CHECK(r.events[0].kind == EventKind::kOutsideWorkspace);
      CHECK(r.events[0].id == m);
      CHECK(r.events[0].value_m == 0.0);
      CHECK(r.events[0].bound_m == 8.0);
    }
    CHECK(ix.Totals().unchanged == (carry ? 2u : 0u));
  }
}

// The grid's statistics and leaves: every cell is a leaf, and the means
// are the memberships over the non-empty cells and over the primitives
// (found by the full mutation run: the grid's branch of Stats, its means
// and the end of its leaf list were unchecked).
TEST_CASE("grid strategy: Stats and Leaves count every cell and every membership", "[index]") {
  IndexConfig c = SmallConfig(Strategy::kGrid);
  c.grid_cells = 4;  // 64 cells of 2 m
  auto ix = Index::Create(c).value();
  const TreeStats empty = ix.Stats();
  CHECK(empty.nodes == 64);
  CHECK(empty.leaves == 64);
  CHECK(empty.empty_leaves == 64);
  CHECK(empty.mean_prims_per_nonempty_leaf == 0.0);
  CHECK(empty.mean_leaves_per_prim == 0.0);
  REQUIRE(ix.Add(Sph(1, 1, 1, 0.2), Mobility::kStatic).ok());       // inside one cell
  REQUIRE(ix.Add(Sph(2, 2, 2, 0.2), Mobility::kMoving).ok());       // on a corner of eight cells
  REQUIRE(ix.Add(Sph(1.1, 1, 1, 0.2), Mobility::kStatic).ok());     // the first one's cell
  const auto leaves = ix.Leaves();
  REQUIRE(leaves.size() == 64u);
  long members = 0;
  int nonempty = 0;
  for (const auto& [cell, prims] : leaves) {
    CHECK(cell.edge == 2.0);
    members += static_cast<long>(prims.size());
    nonempty += !prims.empty();
  }
  REQUIRE(nonempty > 1);
  const TreeStats t = ix.Stats();
  CHECK(t.nodes == 64);
  CHECK(t.leaves == 64);
  CHECK(t.empty_leaves == 64 - nonempty);
  CHECK(t.mean_prims_per_nonempty_leaf == Approx(double(members) / nonempty));
  CHECK(t.mean_leaves_per_prim == Approx(double(members) / 3));
  CHECK(leaves.back().first.lo == Vec3(6, 6, 6));  // the last cell, not one past it
}

// The grid enters a primitive in every cell it meets, even one it reaches by
// less than the rounding of the cell index arithmetic: here the sphere
// reaches 1e-11 m below x = 0, a cell boundary, while (x - origin) rounds to
// a multiple of 2^-33 m, so its bound's index computes as the cell above.
// (Found by the full mutation run: the lower index's widening against that
// rounding could be removed unseen.)
TEST_CASE("grid: a primitive is in every cell it meets, even by less than the index arithmetic's rounding", "[index][grid]") {
  IndexConfig c;
  c.strategy = Strategy::kGrid;
  c.root_edge_m = std::ldexp(1.0, 21);
  c.origin_m = Vec3::Constant(-std::ldexp(1.0, 20));
  c.min_edge_m = 1.0;
  c.grid_cells = 64;  // cells of 32768 m; x = 0 is the boundary of cells 31 and 32
  auto ix = Index::Create(c).value();
  const double y = 16384;  // the middle of a cell on y and z
  const PrimId s = ix.Add(Sph(0.5, y, y, 0.5 + 1e-11), Mobility::kStatic).value();
  int below = 0, above = 0;
  for (const auto& [cell, prims] : ix.Leaves()) {
    if (std::find(prims.begin(), prims.end(), s) == prims.end()) continue;
    CHECK(cell.lo.y() == 0.0);
    CHECK(cell.lo.z() == 0.0);
    below += cell.lo.x() == -32768.0;
    above += cell.lo.x() == 0.0;
  }
  CHECK(below == 1);
  CHECK(above == 1);
  CHECK(ix.Validate());
}

// GuardBound is the documented formula, with L the largest coordinate
// magnitude of the root cube over all three axes: the same root shifted far
// along x, y or z gives the same bound, below the bound near the origin.
// (Found by the full mutation run: L's loop could skip the x axis unseen.)
TEST_CASE("GuardBound: edge (1 - 1e-12) - kDisplacementAbsError L, L over every axis", "[index][guard]") {
  IndexConfig c = SmallConfig();
  const double near = GuardBound(c);
  CHECK(near == c.min_edge_m * (1.0 - 1e-12) - kDisplacementAbsError * 8.0);  // L = |0 + 8|
  for (int axis = 0; axis < 3; ++axis) {
    INFO("axis " << axis);
    IndexConfig far = SmallConfig();
    far.origin_m[axis] = -1024.0;  // L = 1024
    const double b = GuardBound(far);
    CHECK(b == c.min_edge_m * (1.0 - 1e-12) - kDisplacementAbsError * 1024.0);
    CHECK(b < near);
  }
}

// With the budget fallback on and nothing on it, a mover is tested only
// against the members of its cells, not against every primitive (found by
// the full mutation run: the fallback's `&&` made `||` sent every mover down
// the naive path, unseen: the pairs are the same, only the work differs).
TEST_CASE("fallback on, nothing overflowed: a mover is tested against its cells' members only", "[index][budget]") {
  for (const Strategy st : {Strategy::kOctree, Strategy::kGrid}) {
    INFO(ToString(st));
    IndexConfig c = SmallConfig(st, 1);
    REQUIRE(c.budget_fallback);
    auto ix = Index::Create(c).value();
    for (int i = 0; i < 7; ++i)
      for (int j = 0; j < 7; ++j) REQUIRE(ix.Add(Sph(0.5 + i, 0.5 + j, 6.5, 0.1), Mobility::kStatic).ok());
    const PrimId m = ix.Add(Sph(1.0, 1.0, 1.0, 0.1), Mobility::kMoving).value();
    const Move mv{m, Sph(1.1, 1.0, 1.0, 0.1)};
    const std::uint64_t before = ix.Totals().prim_prim_tests;
    const StepReport r = ix.Step({&mv, 1});
    CHECK(r.pairs.empty());
    CHECK_FALSE(ix.BudgetReached());
    const std::uint64_t tests = ix.Totals().prim_prim_tests - before;
    CHECK(tests < 5u);  // naive would test all 49 statics
  }
}

// A budget of 0 is the reservation, and at least one: with nothing reserved
// the octree keeps its root (one node, no split) and one membership, so the
// first primitive is held and the second goes over the budget. (Found by
// the full mutation run: the "at least one" was unchecked.)
TEST_CASE("budgets of 0 with nothing reserved: one node and one membership", "[index][budget]") {
  IndexConfig c = SmallConfig(Strategy::kOctree, 1);
  c.reserve_nodes = 0;
  c.reserve_entries = 0;
  auto ix = Index::Create(c).value();
  REQUIRE(ix.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).ok());
  CHECK_FALSE(ix.BudgetReached());
  const auto second = ix.Add(Sph(6, 6, 6, 0.1), Mobility::kStatic);
  CHECK_FALSE(second.ok());
  CHECK(ix.Stats().nodes == 1);
  std::string why;
  CHECK(ix.Validate(&why));
  // Memberships to spare, no node reserved: the root cannot split (a split
  // takes eight nodes), so both primitives stay in it.
  c.reserve_entries = 64;
  auto one_node = Index::Create(c).value();
  REQUIRE(one_node.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).ok());
  REQUIRE(one_node.Add(Sph(6, 6, 6, 0.1), Mobility::kStatic).ok());
  CHECK(one_node.Stats().nodes == 1);
  CHECK(one_node.Stats().leaves == 1);
  CHECK(one_node.Validate(&why));
}

// Neighbour finding enters a split neighbour once per update and tests its
// children alike whichever side it comes from: a scene and its mirror image
// across x = 4 (exact: every coordinate is dyadic), and the same scene with
// its axes permuted, cost the same number of cell tests and give the same
// memberships. (First written for the paper's common-face rule, whose
// mutants -- a far child taken as on the face, a loop over the axes starting
// at y -- showed only in the work; the rule now tests all eight children of
// a split node it enters, and marks the node, for the work bound.)
TEST_CASE("neighbour finding: a split neighbour costs the same cell tests from either side", "[index][octree]") {
  std::vector<std::uint64_t> tests, members;
  for (int axis = 0; axis < 3; ++axis)
    for (int mirror = 0; mirror < 2; ++mirror) {
      // Scene coordinates (x: the crossing) to world: x goes to `axis`.
      const auto W = [axis, mirror](double x, double y, double z) {
        const double xs = mirror ? 8.0 - x : x;
        Vec3 w;
        w[axis] = xs;
        w[(axis + 1) % 3] = y;
        w[(axis + 2) % 3] = z;
        return w;
      };
      const auto S = [&](double x, double y, double z, double r) {
        const Vec3 w = W(x, y, z);
        return Sph(w.x(), w.y(), w.z(), r);
      };
      auto ix = Index::Create(SmallConfig(Strategy::kOctree, 1)).value();
      for (const Vec3& p : {Vec3(5, 1, 1), Vec3(5, 3, 1), Vec3(5, 1, 3), Vec3(7, 1, 1), Vec3(7, 3, 3), Vec3(4.75, 1.25, 1.25)})
        REQUIRE(ix.Add(S(p.x(), p.y(), p.z(), 0.125), Mobility::kStatic).ok());
      const PrimId m = ix.Add(S(3.5, 1.5, 1.5, 0.25), Mobility::kMoving).value();
      const Move mv{m, S(3.875, 1.5, 1.5, 0.25)};  // now reaches 0.125 m past the face at 4
      const std::uint64_t before = ix.Totals().prim_node_tests;
      const StepReport r = ix.Step({&mv, 1});
      CHECK(r.pairs.empty());
      std::string why;
      CHECK(ix.Validate(&why));
      tests.push_back(ix.Totals().prim_node_tests - before);
      members.push_back(LeafMemberships(ix, m));
    }
  for (std::size_t i = 1; i < tests.size(); ++i) {
    INFO("variant " << i << ": cell tests " << tests[i] << ", the first " << tests[0]);
    CHECK(tests[i] == tests[0]);
    CHECK(members[i] == members[0]);
  }
  CHECK(members[0] >= 2);  // its own leaf and at least one across the face
}

// The node pool and the per-node lists are reserved for reserve_nodes plus
// one split (eight nodes): a tree of exactly that many nodes is built with
// no growth. (Found by the full mutation run: the per-node lists reserved
// eight short went unseen.)
TEST_CASE("reserve_nodes: the pools hold the reservation and one more split without growing", "[index][alloc]") {
  IndexConfig c = SmallConfig(Strategy::kOctree, 1);
  c.reserve_nodes = 9;  // the root and its eight children; with one more split, 17
  c.node_budget = 64;   // above the reservation: the pool may grow (counted)
  c.optimizations.split_must_pay = false;  // clauses (a) to (c): two apart in one cell split it
  auto ix = Index::Create(c).value();
  REQUIRE(ix.Add(Sph(0.5, 0.5, 0.5, 0.1), Mobility::kStatic).ok());
  REQUIRE(ix.Add(Sph(2.5, 2.5, 2.5, 0.1), Mobility::kStatic).ok());  // the same octant of the root, another of its child
  CHECK(ix.Stats().nodes == 17);
  CHECK(ix.Totals().capacity_growths == 0);
  REQUIRE(ix.Add(Sph(1.5, 0.5, 0.5, 0.1), Mobility::kStatic).ok());  // one split more: 25 nodes, past the reservation
  CHECK(ix.Stats().nodes == 25);
  CHECK(ix.Totals().capacity_growths > 0);
}

// OnFallback names primitive 0 like any other, and no id outside the table
// (found by the full mutation run: `id >= 0` made `id > 0` went unseen, as
// every fallback test put a later primitive on it).
TEST_CASE("OnFallback: primitive 0 on the fallback is named, ids outside the table are not", "[index][budget]") {
  IndexConfig c = SmallConfig(Strategy::kGrid);
  c.entry_budget = 3;
  auto ix = Index::Create(c).value();
  const PrimId first = ix.Add(Sph(3.5, 3.5, 3.5, 0.4), Mobility::kMoving).value();  // one cell
  REQUIRE(first == 0);
  const Move mv{first, Sph(4, 4, 4, 0.4)};  // eight cells: over the budget
  (void)ix.Step({&mv, 1});
  CHECK(ix.OnFallback(0));
  CHECK_FALSE(ix.OnFallback(-1));
  CHECK_FALSE(ix.OnFallback(1));
  CHECK(ix.BudgetReached());
}

// X7 recovery: a primitive left on the fallback by a move is re-inserted at
// the next step in which the budget can hold it, even if it does not move
// again (found by the full mutation run's first shard: the recovery could be
// limited to the primitives that move, unseen).
TEST_CASE("X7 recovery: a primitive on the fallback that stops moving is re-inserted once the budget holds it", "[index][budget]") {
  IndexConfig c = SmallConfig(Strategy::kGrid);
  c.entry_budget = 8;  // the grid's cells are 1 m
  auto ix = Index::Create(c).value();
  const PrimId small = ix.Add(Sph(6.5, 6.5, 6.5, 0.1), Mobility::kStatic).value();  // one cell
  const PrimId big = ix.Add(Sph(3.5, 3.5, 3.5, 0.4), Mobility::kMoving).value();    // one cell
  const Move mv{big, Sph(4, 4, 4, 0.4)};  // onto the corner of eight cells: nine memberships, over the budget
  (void)ix.Step({&mv, 1});
  REQUIRE(ix.OnFallback(big));
  (void)ix.Step({});  // nothing moves, and the budget still cannot hold it
  CHECK(ix.OnFallback(big));
  // Moving while on the fallback, it is re-inserted once, in its own update
  // (the recovery is for those that do not move): the cell tests of one
  // insertion, the 3 x 3 x 3 cells its bounds' range covers.
  const Move again{big, Sph(4, 4, 4.0625, 0.4)};
  const StepReport moved = ix.Step({&again, 1});
  CHECK(ix.OnFallback(big));
  CHECK(moved.counters.prim_node_tests == 27);
  REQUIRE(ix.Remove(small).ok());  // now it can
  const StepReport r = ix.Step({});
  CHECK_FALSE(ix.OnFallback(big));
  CHECK_FALSE(ix.BudgetReached());
  CHECK(r.counters.fallback_prims == 0);
  std::string why;
  CHECK(ix.Validate(&why));
}

// X7 recovery is for the incremental strategies. Under kRebuild every step
// clears the tree and inserts every primitive, the fallback's included, so a
// re-insertion before the rebuild would only repeat cell tests, which the
// counters count (found by the full mutation run: the recovery's
// `strategy != kRebuild` test, its `&&` made `||`, went unseen).
TEST_CASE("X7 recovery under kRebuild: the rebuild alone re-inserts the fallback", "[index][budget]") {
  IndexConfig c = SmallConfig(Strategy::kRebuild, 1);
  c.optimizations.split_must_pay = false;  // two apart in one node split it
  c.entry_budget = 8;
  auto ix = Index::Create(c).value();
  REQUIRE(ix.Add(Sph(0.5, 0.5, 0.5, 0.1), Mobility::kStatic).ok());
  REQUIRE(ix.Add(Sph(7.5, 7.5, 7.5, 0.1), Mobility::kStatic).ok());  // the root splits: one octant each
  const PrimId mover = ix.Add(Sph(6.5, 0.5, 0.5, 0.1), Mobility::kMoving).value();  // an octant of its own
  REQUIRE(ix.Stats().nodes == 9);
  REQUIRE_FALSE(ix.OnFallback(mover));
  const Move mv{mover, Sph(4, 4, 4, 0.4)};  // onto the root's centre: eight octants besides the statics' two, over 8
  const StepReport moved = ix.Step({&mv, 1});
  REQUIRE(ix.OnFallback(mover));
  // The same shapes, nothing moves: the same rebuild, so the same cell tests
  // as the step that put the mover on the fallback (whose rebuild was the
  // step's only cell-test work: a mover on the fallback tests pairs, not cells).
  const StepReport again = ix.Step({});
  CHECK(ix.OnFallback(mover));
  CHECK(moved.counters.prim_node_tests > 0);
  CHECK(again.counters.prim_node_tests == moved.counters.prim_node_tests);
  CHECK(again.counters.fallback_prims == 1);
  const StepReport third = ix.Step({});
  CHECK(third.counters.prim_node_tests == moved.counters.prim_node_tests);
  std::string why;
  CHECK(ix.Validate(&why));
  // Back into an octant of its own: the rebuild clears the fallback (the
  // flags with the list) and the mover is held again. (Found by the full
  // mutation run of octree.cpp: Clear leaving the flags set survived.)
  const Move back{mover, Sph(6.5, 0.5, 0.5, 0.1)};
  const StepReport fits = ix.Step({&back, 1});
  CHECK_FALSE(ix.OnFallback(mover));
  CHECK_FALSE(ix.BudgetReached());
  CHECK(fits.counters.fallback_prims == 0);
  CHECK(ix.Validate(&why));
}

// Clear empties the node pool's free list with the pool: a tree rebuilt
// after a merge freed a block takes its blocks from the end of the pool,
// never the freed one. kRebuild clears every step; SetSplitThreshold clears
// once. Found by the full mutation run of octree.cpp: Clear keeping the free
// list survived (the rebuild then reused a block past the pool's end).
TEST_CASE("octree: Clear empties the free list, so a rebuild after a merge builds a valid tree", "[index][octree]") {
  for (const Strategy st : {Strategy::kRebuild, Strategy::kOctree}) {
    INFO(ToString(st));
    IndexConfig c = SmallConfig(st, 1);
    c.optimizations.split_must_pay = false;
    auto ix = Index::Create(c).value();
    REQUIRE(ix.Add(Sph(0.5, 0.5, 0.5, 0.1), Mobility::kStatic).ok());
    const PrimId b = ix.Add(Sph(2.5, 2.5, 2.5, 0.1), Mobility::kStatic).value();  // 17 nodes: the root, its octant split
    REQUIRE(ix.Add(Sph(7.5, 7.5, 7.5, 0.1), Mobility::kStatic).ok());
    REQUIRE(ix.Stats().nodes == 17);
    REQUIRE(ix.Remove(b).ok());  // the octant merges: its block of eight is freed
    REQUIRE(ix.Stats().nodes == 9);
    if (st == Strategy::kOctree) REQUIRE(ix.SetSplitThreshold(1).ok());  // clear and rebuild
    else (void)ix.Step({});                                            // kRebuild: each step
    REQUIRE(ix.Add(Sph(2.5, 2.5, 2.5, 0.1), Mobility::kStatic).ok());  // splits the octant again
    std::string why;
    CHECK(ix.Validate(&why));
    INFO(why);
    CHECK(ix.Stats().nodes == 17);
    CHECK(ix.NodePoolSize() == 17);
  }
}

// The grid's insert tests the cells of the primitive's bounds, widened by one
// cell below (grid.cpp: a bound just below a boundary can round up) and
// clamped to the grid, each once: a counted cost (prim_node_tests). The
// origin is not the zero vector, so the bounds are taken relative to it, and
// a primitive touching the far faces stays within the G^3 cells. Found by the
// full mutation run of grid.cpp: the origin's sign, the clamps' ends and the
// cell count per axis could change unseen where every test had origin 0.
TEST_CASE("grid: an insert tests the bounds' cells widened by one below, clamped to the grid", "[index][grid]") {
  IndexConfig c = SmallConfig(Strategy::kGrid);
  c.origin_m = Vec3(1, 2, 3);  // cells of 1 m, 8 per axis
  auto ix = Index::Create(c).value();
  const Vec3 o = c.origin_m;
  const auto tests_of = [&](const Primitive& p) {
    const std::uint64_t before = ix.Totals().prim_node_tests;
    REQUIRE(ix.Add(p, Mobility::kStatic).ok());
    return ix.Totals().prim_node_tests - before;
  };
  // Inside cell (3, 3, 3): cells 2..3 on each axis.
  CHECK(tests_of(Sph(o.x() + 3.5, o.y() + 3.5, o.z() + 3.5, 0.1)) == 8);
  // Inside cell (0, 0, 0): the widening is clamped at 0, one cell.
  CHECK(tests_of(Sph(o.x() + 0.5, o.y() + 0.5, o.z() + 0.5, 0.1)) == 1);
  // Inside cell (7, 0, 7): 2 x 1 x 2.
  CHECK(tests_of(Sph(o.x() + 7.5, o.y() + 0.5, o.z() + 7.5, 0.1)) == 4);
  // Bounds on the far faces x = 9, y = 10 and z = 11 (8 m from the origin):
  // the bound's cell 8 is clamped to 7, so cells 6..7 on each axis. A box's
  // half-extents are lowered an ulp at a time, per axis, until its padded
  // bounds are inside the workspace; a step moves a bound by less than an
  // ulp of it, so it stops on the face exactly.
  const Vec3 far_c = o + Vec3::Constant(7.625), face = o + Vec3::Constant(8);
  Vec3 half = Vec3::Constant(0.375);
  const auto far_box = [&] { return Primitive::Box(far_c, Mat3::Identity(), half).value(); };
  for (int a = 0; a < 3; ++a)
    while (BoundsOf(far_box()).hi[a] > face[a]) half[a] = std::nextafter(half[a], 0.0);
  REQUIRE(BoundsOf(far_box()).hi == face);
  CHECK(tests_of(far_box()) == 8);
  // Across cells 3..5 on x (bounds 3.5 .. 5.5), 4 on y, 0 on z: 4 x 2 x 1.
  CHECK(tests_of(Primitive::Capsule(o + Vec3(3.6, 4.5, 0.5), o + Vec3(5.4, 4.5, 0.5), 0.1).value()) == 4 * 2 * 1);
  std::string why;
  CHECK(ix.Validate(&why));
  INFO(why);
  // Every one of them is in exactly the cells it meets.
  std::size_t memberships = 0;
  for (const auto& [cell, prims] : ix.Leaves()) memberships += prims.size();
  CHECK(memberships == 1 + 1 + 1 + 1 + 3);
}

// The grid's update keeps the cells a primitive left in a list reserved for
// 1024 of them: a move that leaves more grows it once, counted as a capacity
// growth (X6); the next such move fits. Found by the full mutation run of
// grid.cpp: the reservation's size could change unseen.
TEST_CASE("grid: an update that leaves more than 1024 cells grows its list once, counted", "[index][grid][alloc]") {
  for (const int cells_z : {32, 41}) {  // 1 x 32 x 32 = 1024 cells, 1 x 25 x 41 = 1025
    const int cells_y = cells_z == 32 ? 32 : 25;
    INFO(cells_y << " x " << cells_z << " cells");
    IndexConfig c;
    c.strategy = Strategy::kGrid;
    c.origin_m = Vec3::Zero();
    c.root_edge_m = 64;
    c.min_edge_m = 1;
    c.grid_cells = 64;  // cells of 1 m
    auto ix = Index::Create(c).value();
    // Strictly inside cells x = 10, y = 1 .. cells_y, z = 1 .. cells_z.
    const auto slab = [&](double x) {
      const Vec3 lo(x - 0.3, 1.1, 1.1), hi(x + 0.3, cells_y + 0.9, cells_z + 0.9);
      return Primitive::Box((lo + hi) / 2, Mat3::Identity(), (hi - lo) / 2).value();
    };
    const PrimId id = ix.Add(slab(10.5), Mobility::kMoving).value();
    const auto members = [&] { return LeafMemberships(ix, id); };
    REQUIRE(members() == std::size_t(cells_y * cells_z));
    // 0.9 m along x: every old cell is left, as many new ones met.
    const Move there{id, slab(11.4)};
    const StepReport r1 = ix.Step({&there, 1});
    REQUIRE(r1.events.empty());
    CHECK(members() == std::size_t(cells_y * cells_z));
    CHECK(r1.counters.capacity_growths == (cells_y * cells_z > 1024 ? 1u : 0u));
    const Move back{id, slab(10.5)};
    const StepReport r2 = ix.Step({&back, 1});
    REQUIRE(r2.events.empty());
    CHECK(r2.counters.capacity_growths == 0);
    CHECK(ix.Validate());
  }
}

// GuardBound's L is the largest coordinate magnitude of the root's faces,
// even when that is below 1 m (a root inside (-1, 1)^3). Found by the full
// mutation run of index.cpp: L starting at 1 instead of 0 survived.
TEST_CASE("GuardBound: L of a root smaller than a metre is its own", "[index][guard]") {
  IndexConfig c = SmallConfig();
  c.origin_m = Vec3::Constant(-0.25);
  c.root_edge_m = 0.5;
  c.min_edge_m = 1.0 / 64;
  REQUIRE_FALSE(Index::Check(c).has_value());
  CHECK(GuardBound(c) == c.min_edge_m * (1.0 - 1e-12) - kDisplacementAbsError * 0.25);
}

// Redundant-test elimination: a pair is tested once per step however many
// cells the two share; with it off, once per shared cell, and the report
// still names each pair once, in order. Here a mover and ten statics share
// the eight cells around the point (4, 4, 4), so without elimination the
// report is merged from 80 findings of 10 pairs. Found by the full mutation
// run of index.cpp: the elimination's mark could be dropped, unseen (only
// the counter sees it).
TEST_CASE("a pair sharing eight cells is tested once per step, or eight times without elimination, and reported once", "[index][grid]") {
  for (const bool elim : {true, false}) {
    INFO("redundant_test_elimination " << elim);
    IndexConfig c = SmallConfig(Strategy::kGrid);
    c.optimizations.redundant_test_elimination = elim;
    c.optimizations.carry_unchanged = false;
    auto ix = Index::Create(c).value();
    const PrimId m = ix.Add(Sph(4, 4, 4, 0.3), Mobility::kMoving).value();
    for (int k = 1; k <= 10; ++k) (void)ix.Add(Sph(4 + 0.004 * k, 4, 4, 0.05), Mobility::kStatic).value();
    const Move mv{m, Sph(4.01, 4, 4, 0.3)};
    const StepReport r = ix.Step({&mv, 1});
    CHECK(r.counters.prim_prim_tests == (elim ? 10u : 80u));
    REQUIRE(r.pairs.size() == 10);
    for (int k = 0; k < 10; ++k) {
      CHECK(r.pairs[k].a == m);
      CHECK(r.pairs[k].b == k + 1);
    }
  }
}

// Two primitives on the fallback whose re-insertion fails again are listed
// once each: the list is compacted (sorted, duplicates dropped) after the
// re-insertions appended them a second time. Found by the full mutation
// run of index.cpp: the compaction's sort could be dropped, leaving
// [a, b, a, b], unseen.
TEST_CASE("X7: two primitives that stay on the fallback are counted once each", "[index][budget]") {
  IndexConfig c = SmallConfig(Strategy::kGrid);
  c.entry_budget = 4;  // the grid's cells are 1 m
  auto ix = Index::Create(c).value();
  const PrimId p = ix.Add(Sph(1.5, 1.5, 1.5, 0.2), Mobility::kMoving).value();  // one cell each
  const PrimId q = ix.Add(Sph(5.5, 5.5, 5.5, 0.2), Mobility::kMoving).value();
  // Both onto corners of eight cells: 16 memberships, the budget holds 4.
  const Move both[] = {{p, Sph(2, 2, 2, 0.2)}, {q, Sph(6, 6, 6, 0.2)}};
  const StepReport r1 = ix.Step(both);
  REQUIRE(ix.OnFallback(p));
  REQUIRE(ix.OnFallback(q));
  CHECK(r1.counters.fallback_prims == 2);
  // The fallback's list is reserved at set-up (one slot per reserved
  // primitive): filling it is not a capacity growth. (Found by the same run:
  // its reservation could be dropped unseen.)
  CHECK(r1.counters.capacity_growths == 0);
  // Neither moves: each is re-inserted, fails again, and is listed again.
  const StepReport r2 = ix.Step({});
  CHECK(ix.OnFallback(p));
  CHECK(ix.OnFallback(q));
  CHECK(r2.counters.fallback_prims == 2);
  CHECK(r2.counters.capacity_growths == 0);
  const StepReport r3 = ix.Step({});
  CHECK(r3.counters.fallback_prims == 2);
}

// The origin's check: a multiple of the minimum edge up to 9e15 of them in
// magnitude (below 2^53, where every such multiple is exact), not beyond.
// Found by the full mutation run of index.cpp: the bound's > made >= and
// the bound doubled survived.
TEST_CASE("Index::Check: the origin is at most 9e15 minimum edges from 0", "[index][errors]") {
  IndexConfig c = SmallConfig();
  c.min_edge_m = 1.0;
  for (const double sign : {1.0, -1.0}) {
    c.origin_m = Vec3(0, 0, sign * 9.0e15);  // exactly 9e15 edges: allowed
    CHECK_FALSE(Index::Check(c).has_value());
    c.origin_m = Vec3(0, 0, sign * (9.0e15 + 2));  // 9e15 + 2, an exact double: refused
    const auto bad = Index::Check(c);
    REQUIRE(bad.has_value());
    CHECK_THAT(bad->message, Catch::Contains("origin_m must be a multiple of min_edge_m"));
  }
}

// A membership budget of 1, set (whatever is reserved) or by default (0
// with nothing reserved: the pools never grow), holds one membership: the
// first primitive fits, the second is refused. A node budget of 1 holds the
// root alone: no split. Found by the full mutation run of index.cpp: a
// budget was taken as set only when above 1 (> 0 made > 1), unseen.
TEST_CASE("Membership::Available: unlimited at budget 0, exactly what is left at budgets 1 and 2, a freed entry reset", "[index][budget]") {
  // Found by mutation analysis (membership.h): a budget of 1 read as
  // unlimited (`budget_ <= 1`) survived, as no test asked the pool itself.
  detail::Membership m;
  m.EnsureContainers(2);
  m.EnsurePrims(3);
  CHECK(m.Available() == std::numeric_limits<std::int32_t>::max());  // no budget set: 0
  m.SetBudget(-5);
  CHECK(m.Available() == std::numeric_limits<std::int32_t>::max());  // below 0: unlimited too
  for (const int budget : {1, 2}) {
    INFO("budget " << budget);
    detail::Membership p;
    p.EnsureContainers(2);
    p.EnsurePrims(3);
    p.SetBudget(budget);
    CHECK(p.Available() == budget);
    const std::int32_t e = p.Add(0, 0, nullptr);
    REQUIRE(e != detail::kNull);
    CHECK(p.Available() == budget - 1);
    if (budget == 1) CHECK(p.Add(1, 1, nullptr) == detail::kNull);  // refused, nothing changed
    CHECK(p.Available() == budget - 1);
    p.Erase(e);  // a freed entry is available again
    CHECK(p.Available() == budget);
    // and names no primitive and no container any more (mutation analysis:
    // dropping the reset survived), so a stale index cannot pass for a live
    // membership; the lists it was on are empty.
    CHECK(p.At(e).prim == detail::kNull);
    CHECK(p.At(e).container == detail::kNull);
    CHECK(p.FirstIn(0) == detail::kNull);
    CHECK(p.FirstOf(0) == detail::kNull);
    CHECK(p.Add(1, 2, nullptr) == e);  // and it is the one reused
    CHECK(p.At(e).prim == 2);
    CHECK(p.At(e).container == 1);
    // The reused entry is counted again: Available() is not one too high
    // after a reuse (dropping the free list's `--free_count_`).
    CHECK(p.Available() == budget - 1);
    if (budget == 1) CHECK(p.Add(0, 1, nullptr) == detail::kNull);
  }
}

TEST_CASE("X7: a budget of one membership or one node is kept, set or by default", "[index][budget]") {
  for (const Strategy st : {Strategy::kOctree, Strategy::kGrid})
    for (const bool by_default : {false, true}) {
      INFO(ToString(st) << (by_default ? ", budget 0 and nothing reserved" : ", budget 1"));
      IndexConfig c = SmallConfig(st);
      if (by_default) {
        c.reserve_entries = 0;
        c.entry_budget = 0;
      } else {
        c.entry_budget = 1;  // the reservation stays the default 16384
      }
      auto ix = Index::Create(c).value();
      REQUIRE(ix.Add(Sph(1.5, 1.5, 1.5, 0.1), Mobility::kStatic).ok());  // one cell
      const std::uint64_t tests_before = ix.Totals().prim_node_tests;
      const auto second = ix.Add(Sph(5.5, 5.5, 5.5, 0.1), Mobility::kStatic);
      REQUIRE_FALSE(second.ok());
      // The message names the budget in force, 1 both ways (found by the
      // same run: the set budget's > 0 made >= 0 or > 1 survived, and the
      // default's message had named the reservation, 0, not the budget).
      CHECK_THAT(second.error().message, Catch::Contains("membership budget (entry_budget 1)"));
      // The refused attempt's work is in the totals all the same (found by
      // the same run: dropping that sum on the refusal survived).
      CHECK(ix.Totals().prim_node_tests > tests_before);
    }
  IndexConfig c = SmallConfig(Strategy::kOctree, 1);  // N = 1: a second primitive splits the root
  c.node_budget = 1;  // the reservation stays the default 4096
  auto ix = Index::Create(c).value();
  for (int k = 0; k < 3; ++k) REQUIRE(ix.Add(Sph(1.5 + 2 * k, 1.5, 1.5, 0.1), Mobility::kStatic).ok());
  CHECK(ix.Leaves().size() == 1);
  CHECK(ix.Totals().budget_refusals > 0);
  CHECK(ix.Validate());
}

// A mover that leaves the workspace is still monitored (an outside-workspace
// event, X4) and re-inserted: the grid clamps its bounds' cells to the grid,
// so it is tested against the last layer of cells, which it does not meet.
// Found by the full mutation run of grid.cpp: the lower index's clamp at
// G - 1 made G or G + 1 survived (then no cell is tested: the same cells,
// but not the same count).
TEST_CASE("grid: a primitive moved beyond a far face is tested against the last layer of cells only", "[index][grid]") {
  IndexConfig c = SmallConfig(Strategy::kGrid);  // 8 cells of 1 m per axis, origin 0
  auto ix = Index::Create(c).value();
  const PrimId m = ix.Add(Sph(4.5, 4.5, 4.5, 0.1), Mobility::kMoving).value();
  const Move away{m, Sph(10.5, 4.5, 4.5, 0.1)};  // 2.4 m past x = 8
  const StepReport r = ix.Step({&away, 1});
  const auto has = [&](EventKind k) {
    return std::any_of(r.events.begin(), r.events.end(), [&](const IndexEvent& e) { return e.kind == k && e.id == m; });
  };
  CHECK(has(EventKind::kSpeedBound));
  CHECK(has(EventKind::kOutsideWorkspace));
  // x: cell 7 (the bounds' cells 9..10 clamped), y and z: cells 3..4.
  CHECK(r.counters.prim_node_tests == 1 * 2 * 2);
  CHECK(LeafMemberships(ix, m) == 0);
}

// The grid's update is incremental for a move up to its own guard bound, the
// cell edge's (here 1 m), even past the minimum edge's bound that the
// speed-bound event uses (here 0.5 m); beyond the cell edge's it removes and
// re-inserts, counted. Found by the full mutation run of index.cpp: the
// grid's bound left at 0 (every move re-inserted) survived.
TEST_CASE("grid: a move within the cell edge is an incremental update, beyond it a counted re-insertion", "[index][grid][guard]") {
  IndexConfig c = SmallConfig(Strategy::kGrid);  // cells of 1 m, min_edge_m 0.5
  auto ix = Index::Create(c).value();
  const PrimId m = ix.Add(Sph(2.5, 2.5, 2.5, 0.1), Mobility::kMoving).value();
  const auto speed_events = [&](const StepReport& r) {
    return std::count_if(r.events.begin(), r.events.end(), [&](const IndexEvent& e) { return e.kind == EventKind::kSpeedBound; });
  };
  const Move small{m, Sph(2.6, 2.5, 2.5, 0.1)};
  const StepReport r1 = ix.Step({&small, 1});
  CHECK(speed_events(r1) == 0);
  CHECK(r1.counters.reinsertions == 0);
  const Move past_min_edge{m, Sph(3.35, 2.5, 2.5, 0.1)};  // 0.75 m
  const StepReport r2 = ix.Step({&past_min_edge, 1});
  CHECK(speed_events(r2) == 1);
  CHECK(r2.counters.reinsertions == 0);
  const Move past_cell{m, Sph(4.85, 2.5, 2.5, 0.1)};  // 1.5 m
  const StepReport r3 = ix.Step({&past_cell, 1});
  CHECK(speed_events(r3) == 1);
  CHECK(r3.counters.reinsertions == 1);
  CHECK(ix.Validate());
}

// A step's events are reserved for 3 n + 16 (n = reserve_primitives: at most
// three per primitive, and one for the node budget); bad moves can name no
// primitive at all, so a step can fill it, and the 3 n + 17th event is then
// a counted capacity growth (X6). Found by the full mutation run of
// index.cpp: the reservation's 3 and 16 could each be raised unseen.
TEST_CASE("X6: a step's events fill their reservation of 3 n + 16 before a counted growth", "[index][alloc]") {
  for (const int bad : {46, 47}) {
    INFO(bad << " bad moves");
    IndexConfig c = SmallConfig();
    c.reserve_primitives = 10;  // 3 * 10 + 16 = 46 events reserved
    auto ix = Index::Create(c).value();
    const std::vector<Move> moves(bad, Move{-1, Sph(1, 1, 1, 0.1)});
    const StepReport r = ix.Step(moves);
    CHECK(r.events.size() == std::size_t(bad));
    CHECK(r.counters.capacity_growths == (bad > 46 ? 1u : 0u));
  }
}

// The set-up operations return true when they succeed, and SetSplitThreshold
// changes the configuration the index reports. A pair may name primitive 0
// second. Found by the full mutation run of index.cpp: each `return true`
// made `return false`, the configuration's update dropped, and b < 0 made
// b < 1 survived, since the tests had looked at ok() only.
TEST_CASE("set-up operations return true, SetSplitThreshold is in Config, a pair may end in primitive 0", "[index][errors]") {
  for (const Strategy st : kAllStrategies) {
    INFO(ToString(st));
    auto ix = Index::Create(SmallConfig(st)).value();
    const PrimId a = ix.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).value();
    const PrimId b = ix.Add(Sph(3, 1, 1, 0.1), Mobility::kStatic).value();
    REQUIRE(a == 0);
    const auto set = ix.SetCompatible(b, a);  // (1, 0)
    REQUIRE(set.ok());
    CHECK(set.value());
    CHECK(ix.IsCompatible(a, b));
    const auto cleared = ix.ClearCompatible(b, a);
    REQUIRE(cleared.ok());
    CHECK(cleared.value());
    CHECK_FALSE(ix.IsCompatible(a, b));
    const auto threshold = ix.SetSplitThreshold(5);
    REQUIRE(threshold.ok());
    CHECK(threshold.value());
    CHECK(ix.Config().split_threshold == 5);
    const auto removed = ix.Remove(b);
    REQUIRE(removed.ok());
    CHECK(removed.value());
    CHECK(ix.Validate());
  }
}

// Carried pairs (carry_unchanged) never outlive a change of the set-up: a
// removed primitive's pair is not carried, and after SetSplitThreshold
// (which rebuilds the structure) nothing is carried in the next step.
// Found by the full mutation run of index.cpp: either invalidation could be
// dropped unseen.
TEST_CASE("carry_unchanged: nothing is carried across Remove or SetSplitThreshold", "[index][carry]") {
  for (const Strategy st : kAllStrategies) {
    INFO(ToString(st));
    IndexConfig c = SmallConfig(st);
    c.optimizations.carry_unchanged = true;
    auto ix = Index::Create(c).value();
    const PrimId m = ix.Add(Sph(1, 1, 1, 0.2), Mobility::kMoving).value();
    const PrimId s = ix.Add(Sph(1.3, 1, 1, 0.2), Mobility::kStatic).value();
    const PrimId t = ix.Add(Sph(1, 1.3, 1, 0.2), Mobility::kStatic).value();
    const std::vector<Move> same{{m, ix.Shape(m)}};
    const std::vector<std::pair<PrimId, PrimId>> both{{m, s}, {m, t}}, one{{m, t}};
    CHECK(Pairs(ix.Step(same)) == both);
    const StepReport carried = ix.Step(same);
    CHECK(Pairs(carried) == both);
    CHECK(carried.counters.unchanged == 1);
    REQUIRE(ix.Remove(s).ok());
    const StepReport after_remove = ix.Step(same);
    CHECK(Pairs(after_remove) == one);
    CHECK(after_remove.counters.unchanged == 0);
    CHECK(ix.Step(same).counters.unchanged == 1);  // carried again
    REQUIRE(ix.SetSplitThreshold(3).ok());
    const StepReport after_threshold = ix.Step(same);
    CHECK(Pairs(after_threshold) == one);
    CHECK(after_threshold.counters.unchanged == 0);
  }
}

// Remove's work (the octree merges it causes) is in the totals. Found by the
// full mutation run of index.cpp: that sum could be dropped unseen.
TEST_CASE("Remove: the merges it causes are in the totals", "[index][octree]") {
  auto ix = Index::Create(SmallConfig(Strategy::kOctree, 1)).value();  // N = 1
  const PrimId a = ix.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).value();
  (void)ix.Add(Sph(7, 7, 7, 0.1), Mobility::kStatic).value();  // the root splits
  REQUIRE(ix.Leaves().size() > 1);
  const std::uint64_t merges = ix.Totals().merges;
  REQUIRE(ix.Remove(a).ok());
  CHECK(ix.Leaves().size() == 1);  // one primitive left: the root merged back
  CHECK(ix.Totals().merges > merges);
}

// The inflated radius is cached per primitive under the radius it came
// from: a move that changes the radius and one that changes it back each
// get their own inflation (buffer 0.05 m). Found by the full mutation run of
// index.cpp: not updating the cache's key survived (then the way back kept
// the larger inflation).
TEST_CASE("a mover's radius changed and changed back is inflated each time", "[index][carry]") {
  for (const Strategy st : kAllStrategies) {
    INFO(ToString(st));
    IndexConfig c = SmallConfig(st);
    c.buffer_m = 0.05;
    auto ix = Index::Create(c).value();
    const PrimId m = ix.Add(Sph(2, 2, 2, 0.1), Mobility::kMoving).value();
    const PrimId s = ix.Add(Sph(2.4, 2, 2, 0.1), Mobility::kStatic).value();
    CHECK(ix.Shape(m).radius == Approx(0.15));
    const Move grow{m, Sph(2, 2, 2, 0.3)};
    CHECK(Pairs(ix.Step({&grow, 1})) == std::vector<std::pair<PrimId, PrimId>>{{m, s}});  // 0.35 + 0.1 > 0.4
    CHECK(ix.Shape(m).radius == Approx(0.35));
    const Move back{m, Sph(2, 2, 2, 0.1)};
    CHECK(Pairs(ix.Step({&back, 1})).empty());  // 0.15 + 0.1 < 0.4
    CHECK(ix.Shape(m).radius == Approx(0.15));
  }
}

// The budget events say which primitive is on the fallback, or -1 for the
// node budget, with no displacement and no bound (IndexEvent's fields are
// for the speed bound and the workspace). Found by the full mutation run of
// index.cpp: those zeros and the -1 could change unseen.
TEST_CASE("X7: budget events carry the primitive (or -1 for nodes) and zero value and bound", "[index][budget]") {
  {
    IndexConfig c = SmallConfig(Strategy::kGrid);
    c.entry_budget = 3;
    auto ix = Index::Create(c).value();
    (void)ix.Add(Sph(4.25, 4.25, 4.25, 0.1), Mobility::kStatic).value();
    const PrimId big = ix.Add(Sph(3.5, 3.5, 3.5, 0.4), Mobility::kMoving).value();
    const Move mv{big, Sph(4, 4, 4, 0.4)};  // eight cells: onto the fallback (and past the speed bound)
    const StepReport r = ix.Step({&mv, 1});
    REQUIRE(r.events.size() == 2);
    CHECK(r.events[0].kind == EventKind::kSpeedBound);
    CHECK(r.events[1].kind == EventKind::kBudget);
    CHECK(r.events[1].id == big);
    CHECK(r.events[1].value_m == 0.0);
    CHECK(r.events[1].bound_m == 0.0);
  }
  IndexConfig c = SmallConfig(Strategy::kOctree, 1);
  c.optimizations.fat_margin_edges = 0;  // memberships of the shape itself: the layout below is exact
  c.node_budget = 9;  // the root and its eight children: no second split
  auto ix = Index::Create(c).value();
  (void)ix.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).value();
  const PrimId m = ix.Add(Sph(4.2, 1, 1, 0.1), Mobility::kMoving).value();  // the root splits
  REQUIRE(ix.Leaves().size() == 8);
  const Move mv{m, Sph(3.9, 1, 1, 0.1)};  // into the static's octant: its split is refused
  const StepReport r = ix.Step({&mv, 1});
  REQUIRE(r.counters.budget_refusals > 0);
  REQUIRE(r.events.size() == 1);
  CHECK(r.events[0].kind == EventKind::kBudget);
  CHECK(r.events[0].id == -1);
  CHECK(r.events[0].value_m == 0.0);
  CHECK(r.events[0].bound_m == 0.0);
}

// Hostile input: a move whose radius is finite but overflows when the buffer
// inflates it (to +inf) is refused as bad input, the primitive keeps its
// shape and the index stays valid; Add refuses such a primitive with a
// message that says so. Found while arguing the full mutation run's
// survivors of Validate's malformed-primitive check: such a move had been
// committed, an active primitive of infinite radius.
TEST_CASE("a radius the buffer inflates to infinity is refused, at Add and in a move", "[index][errors]") {
  for (const Strategy st : kAllStrategies) {
    INFO(ToString(st));
    IndexConfig c = SmallConfig(st);
    c.buffer_m = 0.05;
    auto ix = Index::Create(c).value();
    // Built by hand (the factories keep a radius within 1e6 m); well-formed.
    Primitive huge = Sph(2, 2, 2, 0.1);
    huge.radius = std::numeric_limits<double>::max();
    REQUIRE(huge.IsWellFormed());
    const auto added = ix.Add(huge, Mobility::kMoving);
    REQUIRE_FALSE(added.ok());
    CHECK_THAT(added.error().message, Catch::Contains("radius overflows"));
    const PrimId m = ix.Add(Sph(2, 2, 2, 0.1), Mobility::kMoving).value();
    const PrimId s = ix.Add(Sph(2.4, 2, 2, 0.1), Mobility::kStatic).value();
    const Move bad{m, huge};
    const StepReport r = ix.Step({&bad, 1});
    REQUIRE(r.events.size() == 1);
    CHECK(r.events[0].kind == EventKind::kBadInput);
    CHECK(r.events[0].id == m);
    CHECK(r.events[0].value_m == 0.0);
    CHECK(r.events[0].bound_m == 0.0);
    CHECK(ix.Shape(m).radius == Approx(0.15));
    std::string why;
    CHECK(ix.Validate(&why));
    INFO(why);
    // The next good move is monitored as before.
    const Move good{m, Sph(2.1, 2, 2, 0.2)};
    CHECK(Pairs(ix.Step({&good, 1})) == std::vector<std::pair<PrimId, PrimId>>{{m, s}});
  }
}

// NodePoolSize is 0 for the strategies without a tree. Found by the full
// mutation run of index.cpp: that 0 made 1 survived.
TEST_CASE("NodePoolSize: 0 without a tree, the pool's slots with one", "[index]") {
  for (const Strategy st : kAllStrategies) {
    INFO(ToString(st));
    auto ix = Index::Create(SmallConfig(st)).value();
    (void)ix.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).value();
    const bool tree = st == Strategy::kOctree || st == Strategy::kRebuild || st == Strategy::kReinsert;
    CHECK(ix.NodePoolSize() == (tree ? 1 : 0));  // the root alone
  }
}

// A step with nothing carried reports its fresh pairs as they are; the
// merge with carried pairs (and its scratch list) is used only when some
// primitive is carried. With 2 pairs reserved and 3 found, the report grows
// once, counted (X6), and the merge's list is not touched. Found by the full
// mutation run of index.cpp: merging when nothing is carried (> 0 made
// >= 0) survived; the pairs are the same, the growth count is not.
TEST_CASE("X6: a step that carries nothing does not merge: one counted growth for 3 pairs in 2 reserved", "[index][alloc][carry]") {
  for (const bool carry : {false, true}) {
    INFO("carry_unchanged " << carry);
    IndexConfig c = SmallConfig(Strategy::kGrid);
    c.reserve_pairs = 2;
    c.optimizations.carry_unchanged = carry;
    auto ix = Index::Create(c).value();
    const PrimId m = ix.Add(Sph(2, 2, 2, 0.3), Mobility::kMoving).value();
    for (int k = 0; k < 3; ++k) (void)ix.Add(Sph(2.2, 1.8 + 0.2 * k, 2, 0.1), Mobility::kStatic).value();
    const Move mv{m, Sph(2.05, 2, 2, 0.3)};
    const StepReport r = ix.Step({&mv, 1});
    CHECK(r.pairs.size() == 3);
    CHECK(r.counters.unchanged == 0);
    CHECK(r.counters.capacity_growths == 1);
  }
}

// The octree's update keeps the leaves a primitive left, and the leaves it
// touched, in lists reserved for 1 024 each: a move that leaves 1 025
// leaves grows each once, counted (X6); 984 fit. A slab of 1 x H x 41
// minimum cells, each also holding a small static (N = 1: split down to the
// minimum edge there), moves 0.12 m into the next layer. Found by the full
// mutation run of octree.cpp: either reservation's size could change unseen.
TEST_CASE("octree: an update that leaves more than 1024 leaves grows its two lists once each, counted", "[index][octree][alloc]") {
  for (const int h : {24, 25}) {  // 24 x 41 = 984 leaves, 25 x 41 = 1025
    INFO(h << " x 41 leaves");
    IndexConfig c;
    c.origin_m = Vec3::Zero();
    c.root_edge_m = 8;
    c.min_edge_m = 0.125;
    c.split_threshold = 1;
    c.reserve_nodes = 16384;
    c.reserve_entries = 16384;
    c.reserve_primitives = 2048;
    c.optimizations.fat_margin_edges = 0;  // the slab's update itself, not skipped by a margin
    auto ix = Index::Create(c).value();
    const double e = 0.125;
    // One more row and column of statics than the slab covers, so that every
    // cell of twice the minimum edge that the slab meets holds two or more
    // and is split (one static and the slab, which overlap, would stay a
    // dense leaf that the slab does not leave).
    for (int j = 0; j <= h; ++j)
      for (int k = 0; k <= 41; ++k) REQUIRE(ix.Add(Sph(10.5 * e, (j + 0.5) * e, (k + 0.5) * e, 0.03), Mobility::kStatic).ok());
    const auto slab = [&](double x_lo) {
      const Vec3 lo(x_lo, 0.01, 0.01), hi(x_lo + 0.105, h * e - 0.01, 41 * e - 0.01);
      return Primitive::Box((lo + hi) / 2, Mat3::Identity(), (hi - lo) / 2).value();
    };
    const PrimId id = ix.Add(slab(10 * e + 0.01), Mobility::kMoving).value();
    REQUIRE(ix.LocationsOf(id).size() == std::size_t(h * 41));
    const Move there{id, slab(10 * e + 0.13)};  // 0.12 m: every old leaf left
    const StepReport r = ix.Step({&there, 1});
    REQUIRE(r.events.empty());
    CHECK(r.counters.reinsertions == 0);  // the incremental update
    CHECK(r.counters.capacity_growths == (h * 41 > 1024 ? 2u : 0u));
  }
}

// The node pool and the per-node lists hold reserve_nodes + 8 exactly: with
// 16 reserved they hold 24, so a tree of 25 nodes (the root and three
// splits) grows each once, counted. With 17 reserved (25 held) it does not.
// Found by the full mutation run of octree.cpp: either reservation's + 8
// made + 9 survived (the test above, with 9 reserved, grows past both).
TEST_CASE("reserve_nodes: the pools hold exactly the reservation and one split", "[index][alloc]") {
  for (const int reserved : {16, 17}) {
    INFO(reserved << " nodes reserved");
    IndexConfig c = SmallConfig(Strategy::kOctree, 1);
    c.reserve_nodes = reserved;
    c.node_budget = 64;
    c.optimizations.split_must_pay = false;
    auto ix = Index::Create(c).value();
    REQUIRE(ix.Add(Sph(0.5, 0.5, 0.5, 0.1), Mobility::kStatic).ok());
    REQUIRE(ix.Add(Sph(2.5, 2.5, 2.5, 0.1), Mobility::kStatic).ok());  // 17 nodes
    REQUIRE(ix.Stats().nodes == 17);
    CHECK(ix.Totals().capacity_growths == 0);
    REQUIRE(ix.Add(Sph(1.5, 0.5, 0.5, 0.1), Mobility::kStatic).ok());  // 25 nodes
    REQUIRE(ix.Stats().nodes == 25);
    CHECK(ix.Totals().capacity_growths == (reserved == 16 ? 2u : 0u));
  }
}

// The split rule's scratch lists (a leaf's members and the children each
// meets) are reserved for reserve_primitives + 8: a leaf of 13 splitting
// with 4 reserved (12 held) grows both, each counted once (X6). Found by the
// full mutation run of octree.cpp: either reservation's + 8 made + 9
// survived, and the mask list's growth was not counted at all.
TEST_CASE("octree: the split rule's two scratch lists hold reserve_primitives + 8, each growth counted", "[index][octree][alloc]") {
  IndexConfig c = SmallConfig(Strategy::kOctree, 12);  // N = 12
  c.reserve_primitives = 4;
  auto ix = Index::Create(c).value();
  for (int i = 0; i < 12; ++i) REQUIRE(ix.Add(Sph(0.5 + 0.5 * i, 0.5 + 0.25 * (i % 3), 0.5, 0.1), Mobility::kStatic).ok());
  REQUIRE(ix.Leaves().size() == 1);  // 12 <= N: the root alone
  const std::uint64_t before = ix.Totals().capacity_growths;
  REQUIRE(ix.Add(Sph(7.5, 7.5, 7.5, 0.1), Mobility::kStatic).ok());  // the 13th: the root splits
  CHECK(ix.Leaves().size() > 1);
  CHECK(ix.Totals().capacity_growths - before == 2);
}

// The split rule's moving-membership weight W is at least 1: a weight of 0
// or below is taken as 1. A large mover over the whole root and two small
// statics in opposite octants (N = 2): the split costs 8 W + 4 after against
// W + 5 before, so it pays only for W < 1/7, and with W clamped to 1 the
// root stays whole, as with W = 1. Found by the full mutation run of
// octree.cpp: the clamp's 1 made 0 survived.
TEST_CASE("split rule (d): a moving-membership weight of 0 or below counts as 1", "[index][octree]") {
  for (const int w : {1, 0, -5}) {
    INFO("moving_membership_weight " << w);
    IndexConfig c = SmallConfig(Strategy::kOctree, 2);
    c.optimizations.moving_membership_weight = w;
    auto ix = Index::Create(c).value();
    REQUIRE(ix.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).ok());
    REQUIRE(ix.Add(Sph(7, 7, 7, 0.1), Mobility::kStatic).ok());
    REQUIRE(ix.Add(Sph(4, 4, 4, 2.5), Mobility::kMoving).ok());  // three > N: the root is refined
    CHECK(ix.Leaves().size() == 1);
    CHECK(ix.Validate());
  }
}

// Split rule (a) pairs every two distinct child masks, the smallest too: a
// large static that reaches into a leaf's child 0 only (its box wider than
// a child, so rule (c) passes it over) and a small one in child 7 share no
// child, and the leaf splits. Found by the full mutation run of octree.cpp:
// rule (a)'s outer loop starting at the second mask survived.
TEST_CASE("split rule (a): a large member in child 0 alone and a small one elsewhere split the leaf", "[index][octree]") {
  IndexConfig c = SmallConfig(Strategy::kOctree, 1);
  c.optimizations.split_must_pay = false;  // rules (a) to (c) alone
  auto ix = Index::Create(c).value();
  // Reaches 0.6 sqrt(3) < 1.1 m past (4, 4, 4) into [4, 6]^3, child 0 of the
  // root's octant 7; its box is 2.2 m wide, wider than that octant's 2 m children.
  const PrimId large = ix.Add(Sph(3.4, 3.4, 3.4, 1.1), Mobility::kStatic).value();
  const PrimId small = ix.Add(Sph(7, 7, 7, 0.1), Mobility::kStatic).value();  // child 7 of octant 7
  std::string why;
  REQUIRE(ix.Validate(&why));
  CHECK(ix.Stats().nodes == 17);  // the root and octant 7 split
  bool apart = false;
  for (const auto& [cell, prims] : ix.Leaves())
    if (cell.edge == 2.0 && std::count(prims.begin(), prims.end(), small) == 1)
      apart = std::count(prims.begin(), prims.end(), large) == 0;
  CHECK(apart);
}

// Rule (b) follows a cluster into its one child only when every member's
// bounds lie inside that child: a large static that reaches into the
// root's octant 7 only through that octant's child 0 (the rest of it lies
// outside the octant) and a small one inside that child meet child 0
// alone, but the large one's bounds do not lie inside it, so the octant is
// not split (rule (c) passes over the large one). Either order of adding
// them. Found by the full mutation run of octree.cpp: rule (b)'s check
// starting at the second member survived.
TEST_CASE("split rule (b): one child meets all, but a member's bounds reach out of it: no split", "[index][octree]") {
  for (const bool large_first : {true, false}) {
    INFO("large first " << large_first);
    IndexConfig c = SmallConfig(Strategy::kOctree, 1);
    c.optimizations.fat_margin_edges = 0;  // the rule for exact-shape memberships (box memberships: membership_shape_test.cpp)
    c.optimizations.split_must_pay = false;  // rules (a) to (c) alone
    auto ix = Index::Create(c).value();
    const Primitive large = Sph(3.4, 3.4, 3.4, 1.1), small = Sph(4.5, 4.5, 4.5, 0.1);
    for (const Primitive& p : large_first ? std::vector{large, small} : std::vector{small, large})
      REQUIRE(ix.Add(p, Mobility::kStatic).ok());
    CHECK(ix.Stats().nodes == 9);  // the root split; its octant 7 holds both, dense
    CHECK(ix.Validate());
  }
}

// Rule (c) tries every pair of small members: of three in a row across x = 4
// (each meets children 0 and 1), the outer two do not overlap, so the root
// splits, whatever order they were added in (the order of the leaf's list).
// Found by the full mutation run of octree.cpp: the pairs' inner loop
// starting at i - 1 (so that pairs (0, j >= 2) were never tried) survived.
TEST_CASE("split rule (c): the one separable pair of three is found in any order", "[index][octree]") {
  const Primitive row[3] = {Sph(4, 1, 1, 0.35), Sph(4, 1.4, 1, 0.35), Sph(4, 1.8, 1, 0.35)};  // 0-2 apart by 0.8 > 0.7
  int order[3] = {0, 1, 2};
  do {
    INFO("order " << order[0] << order[1] << order[2]);
    IndexConfig c = SmallConfig(Strategy::kOctree, 2);  // N = 2: the third is refined
    c.optimizations.split_must_pay = false;               // rules (a) to (c) alone
    auto ix = Index::Create(c).value();
    for (const int i : order) REQUIRE(ix.Add(row[i], Mobility::kStatic).ok());
    CHECK(ix.Stats().nodes > 1);
    CHECK(ix.Validate());
  } while (std::next_permutation(order, order + 3));
}

// Rule (c) separates two small members whose bounds overlap but whose shapes
// do not (two spheres apart on a diagonal), and counts a member exactly as
// wide as a child (its bounds' largest extent equal to the child's edge)
// as small: the rule passes over members larger than a child. Found by the
// full mutation run of octree.cpp: the pair test's || made && (only
// disjoint bounds separating), and each `> half` made `>= half`, survived.
TEST_CASE("split rule (c): overlapping bounds of apart shapes separate, and a member as wide as a child is small", "[index][octree]") {
  {
    IndexConfig c = SmallConfig(Strategy::kOctree, 1);
    c.optimizations.fat_margin_edges = 0;  // the rule for exact-shape memberships (box memberships: membership_shape_test.cpp)
    c.optimizations.split_must_pay = false;
    auto ix = Index::Create(c).value();
    const Primitive a = Sph(4, 1, 1, 0.35), b = Sph(4, 1.5, 1.5, 0.35);  // 0.707 apart, > 0.7
    REQUIRE(BoundsOf(a).Overlaps(BoundsOf(b)));
    REQUIRE(ix.Add(a, Mobility::kStatic).ok());
    REQUIRE(ix.Add(b, Mobility::kStatic).ok());
    CHECK(ix.Stats().nodes > 1);
    CHECK(ix.Validate());
  }
  // A segment on x = 4 along y whose padded bounds are exactly 4 m long
  // (the root's children are 4 m): its ends are moved an ulp at a time until
  // the computed extent is 4.
  Primitive wide;
  bool found = false;
  double y0 = 0.5;
  for (int i = 0; i < 64 && !found; ++i, y0 = std::nextafter(y0, 1.0)) {
    double y1 = 4.5 - 1e-13;
    for (int j = 0; j < 400 && !found; ++j, y1 = std::nextafter(y1, 5.0)) {
      wide = Primitive::Capsule(Vec3(4, y0, 1), Vec3(4, y1, 1), 0.0).value();
      const Aabb box = BoundsOf(wide);
      found = (box.hi - box.lo).maxCoeff() == 4.0;
    }
  }
  REQUIRE(found);
  const Primitive small = Sph(4, 1, 3, 0.3);  // meets children 0 and 1, as the segment does; 2 m from it
  for (const bool wide_first : {true, false}) {
    INFO("wide first " << wide_first);
    IndexConfig c = SmallConfig(Strategy::kOctree, 1);
    c.optimizations.split_must_pay = false;
    auto ix = Index::Create(c).value();
    for (const Primitive& p : wide_first ? std::vector{wide, small} : std::vector{small, wide})
      REQUIRE(ix.Add(p, Mobility::kStatic).ok());
    CHECK(ix.Stats().nodes > 1);
    CHECK(ix.Validate());
  }
}

// A split needs, beyond the entries its members free, exactly as many as
// they take in the children: with the membership budget used up (two
// memberships of two) a split that puts each member in one child needs two
// and frees two, so it is made, with no refusal. Found by the full mutation
// run of octree.cpp: the count of entries needed starting at 1 survived.
TEST_CASE("X7: a split that needs exactly the entries its members free is made", "[index][octree][budget]") {
  IndexConfig c = SmallConfig(Strategy::kOctree, 1);
  c.entry_budget = 2;
  c.optimizations.split_must_pay = false;
  auto ix = Index::Create(c).value();
  REQUIRE(ix.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).ok());
  REQUIRE(ix.Add(Sph(7, 7, 7, 0.1), Mobility::kStatic).ok());  // the budget's last entry; the root splits
  CHECK(ix.Leaves().size() == 8);
  CHECK(ix.Totals().budget_refusals == 0);
  CHECK_FALSE(ix.BudgetReached());
  CHECK(ix.Validate());
}

// Refine tests each member against the eight children once (a counted cost):
// the Add that makes the root hold two over N = 1 costs one test of the
// root and 2 x 8 of its children, and each child then holds one. Found by
// the full mutation run of octree.cpp: the children's loop running to 8
// (one more test of child 0 per member) survived.
TEST_CASE("Refine: each member is tested against each of the eight children once", "[index][octree]") {
  IndexConfig c = SmallConfig(Strategy::kOctree, 1);
  c.optimizations.split_must_pay = false;
  auto ix = Index::Create(c).value();
  REQUIRE(ix.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).ok());
  const std::uint64_t before = ix.Totals().prim_node_tests;
  REQUIRE(ix.Add(Sph(7, 7, 7, 0.1), Mobility::kStatic).ok());
  CHECK(ix.Leaves().size() == 8);
  CHECK(ix.Totals().prim_node_tests - before == 1 + 2 * 8);
}

// A mover that leaves the root entirely is held by no leaf (an
// outside-workspace event); when it comes back its next update, finding no
// location, inserts it afresh. Every strategy that keeps a tree or a grid.
// Found by the full mutation run of octree.cpp: that insert could be
// dropped unseen in the octree (as in the grid).
TEST_CASE("a mover that leaves the workspace and comes back is held again", "[index][octree][grid]") {
  for (const Strategy st : {Strategy::kOctree, Strategy::kGrid}) {
    INFO(ToString(st));
    auto ix = Index::Create(SmallConfig(st, 1)).value();
    (void)ix.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).value();
    (void)ix.Add(Sph(7, 7, 7, 0.1), Mobility::kStatic).value();
    const PrimId m = ix.Add(Sph(7.8, 4, 4, 0.1), Mobility::kMoving).value();
    const Move out{m, Sph(8.25, 4, 4, 0.1)};  // 0.45 m: wholly past x = 8
    const StepReport r = ix.Step({&out, 1});
    CHECK(std::any_of(r.events.begin(), r.events.end(), [](const IndexEvent& e) { return e.kind == EventKind::kOutsideWorkspace; }));
    CHECK(ix.LocationsOf(m).empty());
    const Move back{m, Sph(7.8, 4, 4, 0.1)};
    (void)ix.Step({&back, 1});
    CHECK_FALSE(ix.LocationsOf(m).empty());
    std::string why;
    CHECK(ix.Validate(&why));
    INFO(why);
  }
}

// The inside-node check (the paper's): a move whose bounds stay strictly
// inside the leaf (or the tiled span of leaves) that holds the mover needs
// no neighbour search, so a step counts no neighbours; with the check off
// it counts them. Also across two leaves that tile a box. Found by the full
// mutation run of octree.cpp: the leaves' sizes taken as 0 (so that no span
// was ever found tiled) survived, as no test counted the neighbours.
TEST_CASE("inside-node check: a move strictly inside its leaves searches no neighbour", "[index][octree]") {
  for (const bool check : {true, false}) {
    INFO("inside_node_check " << check);
    IndexConfig c = SmallConfig(Strategy::kOctree, 1);
    c.optimizations.fat_margin_edges = 0;  // the rule for exact-shape memberships (box memberships: membership_shape_test.cpp)
    c.optimizations.inside_node_check = check;
    auto ix = Index::Create(c).value();
    (void)ix.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).value();
    (void)ix.Add(Sph(7, 7, 7, 0.1), Mobility::kStatic).value();  // the root splits into octants of 4 m
    const PrimId m = ix.Add(Sph(6, 2, 2, 0.5), Mobility::kMoving).value();  // inside octant 1
    const PrimId t = ix.Add(Sph(4, 6, 2, 0.5), Mobility::kMoving).value();  // across octants 2 and 3
    // Across octants 5 and 7: a span that starts at x = 4 and z = 4, not at
    // the origin (so its extent is a difference that an error would change).
    const PrimId u = ix.Add(Sph(6, 4, 6, 0.5), Mobility::kMoving).value();
    REQUIRE(ix.LocationsOf(m).size() == 1);
    REQUIRE(ix.LocationsOf(t).size() == 2);
    REQUIRE(ix.LocationsOf(u).size() == 2);
    const Move moves[] = {{m, Sph(6.2, 2.1, 1.9, 0.5)}, {t, Sph(4.1, 6.1, 2.1, 0.5)}, {u, Sph(6.1, 4.1, 5.9, 0.5)}};
    const StepReport r = ix.Step(moves);
    CHECK((r.counters.neighbours == 0) == check);
    CHECK(ix.Validate());
  }
}

// The planted bug of the bounded exhaustive check's negative control
// (planted_skip_diagonal_neighbours) skips exactly the 20 edge and corner
// directions: a mover that reaches, in one update, from strictly inside its
// leaf into the neighbour at d (and the face and edge neighbours on the
// way) is found there for every d without the bug, and with it for the 6
// face directions only. Leaves of 2 m (a static in each, N = 1), the mover
// in [2, 4]^3, whose 26 neighbours are all leaves. Found by the full
// mutation run of octree.cpp: every mutant of the planted bug's condition
// survived, as no unit test set it.
TEST_CASE("planted bug: skipping the diagonal neighbours misses exactly the 20 edge and corner directions", "[index][octree]") {
  for (const bool planted : {false, true}) {
    int missed = 0, missed_faces = 0;
    for (const auto& d : kDirs) {
      IndexConfig c = SmallConfig(Strategy::kOctree, 1);
      c.min_edge_m = 2;
      c.optimizations.fat_margin_edges = 0;  // the neighbour search itself: one leaf before, the neighbour after
      c.planted_skip_diagonal_neighbours = planted;
      auto ix = Index::Create(c).value();
      for (int i = 0; i < 64; ++i) (void)ix.Add(Sph(1 + 2 * (i % 4), 1 + 2 * (i / 4 % 4), 1 + 2 * (i / 16), 0.05), Mobility::kStatic).value();
      const Vec3 dir(d[0], d[1], d[2]);
      const PrimId m = ix.Add(Sph(3 + 0.75 * d[0], 3 + 0.75 * d[1], 3 + 0.75 * d[2], 0.1), Mobility::kMoving).value();
      REQUIRE(ix.LocationsOf(m).size() == 1);
      const Vec3 to = Vec3::Constant(3) + 0.95 * dir;
      const Move mv{m, Sph(to.x(), to.y(), to.z(), 0.1)};
      (void)ix.Step({&mv, 1});
      const Vec3 nb_lo = Vec3::Constant(2) + 2 * dir;
      bool found = false;
      for (const Cell& cell : ix.LocationsOf(m)) found = found || cell.lo == nb_lo;
      INFO("direction " << d[0] << d[1] << d[2] << ", planted " << planted);
      CHECK(found == ix.Validate());
      const int nonzero = (d[0] != 0) + (d[1] != 0) + (d[2] != 0);
      missed += !found;
      missed_faces += !found && nonzero == 1;
    }
    CHECK(missed == (planted ? 20 : 0));
    CHECK(missed_faces == 0);
  }
}

// Clear forgets the budget's state with the tree: after SetSplitThreshold
// rebuilds an octree whose node budget had refused a split, or whose
// membership budget had put a mover on the fallback, with a threshold at
// which everything fits in the root, BudgetReached is false at once (no
// step needed). Found by the full mutation run of octree.cpp: Clear keeping
// the saturated flag, or the fallback's list, survived.
TEST_CASE("X7: SetSplitThreshold's rebuild forgets a refused split and the fallback", "[index][octree][budget]") {
  {
    IndexConfig c = SmallConfig(Strategy::kOctree, 1);
    c.node_budget = 1;  // the root alone: the split is refused
    auto ix = Index::Create(c).value();
    REQUIRE(ix.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).ok());
    REQUIRE(ix.Add(Sph(7, 7, 7, 0.1), Mobility::kStatic).ok());
    REQUIRE(ix.BudgetReached());
    REQUIRE(ix.SetSplitThreshold(8).ok());  // two <= 8: no split is needed
    CHECK_FALSE(ix.BudgetReached());
    CHECK(ix.Validate());
  }
  IndexConfig c = SmallConfig(Strategy::kOctree, 1);
  c.entry_budget = 6;
  c.optimizations.split_must_pay = false;
  auto ix = Index::Create(c).value();
  REQUIRE(ix.Add(Sph(1, 1, 1, 0.1), Mobility::kStatic).ok());
  REQUIRE(ix.Add(Sph(7, 7, 7, 0.1), Mobility::kStatic).ok());  // the root splits
  const PrimId m = ix.Add(Sph(6.5, 1, 1, 0.1), Mobility::kMoving).value();
  const Move mv{m, Sph(4, 4, 4, 0.4)};  // onto the root's centre: eight octants, over the budget
  (void)ix.Step({&mv, 1});
  REQUIRE(ix.OnFallback(m));
  REQUIRE(ix.BudgetReached());
  REQUIRE(ix.SetSplitThreshold(8).ok());  // the root holds all three: three memberships
  CHECK_FALSE(ix.OnFallback(m));
  CHECK_FALSE(ix.BudgetReached());
  CHECK(ix.Validate());
}

// The index's own prefilter (detail::MeetsQuiet) rejects as soon as the
// conservative bounds miss the cell on one side of one axis, and says the
// bounds decided. Near 1e6 m, where the certified test alone would accept a
// sphere 2e-12 m beyond a face, the answer shows it too. (Mutation analysis:
// its `||` made `&&`, reject only when the bounds miss on both sides,
// survived: the cell test after it answers the same near the origin.)
TEST_CASE("the index's prefilter rejects on one face and says so, where the certified test alone accepts", "[index][cell]") {
  const Cell cell{Vec3(1000, 1000, 1000), 1.0};
  for (int j = 0; j < 3; ++j)
    for (const double side : {-1.0, 1.0}) {
      Vec3 c = cell.lo + Vec3::Constant(0.5);
      c[j] = side < 0 ? cell.lo[j] - 1.0 - 2e-12 : cell.lo[j] + cell.edge + 1.0 + 2e-12;
      detail::PrimRecord r;
      r.shape = Primitive::Sphere(c, 1.0).value();
      r.box = BoundsOf(r.shape);
      r.fat = r.shape;  // the membership shape: the shape itself (no margin)
      r.fat_box = r.box;
      INFO("axis " << j << " side " << side);
      bool rejected = false;
      CHECK_FALSE(detail::MeetsQuiet(r, cell, true, &rejected));
      CHECK(rejected);
      bool unused = false;
      CHECK(detail::MeetsQuiet(r, cell, false, &unused));  // the certified test alone accepts
      CHECK_FALSE(unused);
    }
}

// The naive strategy has no structure: its Stats are all zero, the means
// too, with primitives in it. (Mutation analysis: TreeStats' default means
// made 1.0 survived; only the naive strategy returns them unassigned.)
TEST_CASE("Stats of the naive strategy: every field zero, with primitives added", "[index]") {
  IndexConfig cfg;
  cfg.strategy = Strategy::kNaive;
  auto ix = Index::Create(cfg).value();
  REQUIRE(ix.Add(Primitive::Sphere(Vec3(0.5, 0.5, 0.5), 0.1).value(), Mobility::kStatic).ok());
  REQUIRE(ix.Add(Primitive::Sphere(Vec3(-0.5, 0.5, 0.5), 0.1).value(), Mobility::kMoving).ok());
  const TreeStats t = ix.Stats();
  CHECK(t.nodes == 0);
  CHECK(t.leaves == 0);
  CHECK(t.depth == 0);
  CHECK(t.empty_leaves == 0);
  CHECK(t.mean_prims_per_nonempty_leaf == 0.0);
  CHECK(t.mean_leaves_per_prim == 0.0);
}

// Found open by the full mutation runs (table.h): no test called these three
// helpers at their boundaries, where a mutant changes only which cells are
// visited (more work, the same pairs) or which direction a tie goes.
TEST_CASE("ForEachReachedDirection: exactly the reached directions, a face touched counting as reached", "[index][cell]") {
  const Cell cell{Vec3(2, 2, 2), 2};  // [2, 4]^3
  // Per axis: the box's low end below, on or above the cell's low face, and
  // its high end below, on or above the high face.
  const double los[3] = {1.5, 2.0, 2.5}, his[3] = {3.5, 4.0, 4.5};
  const auto all = [&](const Aabb& box, bool filter) {
    std::vector<detail::Dir> got;
    detail::ForEachReachedDirection(box, cell, filter, [&](const detail::Dir& d) { got.push_back(d); });
    return got;
  };
  int cases = 0;
  for (int mask = 0; mask < 9 * 9 * 9; ++mask) {
    int m = mask;
    Aabb box;
    for (int k = 0; k < 3; ++k, m /= 9) {
      box.lo[k] = los[m % 3];
      box.hi[k] = his[m / 3 % 3];
    }
    std::vector<detail::Dir> want;
    for (const detail::Dir& d : kDirs) {
      bool reached = true;
      for (int k = 0; k < 3; ++k) {
        if (d[k] == -1) reached = reached && box.lo[k] <= cell.lo[k];
        if (d[k] == +1) reached = reached && box.hi[k] >= cell.lo[k] + cell.edge;
      }
      if (reached) want.push_back(d);
    }
    INFO("box [" << box.lo.transpose() << "] to [" << box.hi.transpose() << "]");
    REQUIRE(all(box, true) == want);  // in kDirs' order, each once
    REQUIRE(all(box, false) == std::vector<detail::Dir>(kDirs.begin(), kDirs.end()));  // no filter: all 26
    ++cases;
  }
  CHECK(cases == 729);
}

TEST_CASE("StrictlyInside: a box on a face of the cell is not strictly inside", "[index][cell]") {
  const Cell cell{Vec3(2, 2, 2), 2};
  const Aabb inside{Vec3(2.5, 2.5, 2.5), Vec3(3.5, 3.5, 3.5)};
  CHECK(detail::StrictlyInside(inside, cell));
  for (int k = 0; k < 3; ++k) {
    INFO("axis " << k);
    Aabb low = inside, high = inside;
    low.lo[k] = 2.0;   // on the low face
    high.hi[k] = 4.0;  // on the high face
    CHECK_FALSE(detail::StrictlyInside(low, cell));
    CHECK_FALSE(detail::StrictlyInside(high, cell));
    low.lo[k] = std::nextafter(2.0, 3.0);  // just inside
    high.hi[k] = std::nextafter(4.0, 3.0);
    CHECK(detail::StrictlyInside(low, cell));
    CHECK(detail::StrictlyInside(high, cell));
  }
}

TEST_CASE("CertainlyMeets: a certified upper bound equal to the radius meets", "[index][cell]") {
  const Cell cell{Vec3(2, 2, 2), 2};
  int checked = 0;
  for (const Primitive& core : {Primitive::Sphere(Vec3(4.5, 3.0, 3.0), 0.0).value(),
                                Primitive::Capsule(Vec3(4.75, 2.5, 3.0), Vec3(5.0, 3.5, 3.25), 0.0).value(),
                                Primitive::Box(Vec3(5.0, 5.0, 3.0), Mat3::Identity(), Vec3(0.25, 0.5, 0.25), 0.0).value()}) {
    const double upper = CoreDistance(core, CellAsBox(cell)).upper;
    REQUIRE(upper > 0.0);
    for (const double r : {std::nextafter(upper, 0.0), upper, std::nextafter(upper, 1.0)}) {
      detail::PrimRecord rec;
      rec.shape = core;
      rec.shape.radius = r;
      rec.box = BoundsOf(rec.shape);
      rec.fat = rec.shape;  // the membership shape: the shape itself (no margin)
      rec.fat_box = rec.box;
      INFO("kind " << ToString(core.kind) << ", radius - upper " << r - upper);
      CHECK(detail::CertainlyMeets(rec, cell) == (r >= upper));
      ++checked;
    }
  }
  CHECK(checked == 9);
}

// The split rule and a member of a leaf that meets none of its children
// (its mask 0). Exactly, a primitive that meets a cell meets one of its
// children; the conservative cell test can accept a cell near whose edge a
// core passes within its rounding (about 1e-9 m at 1e5 m) while the
// children's cheap tests, with their smaller centres, reject each. Found by
// the full mutation runs (octree.cpp's `if (m == 0) return true` made
// `return false` survived): the split that member made left its children
// holding N or fewer, a node Validate calls mergeable. Refine now leaves such
// a member out of the decision (it would be in no child), as the merge rule
// does. The capsule is one that a random search of near-edge cores found.
TEST_CASE("split rule: a member that meets no child of its leaf is left out of the decision", "[index][octree]") {
  const Primitive cap = Primitive::Capsule(Vec3(-7.5095277181948427e-10, 49091.051422738281, -7.5095277181948427e-10),
                                           Vec3(-57.547202897125196, 49276.161468748163, 57.547202895623293),
                                           9.0197334302830649e-10)
                            .value();
  const Cell leaf{Vec3(0, 0, 0), 65536};  // [0, 2^16]^3: the capsule passes 1e-9 m outside its edge x = z = 0
  REQUIRE(MayIntersectCell(cap, leaf, true));
  for (int c = 0; c < 8; ++c) {
    const double h = 0.5 * leaf.edge;
    const Cell child{leaf.lo + Vec3((c & 1) * h, ((c >> 1) & 1) * h, ((c >> 2) & 1) * h), h};
    INFO("child " << c);
    REQUIRE_FALSE(MayIntersectCell(cap, child, true));
  }
  Primitive moved_cap = cap;
  moved_cap.a -= Vec3(1, 0, 1);
  moved_cap.b -= Vec3(1, 0, 1);
  int leaves_formed = 0;
  for (const int n : {1, 2}) {
    for (const bool must_pay : {false, true}) {
      INFO("N " << n << ", split_must_pay " << must_pay);
      // N spheres in the leaf, far apart (a split would separate them), and
      // N in the octant across the capsule's edge, so that the root splits.
      const auto build = [&](bool with_capsule) {
        IndexConfig c;
        c.strategy = Strategy::kOctree;
        c.origin_m = Vec3(-65536, 0, -65536);  // the leaf is the root's octant (+x, -y, +z)
        c.root_edge_m = 131072;
        c.min_edge_m = 1024;
        c.split_threshold = n;
        c.optimizations.split_must_pay = must_pay;
        c.optimizations.fat_margin_edges = 0;  // the rule for exact-shape memberships (box memberships: membership_shape_test.cpp)
        auto ix = Index::Create(c).value();
        // Without: the capsule 1 m farther from the leaf (deeper in its own
        // octant), where no rounding can make the leaf accept it.
        (void)ix.Add(with_capsule ? cap : moved_cap, Mobility::kStatic).value();
        for (int i = 0; i < n; ++i) {
          (void)ix.Add(Primitive::Sphere(Vec3(20000 + 20000 * i, 30000, 30000), 1.0).value(), Mobility::kStatic).value();
          (void)ix.Add(Primitive::Sphere(Vec3(-20000 - 20000 * i, 30000, -30000), 1.0).value(), Mobility::kStatic).value();
        }
        return ix;
      };
      const Index with = build(true), without = build(false);
      std::string why;
      const bool valid = with.Validate(&why);
      INFO(why);
      CHECK(valid);
      REQUIRE_FALSE(MayIntersectCell(moved_cap, leaf, true));
      // The capsule separates nothing: without the cost rule (whose cost
      // counts the capsule in the root's two octants it may meet), the tree
      // is the one without it.
      if (!must_pay) {
        CHECK(with.Stats().nodes == without.Stats().nodes);
        CHECK(with.Stats().depth == without.Stats().depth);
        leaves_formed += with.Stats().nodes >= 9;  // the root split: the leaf exists
      }
    }
  }
  CHECK(leaves_formed == 2);
}

TEST_CASE("M2: StepDisplacement is the guard's displacement of each listed move, 0 when unchanged, NaN when not listed or refused",
          "[index][guard]") {
  // The monitor's speed check reads this value back instead of measuring
  // the move again: it must be the extended shape's Displacement.
  for (const Strategy st : {Strategy::kOctree, Strategy::kGrid, Strategy::kNaive}) {
    INFO("strategy " << static_cast<int>(st));
    IndexConfig c = SmallConfig(st, 1);
    c.origin_m = Vec3(-4, -4, -4);
    auto ix = Index::Create(c).value();
    const PrimId s = ix.Add(Sph(0, 0.1, 0.1, 0.05), Mobility::kMoving).value();
    const PrimId t = ix.Add(Sph(0.5, 0.1, 0.1, 0.05), Mobility::kMoving).value();
    const PrimId f = ix.Add(Sph(1, 1, 1, 0.05), Mobility::kStatic).value();
    CHECK(std::isnan(ix.StepDisplacement(s)));  // before the first step
    std::array<Move, 2> m{Move{s, Sph(0.01, 0.1, 0.1, 0.05)}, Move{t, Sph(0.5, 0.1, 0.1, 0.05)}};
    (void)ix.Step(m);
    const Primitive before = ix.Shape(s);
    m[0].shape = Sph(0.01, 0.13, 0.1, 0.07);  // moved 3 cm, radius grown 2 cm
    (void)ix.Step(m);
    CHECK(ix.StepDisplacement(s) == Displacement(before, ix.Shape(s)));
    CHECK(ix.StepDisplacement(s) == Approx(0.05));
    CHECK(ix.StepDisplacement(t) == 0.0);                  // listed, unchanged
    CHECK(std::isnan(ix.StepDisplacement(f)));             // never listed
    CHECK(std::isnan(ix.StepDisplacement(-1)));
    CHECK(std::isnan(ix.StepDisplacement(ix.NumPrimitives())));
    Move bad{s, Sph(0.01, 0.13, 0.1, 0.07)};
    bad.shape.a.x() = std::numeric_limits<double>::quiet_NaN();
    (void)ix.Step({&bad, 1});
    CHECK(std::isnan(ix.StepDisplacement(s)));             // refused
    CHECK(std::isnan(ix.StepDisplacement(t)));             // not listed this step
  }
}
