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
//   P2  REQ-IDX-2      state machine (insert, move, remove, change N, cycle):
//                      after every command Validate holds and the leaf
//                      membership equals the exact one up to the band.
//   P5  REQ-MON-2      the buffer is enough: along continuous motion at the
//                      speed bound, with the stop taking effect only after the
//                      reaction and braking times, nothing touches.
// Each has a negative control that breaks its precondition or injects a bug
// and must be falsified (and shrunk) by rapidcheck.
#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>
#include <rapidcheck/state.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <algorithm>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "generators.h"
#include "octoguard/core/index.h"
#include "octoguard/core/monitor.h"
#include "replay.h"
#include "shrink.h"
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
  int node_budget = 0, entry_budget = 0;  // X7: tight in about one world in three (0: the defaults)
  bool budget_fallback = true;             // X7's negative control switches the fallback off
  bool split_must_pay = true;              // the split rule (d) or the rule without it, one world in two
};

// broken_fallback: X7's negative control, every world tight and the budget
// fallback switched off.
rc::Gen<WorldParams> GenWorld(double step_scale, bool guard, bool broken_fallback = false) {
  return rc::gen::exec([step_scale, guard, broken_fallback] {
    WorldParams w;
    w.seed = static_cast<std::uint64_t>(*gen::Uniform(0, 1 << 30));
    w.moving = *gen::Uniform(1, 7);
    w.statics = *gen::Uniform(0, 12);
    w.steps = *gen::Uniform(1, 25);
    w.n = *gen::Uniform(1, 12);
    w.k = *gen::Uniform(3, 7);  // min edge 1 m .. 1/16 m
    w.step_scale = step_scale;
    w.guard = guard;
    if (broken_fallback) {  // X7's negative control: busy worlds, memberships scarce, nodes plenty
      w.moving = *gen::Uniform(3, 8);
      w.statics = *gen::Uniform(4, 14);
      w.steps = *gen::Uniform(15, 30);
      w.node_budget = *gen::Uniform(200, 600);
      w.entry_budget = w.moving + w.statics + *gen::Uniform(2, 12);
    } else if (*gen::Uniform(0, 3) == 0) {  // X7: budgets that refuse splits and put primitives on the fallback
      w.node_budget = *gen::Uniform(9, 120);
      w.entry_budget = w.moving + w.statics + *gen::Uniform(1, 40);
    }
    w.budget_fallback = !broken_fallback;
    // Both split rules: the paying rule (d), the default, and the rule
    // without it, whose deeper trees exercise more of the update (and fill
    // the budgets of X7's worlds).
    w.split_must_pay = !broken_fallback && *rc::gen::arbitrary<bool>();
    RC_CLASSIFY(w.split_must_pay, "split rule (d)");
    return w;
  });
}

struct Stream {
  std::vector<PairHit> pairs;
  std::vector<std::pair<int, int>> events;  // kind, id
  bool operator==(const Stream&) const = default;
};

// The world of the parameters as a self-contained case: primitives, the
// index configuration (every optimization on) and the motion.
oracle::Case BuildCase(const WorldParams& p, const char* property) {
  std::mt19937_64 rng(p.seed);
  oracle::Case c;
  c.property = property;
  c.seed = p.seed;
  c.config.origin_m = Vec3::Constant(-4);
  c.config.root_edge_m = 8;
  c.config.min_edge_m = std::ldexp(8.0, -p.k);
  c.config.split_threshold = p.n;
  c.config.buffer_m = 0.03 + p.buffer_nudge;
  c.config.speed_guard = p.guard;
  c.config.optimizations.split_must_pay = p.split_must_pay;
  testing::WorldSpec w;
  w.moving = p.moving;
  w.statics = p.statics;
  w.extent_m = 1.25;
  w.size_m = 0.5;
  std::vector<Primitive> shapes;
  for (int i = 0; i < p.moving + p.statics; ++i) {
    shapes.push_back(testing::RandomPrimitive(rng, w));
    c.prims.emplace_back(shapes.back(), i < p.moving);
  }
  // A budget the set-up itself cannot meet is refused at set-up (tested in
  // the unit tests); such a world runs with the default budget instead.
  c.config.node_budget = p.node_budget;
  c.config.entry_budget = p.entry_budget;
  c.config.budget_fallback = p.budget_fallback;
  if (p.entry_budget > 0) {
    auto probe = Index::Create(c.config).value();
    for (const auto& [shape, mv] : c.prims)
      if (!probe.Add(shape, mv ? Mobility::kMoving : Mobility::kStatic)) {
        c.config.node_budget = c.config.entry_budget = 0;
        break;
      }
  }
  for (int i = 1; i < p.moving; i += 2) c.compatible.emplace_back(i - 1, i);
  for (int t = 0; t < p.steps; ++t) {
    std::vector<Move> moves;
    for (int i = 0; i < p.moving; ++i) {
      const auto what = rng() % 5;
      if (what == 0) continue;  // not listed
      if (what > 1) shapes[i] = testing::Step(rng, shapes[i], c.config.min_edge_m * p.step_scale, w.extent_m);
      moves.push_back({i, shapes[i]});  // what == 1: listed unchanged (its pairs are carried)
    }
    c.steps.push_back(moves);
  }
  return c;
}

// The report stream of a case through the core alone.
Stream RunCase(const oracle::Case& c) {
  auto ix = Index::Create(c.config).value();
  for (const auto& [shape, moving] : c.prims) (void)ix.Add(shape, moving ? Mobility::kMoving : Mobility::kStatic).value();
  for (const auto& [a, b] : c.compatible) (void)ix.SetCompatible(a, b);
  Stream out;
  for (const auto& moves : c.steps) {
    const StepReport r = ix.Step(moves);
    out.pairs.insert(out.pairs.end(), r.pairs.begin(), r.pairs.end());
    for (const auto& e : r.events) out.events.emplace_back(static_cast<int>(e.kind), e.id);
  }
  return out;
}

// Replays the case against the oracle; on a divergence, writes the case file
// (to $OCTOGUARD_CASE_DIR, default ./octoguard-cases/<property>-last.json, so
// the last one written is rapidcheck's final, shrunk counterexample) and fails.
void CheckCase(const oracle::Case& c) {
  const auto d = oracle::Replay(c);
  if (!d) return;
  const char* dir = std::getenv("OCTOGUARD_CASE_DIR");
  const std::string folder = dir ? dir : "octoguard-cases";
  std::filesystem::create_directories(folder);
  const std::string path = folder + "/" + c.property + "-last.json";
  std::ofstream(path) << oracle::WriteCase(c);
  // The first counterexample of this process too, before rapidcheck shrinks it.
  static std::set<std::string> first_written;
  if (first_written.insert(c.property).second) std::ofstream(folder + "/" + c.property + "-first.json") << oracle::WriteCase(c);
  RC_FAIL("cycle " + std::to_string(d->cycle) + ": " + d->what + "\n  case written to " + path);
}

// Filtered oracle (the pattern of s2's predicates): the core's certified
// interval, itself checked against the oracle by P1, settles the clear-cut
// cases; the exact oracle decides everything closer than that.
bool CertainlyMeetsCell(const Primitive& s, const Cell& cell) {
  return CoreDistance(s, CellAsBox(cell)).upper < s.radius - 1e-12;
}

// P3: no leaf that a primitive meets (exactly) lacks it.
void CheckCompleteness(const Index& ix) {
  const auto missing = oracle::FindMissingMember(ix);
  if (missing) RC_FAIL(*missing);
}

void P3Completeness(const WorldParams& p) {
  const oracle::Case c = BuildCase(p, "P3");
  RC_CLASSIFY(p.n <= 3, "N <= 3 (deep trees)");
  RC_CLASSIFY(p.k >= 6, "minimum edge <= 1/8 m");
  RC_CLASSIFY(c.NumMoves() >= 20, "20 or more moves");
  RC_CLASSIFY(c.config.entry_budget > 0, "tight budget (X7)");
  CheckCase(c);
}

void P4MonitorVsOracle(const WorldParams& p) {
  const oracle::Case c = BuildCase(p, "P4");
  RC_CLASSIFY(!RunCase(c).pairs.empty(), "imminent pairs seen");
  RC_CLASSIFY(c.config.entry_budget > 0, "tight budget (X7)");
  CheckCase(c);
}

void P6BeyondBound(const WorldParams& p) {
  const oracle::Case c = BuildCase(p, "P6");
  RC_CLASSIFY(!RunCase(c).events.empty(), "violations");
  CheckCase(c);
}

void P7Determinism(WorldParams p, double nudge) {
  const Stream a = RunCase(BuildCase(p, "P7"));
  p.buffer_nudge = nudge;
  const Stream b = RunCase(BuildCase(p, "P7"));
  RC_CLASSIFY(!a.pairs.empty(), "imminent pairs seen");
  RC_ASSERT(a == b);
}

// --- P2: the index as a state machine ---------------------------------------

struct Model {
  struct P {
    Primitive shape;
    bool moving = false, active = true;
  };
  std::vector<P> prims;
  double step_scale = 1.0;  // the negative control jumps further than the edge
  bool guard = true;
  bool split_must_pay = true;  // drawn per run: both split rules
  bool planted_fat_ignores_radius = false;  // the negative control of the containment test
};

constexpr double kP2Edge = 0.25;

IndexConfig P2Config(const Model& m) {
  IndexConfig c;
  c.origin_m = Vec3::Constant(-4);
  c.min_edge_m = kP2Edge;
  c.split_threshold = 2;
  c.buffer_m = 0.0;
  c.speed_guard = m.guard;
  c.optimizations.split_must_pay = m.split_must_pay;
  c.planted_fat_ignores_radius = m.planted_fat_ignores_radius;
  return c;
}

// Exact membership, up to the band, of the membership shape (X2): a leaf
// holds every primitive whose shape meets it exactly (completeness), and
// only primitives whose membership shape comes within 1e-9 m of it; each
// shape lies exactly inside its membership shape, which is the shape itself,
// or, in the octree with a margin, an axis-aligned box no wider along any
// axis than the shape's diameter plus twice the margin (a moving
// primitive's; a static one's without the margin).
void CheckMembership(const Index& ix) {
  std::string why;
  RC_ASSERT(ix.Validate(&why));
  for (const auto& [cell, members] : ix.Leaves()) {
    for (const PrimId id : members) {
      const Primitive& f = ix.MembershipShape(id);
      if (CertainlyMeetsCell(f, cell)) continue;
      RC_ASSERT(oracle::MeetsCell(f.Inflated(1e-9), cell));
    }
  }
  const double margin = ix.Config().optimizations.fat_margin_edges * ix.Config().min_edge_m;
  for (PrimId id = 0; id < ix.NumPrimitives(); ++id) {
    if (!ix.IsActive(id) || ix.OnFallback(id)) continue;
    const Primitive& s = ix.Shape(id);
    const Primitive& f = ix.MembershipShape(id);
    RC_ASSERT(oracle::Inside(s, f));
    if (margin > 0 && ix.Config().strategy == Strategy::kOctree) {
      RC_ASSERT(f.kind == CoreKind::kBox);
      RC_ASSERT(f.R == Mat3::Identity());
      RC_ASSERT(f.radius == 0.0);
      const double core = s.kind == CoreKind::kBox ? 2.0 * s.half.norm() : (s.b - s.a).norm();
      const double widest = core + 2.0 * s.radius + 2.0 * margin;
      for (int k = 0; k < 3; ++k) RC_ASSERT(2.0 * f.half[k] <= widest * (1 + 1e-9) + 1e-12);
    } else {
      RC_ASSERT(f.radius <= s.radius + margin * (1 + 1e-9) + 1e-12);
      RC_ASSERT(CoreDisplacement(f, s) <= margin * (1 + 1e-9) + 1e-12);
    }
  }
  CheckCompleteness(ix);
}

using Cmd = rc::state::Command<Model, Index>;

struct Insert : Cmd {
  Primitive shape;
  bool moving;
  explicit Insert(const Model&) : shape(*gen::AnyPrimitive(1.5, 0.5)), moving(*gen::Uniform(0, 2) == 1) {}
  void apply(Model& m) const override { m.prims.push_back({shape, moving, true}); }
  void run(const Model&, Index& ix) const override {
    RC_ASSERT(ix.Add(shape, moving ? Mobility::kMoving : Mobility::kStatic).ok());
    CheckMembership(ix);
  }
  void show(std::ostream& os) const override {
    os << "Insert(" << (moving ? "moving " : "static ");
    showValue(shape, os);
    os << ")";
  }
};

int PickActive(const Model& m, bool moving_only) {
  std::vector<int> ids;
  for (int i = 0; i < static_cast<int>(m.prims.size()); ++i)
    if (m.prims[i].active && (!moving_only || m.prims[i].moving)) ids.push_back(i);
  RC_PRE(!ids.empty());
  return ids[*gen::Uniform(0, static_cast<int>(ids.size()))];
}

struct MoveOne : Cmd {
  int id;
  Primitive to;
  explicit MoveOne(const Model& m) : id(PickActive(m, true)) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(*gen::Uniform(0, 1 << 30)));
    to = testing::Step(rng, m.prims[id].shape, kP2Edge * m.step_scale, 1.5);
  }
  void checkPreconditions(const Model& m) const override {
    // Separate statements: RC_PRE's expression capture evaluates both sides of &&.
    const bool ok = id < static_cast<int>(m.prims.size()) && m.prims[id].active && m.prims[id].moving;
    RC_PRE(ok);
  }
  void apply(Model& m) const override { m.prims[id].shape = to; }
  void run(const Model&, Index& ix) const override {
    const Move mv{id, to};
    (void)ix.Step({&mv, 1});
    CheckMembership(ix);
  }
  void show(std::ostream& os) const override {
    os << "Move(" << id << " -> ";
    showValue(to, os);
    os << ")";
  }
};

struct RemoveOne : Cmd {
  int id;
  explicit RemoveOne(const Model& m) : id(PickActive(m, false)) {}
  void checkPreconditions(const Model& m) const override {
    const bool ok = id < static_cast<int>(m.prims.size()) && m.prims[id].active;
    RC_PRE(ok);
  }
  void apply(Model& m) const override { m.prims[id].active = false; }
  void run(const Model&, Index& ix) const override {
    RC_ASSERT(ix.Remove(id).ok());
    CheckMembership(ix);
  }
  void show(std::ostream& os) const override { os << "Remove(" << id << ")"; }
};

struct ChangeN : Cmd {
  int n = *gen::Uniform(1, 9);
  void run(const Model&, Index& ix) const override {
    RC_ASSERT(ix.SetSplitThreshold(n).ok());
    CheckMembership(ix);
  }
  void show(std::ostream& os) const override { os << "ChangeN(" << n << ")"; }
};

struct CycleAll : Cmd {
  std::vector<Move> moves;
  explicit CycleAll(const Model& m) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(*gen::Uniform(0, 1 << 30)));
    for (int i = 0; i < static_cast<int>(m.prims.size()); ++i)
      if (m.prims[i].active && m.prims[i].moving)
        moves.push_back({i, testing::Step(rng, m.prims[i].shape, kP2Edge * m.step_scale, 1.5)});
  }
  void checkPreconditions(const Model& m) const override {
    for (const Move& mv : moves) {
      const bool ok = mv.id < static_cast<int>(m.prims.size()) && m.prims[mv.id].active;
      RC_PRE(ok);
    }
  }
  void apply(Model& m) const override {
    for (const Move& mv : moves) m.prims[mv.id].shape = mv.shape;
  }
  void run(const Model&, Index& ix) const override {
    (void)ix.Step(moves);
    CheckMembership(ix);
  }
  void show(std::ostream& os) const override { os << "Cycle(" << moves.size() << " moves)"; }
};

void P2StateMachine(double step_scale, bool guard, bool planted_fat_ignores_radius = false) {
  Model m;
  m.step_scale = step_scale;
  m.guard = guard;
  m.planted_fat_ignores_radius = planted_fat_ignores_radius;
  m.split_must_pay = *rc::gen::arbitrary<bool>();
  RC_CLASSIFY(m.split_must_pay, "split rule (d)");
  auto ix = Index::Create(P2Config(m)).value();
  rc::state::check(m, ix, rc::state::gen::execOneOfWithArgs<Insert, Insert, MoveOne, MoveOne, RemoveOne, ChangeN, CycleAll>());
}

// --- P5: the buffer is enough ------------------------------------------------
//
// One moving primitive travels in a straight line at the speed bound v toward
// static boxes. The monitor samples it every cycle T; the first sample whose
// extended shape meets a box is the warning; the primitive keeps full speed
// for latency + stop issue + braking after that sample (no credit for
// deceleration), then stops. Between fine sub-samples dt apart the distance
// changes by at most v dt, so an exact distance above v dt / 2 at every
// sub-sample proves that the unextended shapes never touch before the stop.

void P5BufferEnough(double buffer_share) {
  const double v = 0.5, T = 0.02, latency = 0.01, stop_issue = 0.004, braking = 0.016;
  const double buffer = v * (latency + T + stop_issue + braking);  // docs/safety-buffer.md
  IndexConfig c;
  c.origin_m = Vec3::Constant(-4);
  c.min_edge_m = 1.0 / 64;  // >= v T = 0.01 m
  c.buffer_m = buffer * buffer_share;
  auto ix = Index::Create(c).value();
  const Primitive start = *gen::AnyPrimitive(0.25, 0.3);
  const int nboxes = *gen::Uniform(1, 4);
  std::vector<Primitive> boxes;
  for (int i = 0; i < nboxes; ++i) {
    const Vec3 centre = *gen::Point(1.0);
    const Vec3 half = (*gen::Point(0.4)).cwiseAbs() + Vec3::Constant(0.05);
    boxes.push_back(Primitive::Box(centre, *gen::Rotation(), half).value());
  }
  // Start clear of every box by more than a buffer plus a step.
  for (const Primitive& b : boxes) RC_PRE(!oracle::Within(start, b, buffer + v * T));
  const PrimId id = ix.Add(start, Mobility::kMoving).value();
  for (const Primitive& b : boxes) (void)ix.Add(b, Mobility::kStatic).value();
  // Head for the first box's centre.
  Vec3 dir = boxes[0].a - 0.5 * (start.a + start.b);
  RC_PRE(dir.norm() > 1e-6);
  dir.normalize();
  const auto at = [&](double t) {
    Primitive p = start;
    p.a += v * t * dir;
    p.b += v * t * dir;
    return p;
  };
  double stop = -1;  // time at which the motion ends
  int cycles = 0;
  for (int k = 1; k < 400 && stop < 0; ++k, ++cycles) {
    const Move mv{id, at(k * T)};
    const StepReport r = ix.Step({&mv, 1});
    if (!r.pairs.empty()) stop = k * T + latency + stop_issue + braking;
  }
  RC_PRE(stop > 0);  // the straight line may pass every box: nothing to check
  RC_CLASSIFY(nboxes > 1, "several boxes");
  // The distance to each box along the straight motion is a convex function
  // of time (a point moving on a line against the convex Minkowski
  // difference). Its minimum over [0, stop] is found by ternary search on the
  // floating estimate; the bracket's width w bounds how far the true minimum
  // can lie from the estimate's, so the exact oracle deciding "apart by more
  // than v w + 1e-12 m" at that instant proves the unextended shapes never
  // touch before the stop. (A check at fixed sub-samples cannot: with the
  // buffer sized exactly, the margin at the stop can be arbitrarily small.)
  double closest = std::numeric_limits<double>::infinity();
  for (const Primitive& b : boxes) {
    const auto f = [&](double t) { return CoreDistance(at(t), b).distance - at(t).radius; };
    double lo = 0, hi = stop;
    for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
      const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
      if (f(m1) <= f(m2)) hi = m2;
      else lo = m1;
    }
    const double t_min = 0.5 * (lo + hi);
    closest = std::min(closest, f(t_min));
    RC_ASSERT(!oracle::Within(at(t_min), b, v * (hi - lo) + 1e-12));
  }
  // At standstill the unextended shapes are apart, exactly.
  for (const Primitive& b : boxes) RC_ASSERT(!oracle::Within(at(stop), b, 0.0));
  RC_CLASSIFY(closest < 0.004, "closest approach under 4 mm (buffer 15 mm)");
}

// --- P4m: the monitor itself, on random arms, against the oracle ---------------

// One or two serial arms of 1-8 revolute links (random axes, offsets and
// capsule radii) among random static objects; joint motion toward random
// targets, each cycle within the speed bound.
Scene RandomArmScene() {
  Scene s;
  s.source = "random arms";
  s.split_threshold = *gen::Uniform(1, 12);
  s.timing.cycle_s = 0.02;
  s.timing.latency_s = 0.01;
  s.timing.braking_s = 0.01;
  const int robots = *gen::Uniform(1, 3);
  for (int r = 0; r < robots; ++r) {
    RobotSpec rb;
    rb.name = "arm" + std::to_string(r);
    rb.X_WB.translation() = Vec3(0, r == 0 ? -0.5 : 0.5, 0);
    rb.links.push_back({"base", {}});
    const int links = *gen::Uniform(1, 9);
    Vec3 offset = Vec3::Zero();
    for (int l = 1; l <= links; ++l) {
      const double len = *gen::Dyadic(0.0625, 0.4);
      const double radius = *gen::Dyadic(0.015625, 0.0625);
      const std::string name = "l" + std::to_string(l);
      rb.links.push_back({name, {{rb.name + "/" + name, Primitive::Capsule(Vec3::Zero(), Vec3(len, 0, 0), radius).value()}}});
      JointSpec j;
      j.name = "j" + std::to_string(l);
      j.X_PJ.translation() = offset;
      const int axis = *gen::Uniform(0, 3);
      j.axis_J = Vec3::Unit(axis);
      j.lower = -3.0;
      j.upper = 3.0;
      j.velocity = 1.0;
      rb.joints.push_back(j);
      offset = Vec3(len, 0, 0);
    }
    s.robots.push_back(rb);
  }
  const int objects = *gen::Uniform(1, 7);
  for (int o = 0; o < objects; ++o) {
    SceneObject ob;
    ob.name = "obj" + std::to_string(o);
    ob.shape_O = *gen::AnyPrimitive(1.0, 0.4);
    s.objects.push_back(ob);
  }
  return s;
}

// `first_per_link`: the negative control's injected bug, a monitor that
// reports only its first collision per link and cycle.
void P4mMonitorVsOracle(bool first_per_link = false) {
  const Scene scene = RandomArmScene();
  auto created = Monitor::Create(scene);
  RC_PRE(created.ok());  // e.g. an object outside the workspace
  Monitor m = std::move(created).value();
  const SafetyBudget& budget = m.Budget();
  // Per joint: reach, velocity, robot speed bound.
  std::vector<double> reach, q, target;
  std::vector<int> robot_of;
  for (std::size_t r = 0; r < scene.robots.size(); ++r) {
    const auto R = JointReach(scene.robots[r]);
    for (double x : R) {
      reach.push_back(x);
      robot_of.push_back(static_cast<int>(r));
    }
  }
  q.assign(reach.size(), 0.0);
  const int cycles = *gen::Uniform(5, 60);
  long events = 0;
  for (int k = 0; k < cycles; ++k) {
    if (k % 20 == 0) {
      target.clear();
      for (std::size_t j = 0; j < q.size(); ++j) target.push_back(*gen::Dyadic(-2.5, 2.5));
    }
    // A step toward the target, scaled so that sum_j |dq_j| R_j <= v dt per robot (98 %).
    std::vector<double> dq(q.size());
    std::vector<double> path(scene.robots.size(), 0.0);
    for (std::size_t j = 0; j < q.size(); ++j) {
      dq[j] = std::clamp(target[j] - q[j], -scene.timing.cycle_s, scene.timing.cycle_s);  // 1 rad/s
      path[robot_of[j]] += std::abs(dq[j]) * reach[j];
    }
    // A robot holds still in about one cycle in four (its links' pairs are then carried).
    std::vector<int> holds(scene.robots.size());
    for (int& h : holds) h = *gen::Uniform(0, 3) == 0;
    for (std::size_t j = 0; j < q.size(); ++j) {
      if (holds[robot_of[j]]) continue;
      const double allowed = 0.98 * budget.robots[robot_of[j]].speed_mps * scene.timing.cycle_s;
      const double p = path[robot_of[j]];
      q[j] += p > allowed ? dq[j] * allowed / p : dq[j];
    }
    const CycleReport report = m.Step(q);
    std::vector<MonitorEvent> kept(report.events.begin(), report.events.end());
    if (first_per_link) {
      std::vector<MonitorEvent> firsts;
      for (const MonitorEvent& e : kept)
        if (std::none_of(firsts.begin(), firsts.end(), [&](const MonitorEvent& f) { return f.kind == e.kind && f.a == e.a; }))
          firsts.push_back(e);
      kept = firsts;
    }
    struct View {
      const std::vector<MonitorEvent>& events;
      bool Any(MonitorEventKind k) const {
        return std::any_of(events.begin(), events.end(), [k](const MonitorEvent& e) { return e.kind == k; });
      }
    } r{kept};
    RC_ASSERT(!r.Any(MonitorEventKind::kSpeedBound));
    RC_ASSERT(!r.Any(MonitorEventKind::kInputFault));
    if (r.Any(MonitorEventKind::kOutsideWorkspace)) return;  // the arm left the cube: nothing more to judge
    // The oracle's imminent pairs over the indexed (extended) shapes.
    const Index& ix = m.index();
    std::vector<Primitive> shapes;
    std::unique_ptr<bool[]> moving(new bool[ix.NumPrimitives()]);
    for (int id = 0; id < ix.NumPrimitives(); ++id) {
      shapes.push_back(ix.Shape(id));
      moving[id] = m.PrimitiveName(id).find('/') != std::string::npos;  // links move, objects are static
    }
    const auto exact = oracle::ImminentPairs(shapes, std::span<const bool>(moving.get(), shapes.size()),
                                             [&](int a, int b) { return ix.IsCompatible(a, b); });
    for (const auto& pair : exact) {
      const int a = pair.first, b = pair.second;  // plain names: clang 14 cannot capture structured bindings
      const bool found = std::any_of(r.events.begin(), r.events.end(), [&](const MonitorEvent& e) {
        return e.kind == MonitorEventKind::kImminentCollision && e.a == a && e.b == b;
      });
      RC_ASSERT(found);
    }
    for (const MonitorEvent& e : r.events)
      if (e.kind == MonitorEventKind::kImminentCollision) {
        ++events;
        RC_ASSERT(oracle::Within(shapes[e.a], shapes[e.b], 1e-9));
      }
  }
  std::size_t links = 0;
  for (const auto& rb : scene.robots) links += rb.joints.size();
  RC_CLASSIFY(events > 0, "imminent collisions reported");
  RC_CLASSIFY(links >= 8, "8 or more links");
  RC_CLASSIFY(scene.robots.size() == 2, "two arms");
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

TEST_CASE("P4m REQ-MON-1: the monitor on random arms reports every exact imminent pair", "[property][oracle]") {
  rc::prop("P4m: random arms of 1-8 links, joint motion within the speed bound; monitor events contain the oracle's pairs",
           [] { P4mMonitorVsOracle(); });
}

TEST_CASE("P6 REQ-IDX-4: beyond the speed bound the violation is reported and P3, P4 hold", "[property][oracle]") {
  rc::prop("P6: violations reported, index still complete", [] { P6BeyondBound(*GenWorld(3.0, true)); });
}

TEST_CASE("P7 REQ-IDX-5: the same input gives the same report stream", "[property][oracle]") {
  rc::prop("P7: two runs, identical pairs, distances and events", [] { P7Determinism(*GenWorld(1.5, true), 0.0); });
}

TEST_CASE("P2 REQ-IDX-2: the index as a state machine keeps exact membership", "[property][oracle]") {
  rc::prop("P2: insert, move, remove, change N, cycle; Validate and exact membership after each", [] {
    P2StateMachine(1.0, true);
    RC_TAG("command sequence");
  });
}

TEST_CASE("P5 REQ-MON-2: the derived buffer is enough for continuous motion and a delayed stop", "[property][oracle]") {
  rc::prop("P5: warned in time, stopped before contact", [] { P5BufferEnough(1.0); });
}

// rc::check without shrinking: a negative control has only to show that the
// property can fail (the first falsifying case is the evidence). Shrinking a
// failure of the exact-oracle state machine (P2) re-runs GMP predicates on
// every candidate and, with an unlucky seed, took over nine minutes.
template <typename Testable>
bool CheckNoShrink(const std::string& description, Testable&& testable) {
  using namespace rc::detail;
  TestParams params = configuration().testParams;
  params.disableShrinking = true;
  // Up to 2 000 cases: the check stops at the first failure, so a control
  // that can fail costs little more, while one that rarely fails still
  // fails. With ctest's 100, "negative P2" found no failure under the
  // random seed of one mutation run's set-up (its unmutated kill suite
  // failed), and passed under the next ones.
  params.maxSuccess = std::max(params.maxSuccess, 2000);
  std::cerr << std::endl << "- " << description << std::endl;
  TestMetadata metadata;
  metadata.id = description;
  metadata.description = description;
  const auto result = checkTestable(std::forward<Testable>(testable), metadata, params);
  printResultMessage(result, std::cerr);
  std::cerr << std::endl;
  return result.template is<SuccessResult>();
}

TEST_CASE("negative controls: every oracle property can fail", "[property][oracle][negative]") {
  CHECK_FALSE(CheckNoShrink("negative P2 (guard off, moves of 4 minimum edges)", [] { P2StateMachine(4.0, false); }));
  CHECK_FALSE(CheckNoShrink("negative P2 (the containment test forgets the shape's radius)",
                            [] { P2StateMachine(1.0, true, true); }));
  CHECK_FALSE(CheckNoShrink("negative P5 (a buffer of 40 % of the derived one)", [] { P5BufferEnough(0.4); }));
  CHECK_FALSE(CheckNoShrink("negative P4m (a monitor that reports one collision per link)", [] { P4mMonitorVsOracle(true); }));
  CHECK_FALSE(CheckNoShrink("negative P1 (a lower bound forged by 1e-12 m)", [] { P1Geometry(Forged); }));
  CHECK_FALSE(CheckNoShrink("negative P3 (guard off, steps of 4 minimum edges)", [] { P3Completeness(*GenWorld(4.0, false)); }));
  CHECK_FALSE(CheckNoShrink("negative P4 (guard off, steps of 4 minimum edges)", [] { P4MonitorVsOracle(*GenWorld(4.0, false)); }));
  CHECK_FALSE(CheckNoShrink("negative P6 (guard off: nothing reported)", [] { P6BeyondBound(*GenWorld(3.0, false)); }));
  CHECK_FALSE(CheckNoShrink("negative P4 X7 (tight budgets, the fallback switched off)",
                        [] { P4MonitorVsOracle(*GenWorld(1.0, true, true)); }));
  CHECK_FALSE(CheckNoShrink("negative P7 (a second run with a buffer 1e-12 m wider)",
                        [] { P7Determinism(*GenWorld(1.5, true), 1e-12); }));
}
