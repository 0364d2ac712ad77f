// libFuzzer target: the monitor's motion. The bytes choose
// one to four arms (1 to 8 links; capsules, boxes and spheres; revolute and
// prismatic joints with limits, a speed bound of 0.25 to 2 m/s), static
// objects, the timing, and a joint
// trajectory whose steps are scaled to the speed bound (one in sixteen
// beyond it). Every cycle the monitor's events are checked against the exact
// oracle: no imminent pair missed (the speed guard keeps this true beyond the
// bound, REQ-IDX-4), every reported pair within the 1e-9 m band, a
// speed-bound event for every primitive that moved farther than its bound
// allows, and the index's invariants. A miss writes the world as a case file
// (OCTOGUARD_FUZZ_CASE_OUT, default monitor_motion-finding.case.json) that
// `octoguard reproduce` replays and `--shrink` minimizes.
//
// Negative control: with OCTOGUARD_FUZZ_PLANTED set, the monitor's octree
// has the planted update bug (edge and corner neighbours skipped).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "replay.h"
#include "fuzz_bytes.h"
#include "fuzz_check.h"
#include "octoguard/core/monitor.h"
#include "oracle.h"

using namespace octoguard;

namespace {

using fuzzing::Bytes;

Vec3 Axis(int k) { return Vec3::Unit(k % 3); }

// A link's primitive in its own frame: mostly a capsule along x.
Primitive LinkShape(Bytes& b, double length) {
  const int kind = b.Int(0, 7);
  const double r = b.Int(1, 12) / 128.0;
  if (kind == 0) return Primitive::Sphere(Vec3(length, 0, 0), r).value();
  if (kind == 1) {
    const double hy = b.Int(1, 8) / 64.0, hz = b.Int(1, 8) / 64.0;  // sequenced: argument order is unspecified
    const Vec3 h(length / 2, hy, hz);
    return Primitive::Box(Vec3(length / 2, 0, 0), Mat3::Identity(), h, r / 4).value();
  }
  return Primitive::Capsule(Vec3::Zero(), Vec3(length, 0, 0), r).value();
}

bool Planted() {
  static const bool planted = std::getenv("OCTOGUARD_FUZZ_PLANTED") != nullptr;
  return planted;
}

// The monitor's index as a case file: its configuration, the shapes of
// cycle 0 and every moving shape of each cycle after.
[[noreturn]] void Miss(const Monitor& m, const std::vector<std::vector<Move>>& steps, const std::vector<Primitive>& first,
                       const std::vector<bool>& moving, const std::string& what) {
  oracle::Case c;
  c.property = "P6";
  c.config = m.index().Config();
  for (std::size_t i = 0; i < first.size(); ++i) c.prims.emplace_back(first[i], moving[i]);
  for (int a = 0; a < m.index().NumPrimitives(); ++a)
    for (int b = a + 1; b < m.index().NumPrimitives(); ++b)
      if (m.index().IsCompatible(a, b)) c.compatible.emplace_back(a, b);
  c.steps = steps;
  const char* out = std::getenv("OCTOGUARD_FUZZ_CASE_OUT");
  const std::string path = out ? out : "monitor_motion-finding.case.json";
  std::ofstream(path) << oracle::WriteCase(c);
  fuzzing::Finding(what + " (case file " + path + ": octoguard reproduce " + path + " --shrink small.json)");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  Scene s;
  s.source = "fuzz";
  s.origin_m = Vec3::Constant(-8);  // room for eight links of up to 0.5 m in every direction
  s.edge_m = 16;
  // Mostly a small N: deep trees at the minimum edge, where the update's
  // neighbour walk matters.
  s.split_threshold = b.U8() % 4 ? b.Int(1, 3) : b.Int(1, 12);
  s.timing.cycle_s = b.Int(1, 5) / 100.0;
  s.timing.latency_s = b.Int(0, 3) / 200.0;
  s.timing.braking_s = b.Int(0, 3) / 100.0;
  const int arms = 1 + (b.U8() % 8 == 0 ? b.Int(1, 3) : b.Int(0, 1));
  for (int a = 0; a < arms; ++a) {
    RobotSpec r;
    r.name = "arm" + std::to_string(a);
    const double bx = b.Coord64(1.5), by = b.Coord64(1.5), bz = b.Coord64(1.0), yaw = b.Int(0, 3) * M_PI / 2;
    r.X_WB = PoseFromXyzRpy(Vec3(bx, by, bz), Vec3(0, 0, yaw));
    r.links.push_back(LinkSpec{"base", {}});
    const int n = b.Int(1, 8);
    double length = 0;
    for (int l = 1; l <= n; ++l) {
      JointSpec j;
      j.name = "j" + std::to_string(l);
      j.type = b.U8() % 6 == 0 ? JointType::kPrismatic : JointType::kRevolute;
      j.X_PJ = PoseFromXyzRpy(Vec3(l == 1 ? 0.0 : length, 0, l == 1 ? b.Int(0, 8) / 16.0 : 0.0), Vec3::Zero());
      j.axis_J = Axis(b.Int(0, 2));
      const double lim = j.type == JointType::kPrismatic ? b.Int(1, 8) / 16.0 : b.Int(1, 12) / 4.0;
      j.lower = -lim;
      j.upper = lim;
      j.velocity = j.type == JointType::kPrismatic ? b.Int(1, 8) / 16.0 : b.Int(1, 16) / 8.0;
      r.joints.push_back(j);
      length = b.Int(4, 16) / 32.0;
      LinkSpec link{"l" + std::to_string(l), {}};
      link.primitives.push_back({r.name + "/l" + std::to_string(l), LinkShape(b, length)});
      r.links.push_back(link);
    }
    // A given speed bound of 0.25 to 2 m/s (the monitor checks every step
    // against it, and the guard keeps the index complete beyond it): the
    // derived bound of a long random arm is tens of m/s, and its buffer would
    // make every input slow under the sanitizers.
    r.max_speed_mps = b.Int(2, 16) / 8.0;
    s.robots.push_back(r);
  }
  const int objects = b.Int(0, 4);
  for (int o = 0; o < objects; ++o) {
    SceneObject obj;
    obj.name = "obj" + std::to_string(o);
    const double ox = b.Coord64(2.0), oy = b.Coord64(2.0), oz = b.Coord64(1.5);
    obj.X_WO = PoseFromXyzRpy(Vec3(ox, oy, oz), Vec3::Zero());
    const double hx = b.Int(1, 32) / 64.0, hy = b.Int(1, 32) / 64.0, hz = b.Int(1, 8) / 64.0;
    const Vec3 h(hx, hy, hz);
    obj.shape_O = b.U8() % 2 ? Primitive::Box(Vec3::Zero(), Mat3::Identity(), h).value()
                             : Primitive::Sphere(Vec3::Zero(), h.x()).value();
    s.objects.push_back(obj);
  }
  // Bounded work per input (the target runs under ASan with coverage
  // instrumentation, about 45 times slower than a release build): a minimum
  // edge of at least 1/8 m (coarser than the speed needs keeps the check
  // complete, X3); and in one input in four a small node and membership
  // budget, which exercises the budget's fallback (X7).
  auto pre = DeriveSafetyBudget(s);
  if (!pre) return 0;
  s.min_edge_m = std::max(pre.value().speed_min_edge_m, 1.0 / 8);
  if (b.U8() % 4 == 0) {
    s.node_budget = b.Int(64, 2048);
    s.entry_budget = b.Int(256, 8192);
  }
  MonitorOptions mo;
  // One byte: the strategy (one input in four the grid) and, from its next
  // bit, the split rule (d) or the rule without it: both shapes of tree.
  const std::uint8_t how = b.U8();
  mo.strategy = how % 4 == 0 ? Strategy::kGrid : Strategy::kOctree;
  mo.optimizations.split_must_pay = (how >> 2) % 2 == 0;
  mo.planted_skip_diagonal_neighbours = Planted();
  auto created = Monitor::Create(s, mo);
  if (!created) return 0;  // e.g. a primitive outside the workspace: refused at set-up
  Monitor& m = created.value();
  const SafetyBudget& budget = m.Budget();

  std::vector<double> q(m.JointNames().size(), 0.0);
  std::vector<int> robot_of;
  std::vector<double> reach;
  for (std::size_t r = 0; r < s.robots.size(); ++r) {
    const auto R = JointReach(s.robots[r]);
    for (std::size_t j = 0; j < s.robots[r].joints.size(); ++j) {
      robot_of.push_back(static_cast<int>(r));
      reach.push_back(s.robots[r].joints[j].type == JointType::kPrismatic ? 1.0 : R[j]);
    }
  }
  const Index& ix = m.index();
  const int np = ix.NumPrimitives();
  std::vector<bool> moving(static_cast<std::size_t>(np));
  std::vector<Primitive> first, before(static_cast<std::size_t>(np));
  std::vector<std::vector<Move>> steps;
  const int cycles = b.Int(2, 60);
  if (std::getenv("OCTOGUARD_FUZZ_VERBOSE"))
    std::fprintf(stderr, "monitor_motion: %zu arms, %d primitives, %d cycles, N %d, %s, minimum edge %g m, buffer %g m\n",
                 s.robots.size(), np, cycles, s.split_threshold, ToString(mo.strategy), budget.min_edge_m, budget.buffer_m);
  for (int t = 0; t < cycles && !b.empty(); ++t) {
    // The joints' steps, scaled so that each robot's path bound sum |dq| R
    // stays within 0.98 of its speed bound times the cycle; one cycle in
    // sixteen three times beyond.
    const bool beyond = t > 0 && b.U8() % 16 == 0;
    std::vector<double> dq(q.size()), path(s.robots.size(), 0.0);
    for (std::size_t j = 0; j < q.size(); ++j) {
      dq[j] = b.Int(-16, 16) / 16.0;
      path[robot_of[j]] += std::abs(dq[j]) * reach[j];
    }
    for (std::size_t j = 0; j < q.size(); ++j) {
      const double allowed = budget.robots[robot_of[j]].speed_mps * s.timing.cycle_s * (beyond ? 3.0 : 0.98);
      const double p = path[robot_of[j]];
      if (t > 0 && p > 0) q[j] += dq[j] * allowed / p;
    }
    // Within the joint limits (a limit breach is an input fault, tested elsewhere).
    std::size_t k = 0;
    for (const RobotSpec& r : s.robots)
      for (const JointSpec& j : r.joints) {
        q[k] = std::clamp(q[k], j.lower, j.upper);
        ++k;
      }
    const CycleReport rep = m.Step(q, {}, s.timing.cycle_s * t);
    // X8: the step within its work bound (proofs/work-bound.md).
    if (const char* over = ExceedsBound(rep.counters, BoundWork(m.index().LastStepWork())))
      fuzzing::Finding("cycle " + std::to_string(t) + ": " + over + " above the work bound");
    bool outside = false, fault = false;
    std::vector<std::pair<int, int>> reported;
    std::vector<int> fast;
    for (const MonitorEvent& e : rep.events) {
      if (e.kind == MonitorEventKind::kImminentCollision) reported.emplace_back(e.a, e.b);
      if (e.kind == MonitorEventKind::kOutsideWorkspace) outside = true;
      if (e.kind == MonitorEventKind::kInputFault) fault = true;
      if (e.kind == MonitorEventKind::kSpeedBound) fast.push_back(e.a);
    }
    std::vector<Primitive> shapes;
    std::vector<Move> moves;
    for (int id = 0; id < np; ++id) {
      shapes.push_back(ix.Shape(id));
      moving[id] = m.PrimitiveName(id).find('/') != std::string::npos;  // links move, objects do not
      if (t == 0) first.push_back(m.ShapeOf(id));
      else if (moving[id]) moves.push_back({static_cast<PrimId>(id), m.ShapeOf(id)});
    }
    if (t > 0) steps.push_back(moves);
    // Validate() every cycle for the octree (whose incremental update is the
    // subject); the grid's check walks every cell, so every eighth cycle.
    std::string why;
    if ((mo.strategy == Strategy::kOctree || t % 8 == 0) && !ix.Validate(&why))
      Miss(m, steps, first, moving, "cycle " + std::to_string(t) + ": the index's invariants fail: " + why);
    if (outside || fault) return 0;  // the arm left the cube: nothing more to judge
    // A speed-bound event for every primitive that moved farther than its
    // robot's bound allows in one cycle.
    if (t > 0)
      for (int id = 0; id < np; ++id) {
        if (!moving[id]) continue;
        const std::string& name = m.PrimitiveName(id);  // "arm<k>/l<n>"
        const auto r = static_cast<std::size_t>(std::stoi(name.substr(3, name.find('/') - 3)));
        const double step = Displacement(before[id], m.ShapeOf(id));
        const double bound = budget.robots.at(r).speed_mps * s.timing.cycle_s;
        if (step > bound * (1 + 1e-6) + 1e-12 && std::find(fast.begin(), fast.end(), id) == fast.end())
          Miss(m, steps, first, moving,
               "cycle " + std::to_string(t) + ": " + name + " moved " + std::to_string(step) + " m, beyond its bound " +
                   std::to_string(bound) + " m per cycle, and no speed-bound event was reported");
      }
    for (int id = 0; id < np; ++id) before[id] = m.ShapeOf(id);
    // The exact imminent pairs: the kernel's certified interval settles the
    // clear cases (lower <= exact <= upper: P1, REQ-GEO-1), the exact oracle
    // every pair whose interval straddles the sum of the radii.
    const auto within = [&](int a, int c, double band) {
      const DistanceResult d = CoreDistance(shapes[a], shapes[c]);
      const double sum = shapes[a].radius + shapes[c].radius + band;
      if (d.lower > sum * (1 + 1e-12) + 1e-12) return false;
      if (d.upper < sum * (1 - 1e-12) - 1e-12) return true;
      return oracle::Within(shapes[a], shapes[c], band);
    };
    std::vector<std::pair<int, int>> exact;
    for (int a = 0; a < np; ++a)
      for (int c = a + 1; c < np; ++c) {
        if ((!moving[a] && !moving[c]) || ix.IsCompatible(a, c)) continue;
        if (within(a, c, 0.0)) exact.emplace_back(a, c);
      }
    for (const auto& pr : exact) {
      const int a = pr.first, c = pr.second;
      if (std::find(reported.begin(), reported.end(), std::pair{a, c}) == reported.end())
        Miss(m, steps, first, moving,
             "cycle " + std::to_string(t) + ": " + m.PrimitiveName(a) + " <-> " + m.PrimitiveName(c) +
                 " is an imminent collision exactly but was not reported");
    }
    for (const auto& [a, c] : reported)
      if (!within(a, c, 1e-9))
        Miss(m, steps, first, moving,
             "cycle " + std::to_string(t) + ": " + m.PrimitiveName(a) + " <-> " + m.PrimitiveName(c) +
                 " was reported but is farther than the 1e-9 m band");
  }
  return 0;
}
