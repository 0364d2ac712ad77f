// Properties checked against the exact oracle (docs/requirements.md):
//   P1  REQ-GEO-1/2/3  geometry: the certified interval contains the exact
//                      distance; the predicate and the cell test are never
//                      wrong in the unsafe direction.
//   P3  REQ-IDX-3      completeness: within the speed bound, with every
//                      optimization on, no leaf the primitive meets is missed.
//   P4  REQ-MON-1      index vs oracle: the reported pairs contain every exact
//                      imminent pair; every extra one is within the band.
//   P6  REQ-IDX-4      beyond the speed bound the violation is reported and
//                      P3 and P4 still hold.
//   P7  REQ-IDX-5      determinism: the same input gives the same stream.
// Each has a negative control that breaks its precondition or injects a bug
// and must be falsified (and shrunk) by rapidcheck.
#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <random>
#include <string>
#include <vector>

#include "generators.h"
#include "octoguard/index.h"
#include "oracle.h"
#include "support/random_world.h"

using namespace octoguard;

namespace {

// --- P1: geometry ----------------------------------------------------------

using DistFn = DistanceResult (*)(const Primitive&, const Primitive&);
DistanceResult Core(const Primitive& a, const Primitive& b) { return CoreDistance(a, b); }
// Mutant: a lower bound that trusts the witness plus 1e-12 m. Sampling cannot
// see a picometre; the exact oracle can.
DistanceResult Forged(const Primitive& a, const Primitive& b) {
  DistanceResult r = CoreDistance(a, b);
  r.lower = r.distance + 1e-12;
  return r;
}

void P1Geometry(DistFn dist) {
  const auto [a, b] = *gen::NearPair(0.35);
  const DistanceResult r = dist(a, b);
  RC_CLASSIFY(r.distance == 0.0, "cores overlap");
  RC_TAG(std::string(ToString(a.kind)) + "-" + ToString(b.kind));
  // The exact distance lies in [lower, upper].
  RC_ASSERT(oracle::CompareCoreDistance(a, b, r.lower) >= 0);
  RC_ASSERT(oracle::CompareCoreDistance(a, b, r.upper) <= 0);
  RC_ASSERT(r.upper - r.lower <= 1e-9);
  // The predicate is never wrong in the unsafe direction.
  const double t = *gen::Dyadic(0, 0.25);
  if (oracle::Within(a, b, t)) RC_ASSERT(MayBeWithin(a, b, t));
  // Nor is the cell test.
  const Cell cell = *gen::CellNear(a.a);
  if (oracle::MeetsCell(a, cell)) RC_ASSERT(MayIntersectCell(a, cell));
}

// --- Worlds in motion (P3, P4, P6, P7) --------------------------------------

struct WorldParams {
  std::uint64_t seed = 1;
  int moving = 3, statics = 5, steps = 10, n = 4, k = 4;
  double step_scale = 1.0;  // per-step displacement / min edge
  bool guard = true;
  double buffer_nudge = 0.0;  // P7 mutant: a different buffer on the second run
};

rc::Gen<WorldParams> GenWorld(double step_scale, bool guard) {
  return rc::gen::exec([step_scale, guard] {
    WorldParams w;
    w.seed = static_cast<std::uint64_t>(*gen::Uniform(0, 1 << 30));
    w.moving = *gen::Uniform(1, 7);
    w.statics = *gen::Uniform(0, 12);
    w.steps = *gen::Uniform(1, 25);
    w.n = *gen::Uniform(1, 12);
    w.k = *gen::Uniform(3, 7);  // min edge 1 m .. 1/16 m
    w.step_scale = step_scale;
    w.guard = guard;
    return w;
  });
}

struct Stream {
  std::vector<PairHit> pairs;
  std::vector<std::pair<int, int>> events;  // kind, id
  bool operator==(const Stream&) const = default;
};

// Runs the world through an octree index (every optimization on), calling
// check(index, report, moved ids, displacements) after every step.
template <typename Check>
Stream RunWorld(const WorldParams& p, Check&& check) {
  std::mt19937_64 rng(p.seed);
  IndexConfig c;
  c.origin_m = Vec3::Constant(-4);
  c.root_edge_m = 8;
  c.min_edge_m = std::ldexp(8.0, -p.k);
  c.split_threshold = p.n;
  c.buffer_m = 0.03 + p.buffer_nudge;
  c.speed_guard = p.guard;
  auto ix = Index::Create(c).value();
  testing::WorldSpec w;
  w.moving = p.moving;
  w.statics = p.statics;
  w.extent_m = 1.25;
  w.size_m = 0.5;
  std::vector<Primitive> shapes;
  for (int i = 0; i < p.moving + p.statics; ++i) {
    shapes.push_back(testing::RandomPrimitive(rng, w));
    (void)ix.Add(shapes.back(), i < p.moving ? Mobility::kMoving : Mobility::kStatic).value();
  }
  for (int i = 1; i < p.moving; i += 2) (void)ix.SetCompatible(i - 1, i);
  Stream out;
  for (int t = 0; t < p.steps; ++t) {
    std::vector<Move> moves;
    std::vector<double> disp;
    for (int i = 0; i < p.moving; ++i) {
      if (rng() % 5 == 0) continue;
      const Primitive before = shapes[i];
      shapes[i] = testing::Step(rng, shapes[i], c.min_edge_m * p.step_scale, w.extent_m);
      // Independent displacement: the largest vertex move (the radius is fixed).
      double d = std::max((shapes[i].a - before.a).norm(), (shapes[i].b - before.b).norm());
      if (before.kind == CoreKind::kBox) {
        for (int v = 0; v < 8; ++v) {
          const Vec3 s((v & 1) ? 1 : -1, (v & 2) ? 1 : -1, (v & 4) ? 1 : -1);
          d = std::max(d, (shapes[i].a + shapes[i].R * s.cwiseProduct(shapes[i].half) - before.a -
                           before.R * s.cwiseProduct(before.half)).norm());
        }
      }
      moves.push_back({i, shapes[i]});
      disp.push_back(d);
    }
    const StepReport r = ix.Step(moves);
    out.pairs.insert(out.pairs.end(), r.pairs.begin(), r.pairs.end());
    for (const auto& e : r.events) out.events.emplace_back(static_cast<int>(e.kind), e.id);
    check(ix, r, moves, disp);
  }
  return out;
}

// P3: no leaf that a primitive meets (exactly) lacks it.
void CheckCompleteness(const Index& ix) {
  for (const auto& [cell, members] : ix.Leaves()) {
    for (int id = 0; id < ix.NumPrimitives(); ++id) {
      if (std::binary_search(members.begin(), members.end(), id)) continue;
      const Primitive& s = ix.Shape(id);
      const Aabb b = BoundsOf(s);
      if ((b.hi.array() < cell.lo.array()).any() || (b.lo.array() > cell.hi().array()).any()) continue;
      RC_ASSERT(!oracle::MeetsCell(s, cell));
    }
  }
}

// P4: reported pairs contain every exact imminent pair involving a mover of
// this step; every reported pair is within the band.
void CheckPairs(const Index& ix, const StepReport& r, const std::vector<Move>& moves, int n_moving) {
  std::vector<Primitive> shapes;
  std::vector<char> moving;
  for (int id = 0; id < ix.NumPrimitives(); ++id) {
    shapes.push_back(ix.Shape(id));
    moving.push_back(id < n_moving);
  }
  std::vector<char> moved(ix.NumPrimitives(), 0);
  for (const Move& m : moves) moved[m.id] = 1;
  std::vector<bool> mv(moving.begin(), moving.end());
  std::unique_ptr<bool[]> flags(new bool[mv.size()]);
  for (std::size_t i = 0; i < mv.size(); ++i) flags[i] = mv[i];
  const auto exact = oracle::ImminentPairs(shapes, std::span<const bool>(flags.get(), mv.size()),
                                           [&](int a, int b) { return ix.IsCompatible(a, b); });
  for (const auto& [a, b] : exact) {
    if (!moved[a] && !moved[b]) continue;
    const bool found = std::any_of(r.pairs.begin(), r.pairs.end(), [&](const PairHit& h) { return h.a == a && h.b == b; });
    RC_ASSERT(found);
  }
  for (const PairHit& h : r.pairs) RC_ASSERT(oracle::Within(shapes[h.a], shapes[h.b], 1e-9));
}

void P3Completeness(const WorldParams& p) {
  int max_leaves = 0;
  RunWorld(p, [&](const Index& ix, const StepReport&, const std::vector<Move>&, const std::vector<double>&) {
    CheckCompleteness(ix);
    max_leaves = std::max(max_leaves, ix.Stats().leaves);
  });
  RC_CLASSIFY(max_leaves > 1, "the tree split");
  RC_CLASSIFY(max_leaves > 64, "more than 64 leaves");
}

void P4MonitorVsOracle(const WorldParams& p) {
  long pairs = 0;
  RunWorld(p, [&](const Index& ix, const StepReport& r, const std::vector<Move>& moves, const std::vector<double>&) {
    CheckPairs(ix, r, moves, p.moving);
    pairs += static_cast<long>(r.pairs.size());
  });
  RC_CLASSIFY(pairs > 0, "imminent pairs seen");
}

void P6BeyondBound(const WorldParams& p) {
  const double e = std::ldexp(8.0, -p.k);
  long violations = 0;
  RunWorld(p, [&](const Index& ix, const StepReport& r, const std::vector<Move>& moves, const std::vector<double>& disp) {
    for (std::size_t i = 0; i < moves.size(); ++i) {
      const bool reported = std::any_of(r.events.begin(), r.events.end(), [&](const IndexEvent& ev) {
        return ev.kind == EventKind::kSpeedBound && ev.id == moves[i].id;
      });
      if (disp[i] > e * (1 + 1e-9)) {
        RC_ASSERT(reported);
        ++violations;
      }
      if (disp[i] < e * (1 - 1e-9)) RC_ASSERT(!reported);
    }
    CheckCompleteness(ix);
    CheckPairs(ix, r, moves, p.moving);
  });
  RC_CLASSIFY(violations > 0, "violations");
}

void P7Determinism(WorldParams p, double nudge) {
  const auto none = [](const Index&, const StepReport&, const std::vector<Move>&, const std::vector<double>&) {};
  const Stream a = RunWorld(p, none);
  p.buffer_nudge = nudge;
  const Stream b = RunWorld(p, none);
  RC_CLASSIFY(!a.pairs.empty(), "imminent pairs seen");
  RC_ASSERT(a == b);
}

}  // namespace

TEST_CASE("P1 REQ-GEO-1 REQ-GEO-2 REQ-GEO-3: geometry against the exact oracle", "[property][oracle]") {
  rc::prop("P1: exact distance in [lower, upper]; predicate and cell test never unsafe", [] { P1Geometry(Core); });
}

TEST_CASE("P3 REQ-IDX-3: completeness, no leaf missed within the speed bound", "[property][oracle]") {
  rc::prop("P3: every leaf a primitive exactly meets holds it", [] { P3Completeness(*GenWorld(1.0, true)); });
}

TEST_CASE("P4 REQ-MON-1: the index reports every exact imminent pair", "[property][oracle]") {
  rc::prop("P4: reported pairs contain the oracle's; extras within 1e-9 m", [] { P4MonitorVsOracle(*GenWorld(1.0, true)); });
}

TEST_CASE("P6 REQ-IDX-4: beyond the speed bound the violation is reported and P3, P4 hold", "[property][oracle]") {
  rc::prop("P6: violations reported, index still complete", [] { P6BeyondBound(*GenWorld(3.0, true)); });
}

TEST_CASE("P7 REQ-IDX-5: the same input gives the same report stream", "[property][oracle]") {
  rc::prop("P7: two runs, identical pairs, distances and events", [] { P7Determinism(*GenWorld(1.5, true), 0.0); });
}

TEST_CASE("negative controls: every oracle property can fail", "[property][oracle][negative]") {
  CHECK_FALSE(rc::check("negative P1 (a lower bound forged by 1e-12 m)", [] { P1Geometry(Forged); }));
  CHECK_FALSE(rc::check("negative P3 (guard off, steps of 4 minimum edges)", [] { P3Completeness(*GenWorld(4.0, false)); }));
  CHECK_FALSE(rc::check("negative P4 (guard off, steps of 4 minimum edges)", [] { P4MonitorVsOracle(*GenWorld(4.0, false)); }));
  CHECK_FALSE(rc::check("negative P6 (guard off: nothing reported)", [] { P6BeyondBound(*GenWorld(3.0, false)); }));
  CHECK_FALSE(rc::check("negative P7 (a second run with a buffer 1e-12 m wider)",
                        [] { P7Determinism(*GenWorld(1.5, true), 1e-12); }));
}
