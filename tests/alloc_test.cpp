// X6: a steady-state step allocates nothing. Global operator new is replaced
// in this executable (and only here) by a counting one.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "octoguard/core/index.h"

#include "support/counting_new.h"

using namespace octoguard;

namespace {

// Two 7-link arms (capsules) swinging over 21 static boxes, like the paper's
// workspace: 35 primitives. Link j of arm s at step t.
void Arms(int t, std::vector<Move>& moves, const std::vector<PrimId>& ids) {
  moves.clear();
  for (int s = 0; s < 2; ++s) {
    Vec3 p(s == 0 ? -0.6 : 0.6, 0.0, 0.0);
    double yaw = 0.3 * std::sin(0.002 * t + s), pitch = 0.4;
    for (int j = 0; j < 7; ++j) {
      pitch += 0.25 * std::sin(0.003 * t + 0.7 * j + s);
      const Vec3 d = 0.22 * Vec3(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
      moves.push_back({ids[s * 7 + j], Primitive::Capsule(p, p + d, 0.05).value()});
      p += d;
    }
  }
}

}  // namespace

TEST_CASE("X6: zero heap allocations over 10 000 steady-state steps, every strategy", "[index][alloc]") {
  // Every strategy, and the octree also under the split rule without (d),
  // whose tree splits and merges as the arms move (under (d) it may not).
  std::vector<std::pair<Strategy, bool>> variants;
  for (Strategy strategy : kAllStrategies) variants.emplace_back(strategy, true);
  variants.emplace_back(Strategy::kOctree, false);
  for (const auto& [strategy, pays] : variants) {
    IndexConfig cfg;
    cfg.strategy = strategy;
    cfg.optimizations.split_must_pay = pays;
    cfg.buffer_m = 0.03;
    cfg.min_edge_m = 1.0 / 16;
    auto ix = Index::Create(cfg).value();
    std::vector<PrimId> ids;
    std::vector<Move> moves;
    moves.reserve(14);
    for (int i = 0; i < 14; ++i) ids.push_back(ix.Add(Primitive::Sphere(Vec3(0, 0, 0), 0.05).value(), Mobility::kMoving).value());
    Arms(0, moves, ids);
    for (const Move& m : moves) {  // start the links where step 0 puts them
      (void)ix.Remove(m.id);
    }
    ids.clear();
    for (const Move& m : moves) ids.push_back(ix.Add(m.shape, Mobility::kMoving).value());
    for (int i = 0; i < 21; ++i) {
      const double x = -2.0 + 0.2 * i, y = (i % 3 - 1) * 0.8, z = -0.3 - 0.1 * (i % 2);
      (void)ix.Add(Primitive::Box(Vec3(x, y, z), Mat3::Identity(), Vec3(0.3, 0.2, 0.05)).value(), Mobility::kStatic).value();
    }
    for (int a = 0; a < 2; ++a)
      for (int j = 1; j < 7; ++j) (void)ix.SetCompatible(ids[a * 7 + j - 1], ids[a * 7 + j]);
    for (int t = 1; t <= 500; ++t) {  // warm-up: pools reach their working size
      Arms(t, moves, ids);
      (void)ix.Step(moves);
    }
    const std::uint64_t growths_before = ix.Totals().capacity_growths;
    std::uint64_t pairs = 0, splits_merges = 0;
    const long before = octoguard::testing::AllocationCount().load();
    for (int t = 501; t <= 10500; ++t) {
      Arms(t, moves, ids);  // building the moves allocates nothing either
      const StepReport r = ix.Step(moves);
      pairs += r.pairs.size();
      splits_merges += r.counters.splits + r.counters.merges;
    }
    const long allocations = octoguard::testing::AllocationCount().load() - before;
    INFO(ToString(strategy) << (pays ? "" : " (rule without (d))") << ": " << pairs << " pairs, " << splits_merges << " splits+merges");
    CHECK(allocations == 0);
    CHECK(ix.Totals().capacity_growths == growths_before);
    CHECK(pairs > 0);  // the arms do come close to the boxes
    if (strategy == Strategy::kOctree && !pays) CHECK(splits_merges > 0);  // the structure does change
  }
}

#include "octoguard/core/monitor.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/trace.h"

TEST_CASE("M1: zero heap allocations in Monitor::Step over a whole task", "[monitor][alloc]") {
  const std::string dir = std::string(OCTOGUARD_SOURCE_DIR) + "/scenarios/paper/";
  auto scene = LoadScene(dir + "scene.json");
  REQUIRE(scene.ok());
  for (const char* task : {"task1", "task2", "task3"}) {
    auto m = Monitor::Create(scene.value()).value();
    auto t = LoadTrace(dir + task + ".csv", m.JointNames(), m.MovableObjects()).value();
    long events = 0;
    const long before = octoguard::testing::AllocationCount().load();
    for (std::size_t row = 0; row < t.rows(); ++row)
      events += static_cast<long>(m.Step(t.joints[row], {}, t.time_s[row]).events.size());
    const long allocations = octoguard::testing::AllocationCount().load() - before;
    INFO(task << ": " << t.rows() << " cycles, " << events << " events");
    CHECK(allocations == 0);
  }
}

namespace {

// The worst cycle of unit:M1: 48 movable spheres sit in one place, then all
// jump to the cube's edge in one cycle. `robots` is the scene's robots
// array (without brackets), `q` the joint positions of the two cycles.
struct WorstCycle {
  long allocations = 0;
  int collisions = 0, speed = 0, outside = 0, budget = 0, faults = 0, deadline = 0;
  std::size_t events = 0, reservation = 0;
};
// The cycle's events by kind, and the allocations Step made for them.
WorstCycle Tally(const CycleReport& r, long allocations) {
  WorstCycle w;
  w.allocations = allocations;
  w.events = r.events.size();
  for (const MonitorEvent& e : r.events) {
    w.collisions += e.kind == MonitorEventKind::kImminentCollision;
    w.speed += e.kind == MonitorEventKind::kSpeedBound;
    w.outside += e.kind == MonitorEventKind::kOutsideWorkspace;
    w.budget += e.kind == MonitorEventKind::kIndexBudget;
    w.faults += e.kind == MonitorEventKind::kInputFault;
    w.deadline += e.kind == MonitorEventKind::kDeadline;
  }
  return w;
}
// A clock whose every cycle overruns any deadline (M6): the worst cycle then
// carries a deadline event too.
std::int64_t LateClock(void* self) noexcept { return *static_cast<std::int64_t*>(self) += 1'000'000'000; }

WorstCycle RunWorstCycle(const std::string& robots, const std::vector<double>& q0, const std::vector<double>& q1,
                         bool late = false) {
  std::string objects;
  for (int i = 0; i < 48; ++i)
    objects += std::string(i ? ", " : "") + "{\"name\": \"o" + std::to_string(i) +
               "\", \"movable\": true, \"pose\": {\"xyz_m\": [0, 0, 0]}, \"shape\": {\"type\": \"sphere\", \"center_m\": [0, 0, 0], \"radius_m\": 0.05}}";
  const std::string text = "{\"format\": \"octoguard-scene/1\", \"workspace\": {\"origin_m\": [-4, -4, -4], \"edge_m\": 8}, "
                           "\"timing\": {\"cycle_s\": 0.01}, \"robots\": [" + robots + "], \"objects\": [" + objects + "]}";
  auto scene = ParseScene(text, "crowd.json");
  INFO((scene.ok() ? std::string() : scene.error().message));
  REQUIRE(scene.ok());
  static std::int64_t late_now = 0;
  MonitorOptions options;
  if (late) options.clock = MonitorClock{&LateClock, &late_now};
  auto made = Monitor::Create(scene.value(), options);
  INFO((made.ok() ? std::string() : made.error().message));
  REQUIRE(made.ok());
  Monitor m = std::move(made.value());
  std::vector<ObjectPose> poses;
  for (int i = 0; i < 48; ++i) poses.push_back({i, PoseFromXyzRpy(Vec3(0, 0, 0), Vec3::Zero())});
  (void)m.Step(q0, poses, 0.0);
  for (ObjectPose& p : poses) p.X_WO = PoseFromXyzRpy(Vec3(3.99, 0, 0), Vec3::Zero());
  const long before = octoguard::testing::AllocationCount().load();
  const CycleReport r = m.Step(q1, poses, 0.01);
  return Tally(r, octoguard::testing::AllocationCount().load() - before);
}

}  // namespace

TEST_CASE("M1: the cycle with the most events a scene allows allocates nothing", "[monitor][alloc]") {
  // The report's reservation (Monitor::Create) is the worst case: every
  // possible pair, two events per primitive, one per joint, and a few more.
  // Here every pair of the 48 spheres collides (1128 pairs, above the
  // reservation's floor of 1024), and each sphere breaks its speed bound and
  // leaves the workspace. Found by mutation analysis (the reservation without
  // its two events per primitive survived: no test reached the bound).
  const WorstCycle w = RunWorstCycle("", {}, {});
  INFO(w.events << " events: " << w.collisions << " collisions, " << w.speed << " speed, " << w.outside << " outside");
  CHECK(w.collisions == 48 * 47 / 2);
  CHECK(w.speed == 48);
  CHECK(w.outside == 48);
  CHECK(w.allocations == 0);
}

// The same worst cycle with a fault for each of 120 joints as well: the
// reservation's term per joint is needed once a robot has more joints than
// the reservation's slack (found by the full mutation run: the joint count
// dropped from the reservation survived, as no test had a fault per joint).
TEST_CASE("M1 with a robot: a fault per joint in the cycle with the most events allocates nothing", "[monitor][alloc]") {
  constexpr int kJoints = 120;
  std::string links = "{\"name\": \"l0\"}", joints;
  for (int j = 0; j < kJoints; ++j) {
    links += ", {\"name\": \"l" + std::to_string(j + 1) + "\"}";
    joints += std::string(j ? ", " : "") + "{\"name\": \"j" + std::to_string(j) + "\", \"type\": \"revolute\", \"parent\": \"l" +
              std::to_string(j) + "\", \"child\": \"l" + std::to_string(j + 1) +
              "\", \"origin\": {\"xyz_m\": [0, 0, 0.001]}, \"axis\": [0, 0, 1], \"lower\": -3, \"upper\": 3, \"velocity\": 1}";
  }
  const WorstCycle w = RunWorstCycle("{\"name\": \"snake\", \"links\": [" + links + "], \"joints\": [" + joints + "]}",
                                     std::vector<double>(kJoints, 0.0),
                                     std::vector<double>(kJoints, std::numeric_limits<double>::quiet_NaN()));
  INFO(w.events << " events: " << w.collisions << " collisions, " << w.speed << " speed, " << w.outside << " outside, "
                << w.faults << " faults");
  CHECK(w.collisions == 48 * 47 / 2);
  CHECK(w.speed == 48);
  CHECK(w.outside == 48);
  CHECK(w.faults == kJoints);
  CHECK(w.allocations == 0);
}

// M1 with M6: the same worst cycle, late as well (its deadline event is in
// the reservation).
TEST_CASE("M1 with M6: the cycle with the most events, over its deadline too, allocates nothing", "[monitor][alloc][deadline]") {
  const WorstCycle w = RunWorstCycle("", {}, {}, true);
  CHECK(w.collisions == 48 * 47 / 2);
  CHECK(w.speed == 48);
  CHECK(w.outside == 48);
  CHECK(w.deadline == 1);
  CHECK(w.allocations == 0);
}

// X6 at set-up: adding primitives up to reserve_primitives allocates nothing
// (the table, the structures' per-primitive arrays, their node and
// membership pools are all reserved by Create), so a controller can add an
// object at run time without touching the heap. Found by the full mutation
// run of index.cpp: dropping the table's reservation survived, since only
// Step had been watched.
TEST_CASE("X6: Add allocates nothing up to reserve_primitives, every strategy", "[index][alloc]") {
  for (Strategy strategy : kAllStrategies) {
    INFO(ToString(strategy));
    IndexConfig cfg;
    cfg.strategy = strategy;
    cfg.reserve_primitives = 64;
    auto ix = Index::Create(cfg).value();
    std::vector<Primitive> shapes;
    for (int i = 0; i < 64; ++i)  // on a 4 x 4 x 4 lattice of 0.5 m, some across cell faces
      shapes.push_back(Primitive::Sphere(Vec3(-1 + 0.5 * (i % 4), -1 + 0.5 * (i / 4 % 4), -1 + 0.5 * (i / 16)), 0.1).value());
    const long before = octoguard::testing::AllocationCount();
    for (const Primitive& s : shapes) REQUIRE(ix.Add(s, Mobility::kStatic).ok());
    CHECK(octoguard::testing::AllocationCount() - before == 0);
    CHECK(ix.NumPrimitives() == 64);
  }
}

namespace {

// A robot of three prismatic joints (x, y, z) that carries one sphere of 1 cm.
RobotSpec Slider(int i, const Vec3& base_m, double limit_m) {
  RobotSpec r;
  r.name = "r" + std::to_string(i);
  r.X_WB.translation() = base_m;
  for (int l = 0; l < 4; ++l) r.links.push_back(LinkSpec{"l" + std::to_string(l), {}});
  r.links[3].primitives.push_back({r.name + "/ball", Primitive::Sphere(Vec3::Zero(), 0.01).value()});
  for (int j = 0; j < 3; ++j) {
    JointSpec J;
    J.name = "j" + std::to_string(j);
    J.type = JointType::kPrismatic;
    J.axis_J = Vec3::Unit(j);
    J.lower = -limit_m;
    J.upper = limit_m;
    J.velocity = 1.0;
    r.joints.push_back(J);
  }
  return r;
}

// 46 sliders (and `objects` movable spheres) sit 10 cm apart near the face
// x = 4 of the cube around the corner (y, z) = (3, 3) of its leaves, then all
// jump to (3.995, 3, 3) in one cycle: every pair collides, each breaks its
// speed bound and leaves the cube, each of the 138 joints passes its limit,
// and with the smallest membership budget that holds the home pose most of
// them go on the fallback (a sphere there meets four leaves).
WorstCycle RunTightCycle(int objects) {
  constexpr int kSliders = 46;
  Scene s;
  s.source = "tight";
  s.timing.cycle_s = 0.01;
  s.split_threshold = 1;
  s.min_edge_m = 0.03125;
  std::vector<Vec3> home;
  for (int i = 0; i < kSliders; ++i) home.push_back(Vec3(3.95 - 0.1 * (i / 16), 2.85 + 0.1 * (i % 4), 2.85 + 0.1 * (i / 4 % 4)));
  for (int i = 0; i < kSliders; ++i) s.robots.push_back(Slider(i, home[i], 0.01));
  for (int i = 0; i < objects; ++i) {
    SceneObject o;
    o.name = "o" + std::to_string(i);
    o.movable = true;
    o.shape_O = Primitive::Sphere(Vec3::Zero(), 0.01).value();
    o.X_WO.translation() = Vec3(3.65 - 0.1 * (i / 16), 2.85 + 0.1 * (i % 4), 2.85 + 0.1 * (i / 4 % 4));
    s.objects.push_back(o);
  }
  for (s.entry_budget = kSliders; !Monitor::Create(s).ok(); ++s.entry_budget) REQUIRE(s.entry_budget < 4096);
  Monitor m = Monitor::Create(s).value();
  const std::vector<double> q0(3 * kSliders, 0.0);
  (void)m.Step(q0, {}, 0.0);
  const Vec3 target(3.995, 3.0, 3.0);
  std::vector<double> q1(3 * kSliders);
  for (int i = 0; i < kSliders; ++i)
    for (int k = 0; k < 3; ++k) q1[static_cast<std::size_t>(3 * i + k)] = target[k] - home[static_cast<std::size_t>(i)][k];
  std::vector<ObjectPose> poses;
  for (int i = 0; i < objects; ++i) {
    Pose X = Pose::Identity();
    X.translation() = target;
    poses.push_back({i, X});
  }
  // The reservation as Monitor::Create makes it (docs/formats.md, "Limits").
  const std::size_t prims = kSliders + static_cast<std::size_t>(objects);
  const long before = octoguard::testing::AllocationCount().load();
  const CycleReport r = m.Step(q1, poses, 0.01);
  WorstCycle w = Tally(r, octoguard::testing::AllocationCount().load() - before);
  w.reservation = std::max<std::size_t>(1024, prims * (prims - 1) / 2) + 3 * prims + 3 * kSliders +
                  static_cast<std::size_t>(objects) + 16;
  return w;
}

}  // namespace

// The report's reservation is tight: here a cycle comes within its slack of
// 16 (and, with movable objects, within twice the object count) of it, and
// still allocates nothing. Found by the full mutation runs of monitor.cpp:
// the reservation's "+ 16" made "- 16", and its term per object subtracted,
// survived, as the worst cycles of the tests above left a slack of 112.
TEST_CASE("M1: a cycle within 32 events of the report's reservation allocates nothing", "[monitor][alloc]") {
  for (const int objects : {0, 32}) {
    const WorstCycle w = RunTightCycle(objects);
    const int prims = 46 + objects;
    INFO(objects << " objects: " << w.events << " events of " << w.reservation << " reserved: " << w.collisions
                 << " collisions, " << w.speed << " speed, " << w.outside << " outside, " << w.budget << " budget, "
                 << w.faults << " faults");
    CHECK(w.collisions == prims * (prims - 1) / 2);
    CHECK(w.speed == prims);
    CHECK(w.outside == prims);
    CHECK(w.faults == 3 * 46);
    REQUIRE(w.events <= w.reservation);
    // The precondition that makes the check sharp: the cycle's events come
    // within 32 of the reservation (without objects), and within twice the
    // object count (with them).
    if (objects == 0) CHECK(w.reservation - w.events < 32);
    if (objects > 0) CHECK(w.reservation - w.events < 2 * static_cast<std::size_t>(objects));
    CHECK(w.allocations == 0);
  }
}
