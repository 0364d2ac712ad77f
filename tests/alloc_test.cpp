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
  int collisions = 0, speed = 0, outside = 0, faults = 0;
  std::size_t events = 0;
};
WorstCycle RunWorstCycle(const std::string& robots, const std::vector<double>& q0, const std::vector<double>& q1) {
  std::string objects;
  for (int i = 0; i < 48; ++i)
    objects += std::string(i ? ", " : "") + "{\"name\": \"o" + std::to_string(i) +
               "\", \"movable\": true, \"pose\": {\"xyz_m\": [0, 0, 0]}, \"shape\": {\"type\": \"sphere\", \"center_m\": [0, 0, 0], \"radius_m\": 0.05}}";
  const std::string text = "{\"format\": \"octoguard-scene/1\", \"workspace\": {\"origin_m\": [-4, -4, -4], \"edge_m\": 8}, "
                           "\"timing\": {\"cycle_s\": 0.01}, \"robots\": [" + robots + "], \"objects\": [" + objects + "]}";
  auto scene = ParseScene(text, "crowd.json");
  INFO((scene.ok() ? std::string() : scene.error().message));
  REQUIRE(scene.ok());
  auto made = Monitor::Create(scene.value());
  INFO((made.ok() ? std::string() : made.error().message));
  REQUIRE(made.ok());
  Monitor m = std::move(made.value());
  std::vector<ObjectPose> poses;
  for (int i = 0; i < 48; ++i) poses.push_back({i, PoseFromXyzRpy(Vec3(0, 0, 0), Vec3::Zero())});
  (void)m.Step(q0, poses, 0.0);
  for (ObjectPose& p : poses) p.X_WO = PoseFromXyzRpy(Vec3(3.99, 0, 0), Vec3::Zero());
  WorstCycle w;
  const long before = octoguard::testing::AllocationCount().load();
  const CycleReport r = m.Step(q1, poses, 0.01);
  w.allocations = octoguard::testing::AllocationCount().load() - before;
  w.events = r.events.size();
  for (const MonitorEvent& e : r.events) {
    w.collisions += e.kind == MonitorEventKind::kImminentCollision;
    w.speed += e.kind == MonitorEventKind::kSpeedBound;
    w.outside += e.kind == MonitorEventKind::kOutsideWorkspace;
    w.faults += e.kind == MonitorEventKind::kInputFault;
  }
  return w;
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
