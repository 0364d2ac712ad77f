// The monitor: kinematics, the speed bound, attachments, scene and trace
// errors, input faults, the paper's three tasks and the golden report hash.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "octoguard/core/monitor.h"
#include "octoguard/io/report.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/timing.h"
#include "octoguard/io/trace.h"

using namespace octoguard;

namespace {

const std::string kPaper = std::string(OCTOGUARD_SOURCE_DIR) + "/scenarios/paper/";

// A two-link arm: base at (1, 0, 0) turned 90 degrees about z; j1 about z at
// height 0.5; j2 about y at 1 m along link1's x; link2 1 m along x.
const char* kTwoLink = R"({
  "format": "octoguard-scene/1",
  "workspace": {"origin_m": [-4, -4, -4], "edge_m": 8},
  "timing": {"cycle_s": 0.01, "latency_s": 0.01, "braking_s": 0.02},
  "robots": [{
    "name": "arm", "base": {"xyz_m": [1, 0, 0], "rpy_rad": [0, 0, 1.5707963267948966]},
    "links": [{"name": "base"},
              {"name": "l1", "primitives": [{"type": "capsule", "a_m": [0, 0, 0], "b_m": [1, 0, 0], "radius_m": 0.05}]},
              {"name": "l2", "primitives": [{"type": "capsule", "a_m": [0, 0, 0], "b_m": [1, 0, 0], "radius_m": 0.05}]}],
    "joints": [{"name": "j1", "type": "revolute", "parent": "base", "child": "l1", "origin": {"xyz_m": [0, 0, 0.5]},
                "axis": [0, 0, 1], "lower": -3, "upper": 3, "velocity": 1},
               {"name": "j2", "type": "revolute", "parent": "l1", "child": "l2", "origin": {"xyz_m": [1, 0, 0]},
                "axis": [0, 1, 0], "lower": -3, "upper": 3, "velocity": 2}]
  }],
  "objects": [{"name": "crate", "movable": true, "pose": {"xyz_m": [1.5, 1.0, 0.5]},
               "shape": {"type": "box", "half_extents_m": [0.1, 0.1, 0.1]}},
              {"name": "wall", "pose": {"xyz_m": [-3, 0, 0]}, "shape": {"type": "box", "half_extents_m": [0.1, 2, 2]}}]
})";

Scene Parse(const std::string& text) {
  auto s = ParseScene(text, "test.json");
  INFO((s.ok() ? std::string() : s.error().message));
  REQUIRE(s.ok());
  return s.value();
}

std::string SceneError(const std::string& text) {
  auto s = ParseScene(text, "bad.json");
  if (s.ok()) {
    auto b = DeriveSafetyBudget(s.value());
    if (b.ok()) return "(no error)";
    return b.error().message;
  }
  return s.error().message;
}

// Replaces the first occurrence of `from` in kTwoLink.
std::string Mutated(const std::string& from, const std::string& to) {
  std::string s = kTwoLink;
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

void CheckPose(const Pose& X, const Vec3& p, const Mat3& R) {
  CHECK((X.translation() - p).norm() < 1e-12);
  CHECK((X.linear() - R).norm() < 1e-12);
}

}  // namespace

TEST_CASE("K1: forward kinematics matches hand-computed poses", "[monitor][kinematics]") {
  const Scene s = Parse(kTwoLink);
  const RobotSpec& arm = s.robots[0];
  std::vector<Pose> X(3);
  const Mat3 Rz90 = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  SECTION("zero configuration") {
    const double q[2] = {0, 0};
    Forward(arm, q, X);
    CheckPose(X[0], Vec3(1, 0, 0), Rz90);
    CheckPose(X[1], Vec3(1, 0, 0.5), Rz90);
    CheckPose(X[2], Vec3(1, 1, 0.5), Rz90);  // link1's x is world +y
  }
  SECTION("j1 = 90 deg, j2 = 90 deg") {
    const double q[2] = {M_PI / 2, M_PI / 2};
    Forward(arm, q, X);
    // Link1 now points along world -x; link2's frame is pitched down 90 deg about its y.
    const Mat3 R1 = Eigen::AngleAxisd(M_PI, Vec3::UnitZ()).toRotationMatrix();
    CheckPose(X[1], Vec3(1, 0, 0.5), R1);
    const Mat3 R2 = R1 * Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()).toRotationMatrix();
    CheckPose(X[2], Vec3(0, 0, 0.5), R2);
    // The tip of link2 (1 m along its x) points straight down.
    const Primitive tip = Transformed(arm.links[2].primitives[0].shape_L, X[2]);
    CHECK((tip.b - Vec3(0, 0, -0.5)).norm() < 1e-12);
  }
  SECTION("prismatic joint translates along its axis") {
    RobotSpec slide = arm;
    slide.joints[1].type = JointType::kPrismatic;
    slide.joints[1].axis_J = Vec3::UnitX();
    const double q[2] = {0, 0.25};
    Forward(slide, q, X);
    CheckPose(X[2], Vec3(1, 1.25, 0.5), Rz90);
  }
}

TEST_CASE("K1: every axis sign and a corrupted pose buffer: Forward against a plain composition of 4x4 transforms",
          "[monitor][kinematics]") {
  // Found by mutation analysis (robot.cpp): a joint about -x was turned as
  // if about +x when the +x test was inverted, the shortcut about a
  // coordinate axis could be skipped unseen, and the pose's last row was
  // never checked. A chain of seven revolute joints, each with its own
  // origin rotation, about +x, +y, +z, -x, -y, -z and a skew axis.
  RobotSpec arm;
  arm.X_WB = PoseFromXyzRpy(Vec3(0.1, -0.2, 0.3), Vec3(0.3, -0.2, 0.7));
  const std::vector<Vec3> axes = {Vec3::UnitX(),  Vec3::UnitY(),  Vec3::UnitZ(),
                                  -Vec3::UnitX(), -Vec3::UnitY(), -Vec3::UnitZ(),
                                  Vec3(1, 2, 2) / 3.0};
  arm.links.resize(axes.size() + 1);
  for (std::size_t i = 0; i < axes.size(); ++i) {
    JointSpec j;
    j.X_PJ = PoseFromXyzRpy(Vec3(0.2, 0.05 * double(i), 0.1), Vec3(0.1 * double(i), 0.4, -0.3));
    j.axis_J = axes[i];
    arm.joints.push_back(j);
  }
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  int shortcut_exact = 0;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> q(axes.size());
    for (double& x : q) x = angle(rng);
    // Poses whose every entry, the last row too, is garbage: Forward writes them whole.
    std::vector<Pose> X(arm.links.size());
    for (Pose& P : X) P.matrix().setConstant(std::numeric_limits<double>::quiet_NaN());
    Forward(arm, q, X);
    Eigen::Matrix4d ref = arm.X_WB.matrix();
    for (std::size_t i = 0; i < axes.size(); ++i) {
      INFO("trial " << trial << ", joint " << i << ", q " << q[i]);
      Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
      M.topLeftCorner<3, 3>() = Eigen::AngleAxisd(q[i], axes[i]).toRotationMatrix();
      ref = ref * arm.joints[i].X_PJ.matrix() * M;
      CHECK((X[i + 1].matrix() - ref).cwiseAbs().maxCoeff() < 1e-12);
      CHECK(X[i + 1].matrix().row(3) == Eigen::RowVector4d(0, 0, 0, 1));
      // About a coordinate axis the column along it is the parent's, bit
      // for bit (the shortcut only mixes the other two columns).
      const Mat3 R_WJ = X[i].linear() * arm.joints[i].X_PJ.linear();
      for (int k = 0; k < 3; ++k)
        if (axes[i] == Vec3::Unit(k)) {
          CHECK(X[i + 1].linear().col(k) == R_WJ.col(k));
          ++shortcut_exact;
        }
    }
  }
  CHECK(shortcut_exact == 150);
}

TEST_CASE("Transformed: a box comes out with b at its centre, whatever b it went in with", "[monitor][kinematics]") {
  // Found by mutation analysis (robot.cpp): dropping `p.b = p.a` for boxes
  // survived, as every box built by Primitive::Box has b == a. A box is
  // read by its centre a alone, but b takes part in CoreDistance's
  // canonical order, so a box record handed in with another b (built by
  // hand, read from a corrupted table) must come out well formed.
  Primitive box_L = Primitive::Box(Vec3(0.1, 0.2, 0.3), Mat3::Identity(), Vec3(0.2, 0.1, 0.05)).value();
  box_L.b = Vec3(9, -9, 9);
  const Pose X_WL = PoseFromXyzRpy(Vec3(1, 2, 3), Vec3(0.3, 0.2, 0.1));
  const Primitive box_W = Transformed(box_L, X_WL);
  CHECK(box_W.b == box_W.a);
  CHECK((box_W.a - X_WL * box_L.a).norm() < 1e-15);
  CHECK((box_W.R - X_WL.linear()).norm() < 1e-15);
  CHECK(box_W.half == box_L.half);
}

TEST_CASE("K2: the derived speed bound holds under finite differences", "[monitor][kinematics]") {
  auto scene = LoadScene(kPaper + "scene.json");
  REQUIRE(scene.ok());
  std::mt19937_64 rng(3);
  for (const RobotSpec& robot : scene.value().robots) {
    const double bound = DerivedSpeedBound(robot);
    const std::size_t n = robot.joints.size();
    std::vector<Pose> X0(robot.links.size()), X1(robot.links.size());
    double worst = 0.0;
    for (int trial = 0; trial < 2000; ++trial) {
      std::vector<double> q(n), dq(n), q1(n);
      for (std::size_t j = 0; j < n; ++j) {
        const JointSpec& js = robot.joints[j];
        q[j] = std::uniform_real_distribution<double>(js.lower, js.upper)(rng);
        // Joint speeds at their limits, random signs: the worst case for the bound.
        dq[j] = (rng() % 2 ? 1.0 : -1.0) * js.velocity * (trial % 2 ? 1.0 : std::uniform_real_distribution<double>(0, 1)(rng));
      }
      const double h = 1e-7;
      for (std::size_t j = 0; j < n; ++j) q1[j] = q[j] + h * dq[j];
      Forward(robot, q, X0);
      Forward(robot, q1, X1);
      for (std::size_t l = 1; l < robot.links.size(); ++l) {
        for (const auto& lp : robot.links[l].primitives) {
          // The core end points, and points on the swept surface.
          for (const Vec3& p : {lp.shape_L.a, lp.shape_L.b, Vec3(lp.shape_L.b + lp.shape_L.radius * Vec3::UnitY()),
                                Vec3(lp.shape_L.b + lp.shape_L.radius * Vec3::UnitZ())}) {
            const double v = (X1[l] * p - X0[l] * p).norm() / h;
            worst = std::max(worst, v / bound);
          }
        }
      }
    }
    WARN(robot.name << ": derived bound " << bound << " m/s, worst finite-difference speed " << worst * bound << " m/s");
    CHECK(worst <= 1.0 + 1e-6);
    CHECK(worst > 0.3);  // the bound is not vacuous
  }
}

TEST_CASE("attached objects follow their link, detached ones stay", "[monitor]") {
  Scene s = Parse(kTwoLink);
  auto m = Monitor::Create(s).value();
  const int crate = static_cast<int>(std::find(m.PrimitiveNames().begin(), m.PrimitiveNames().end(), "crate") -
                                     m.PrimitiveNames().begin());
  REQUIRE(m.Attach("crate", "arm", "l2").ok());
  std::vector<double> q{0.0, 0.0};
  (void)m.Step(q);
  const Vec3 c0 = m.ShapeOf(crate).a;
  CHECK((c0 - Vec3(1.5, 1.0, 0.5)).norm() < 1e-12);
  const Pose X_WL0 = m.LinkPose(0, 2);
  // In l2's frame the crate is at (0, -0.5, 0): l2's x is world +y at q = 0.
  CHECK(((X_WL0.inverse() * c0) - Vec3(0, -0.5, 0)).norm() < 1e-12);
  // Turn j1 by 0.005 rad a cycle (0.5 rad/s, under its 1 rad/s limit), 20 cycles.
  for (int k = 1; k <= 20; ++k) {
    q[0] = 0.005 * k;
    const CycleReport r = m.Step(q);
    CHECK_FALSE(r.Any(MonitorEventKind::kInputFault));
  }
  const Pose& X2 = m.LinkPose(0, 2);
  // The crate keeps its pose relative to l2.
  CHECK((m.ShapeOf(crate).a - X2 * Vec3(0, -0.5, 0)).norm() < 1e-12);
  CHECK((m.ShapeOf(crate).R - X2.linear() * X_WL0.linear().transpose()).norm() < 1e-12);
  CHECK((m.ShapeOf(crate).a - c0).norm() > 0.05);  // it did move
  REQUIRE(m.Detach("crate").ok());
  const Vec3 held = m.ShapeOf(crate).a;
  q[0] = 0.0;
  for (int k = 0; k < 20; ++k) (void)m.Step(q);
  CHECK((m.ShapeOf(crate).a - held).norm() < 1e-12);
  CHECK_FALSE(m.Attach("wall", "arm", "l2").ok());  // not movable
  CHECK_THAT(m.Attach("wall", "arm", "l2").error().message, Catch::Contains("not movable"));
}

TEST_CASE("safety budget follows docs/safety-buffer.md", "[monitor][buffer]") {
  auto scene = LoadScene(kPaper + "scene.json");
  REQUIRE(scene.ok());
  const auto b = DeriveSafetyBudget(scene.value()).value();
  // 24 in/s over latency 5 ms + cycle 30 ms + braking 15 ms = the paper's 1.2 in.
  CHECK(b.robots[0].speed_mps == Approx(24 * 0.0254));
  CHECK(b.buffer_m == Approx(1.2 * 0.0254).epsilon(1e-9));
  CHECK(b.robots[0].reaction_m == Approx(0.6096 * 0.035));
  CHECK(b.robots[0].stopping_m == Approx(0.6096 * 0.015));
  CHECK(b.max_step_m == Approx(0.6096 * 0.03));
  CHECK(b.min_edge_m == 8.0 / 256);  // the smallest 8 m / 2^k >= 18.3 mm
  // Fixed by hand: at least the derived value, or a clear error.
  Scene fixed = scene.value();
  fixed.buffer_m = 0.02;
  auto bad = DeriveSafetyBudget(fixed);
  REQUIRE_FALSE(bad.ok());
  CHECK_THAT(bad.error().message, Catch::Contains("buffer_m 0.02 m is below the 0.03048 m"));
  fixed.buffer_m = 0.05;
  CHECK(DeriveSafetyBudget(fixed).value().buffer_m == 0.05);
  fixed.min_edge_m = 0.01;
  CHECK_THAT(DeriveSafetyBudget(fixed).error().message, Catch::Contains("below the largest step"));
}

// Found by the full mutation run of safety.cpp: each term and each boundary
// of the derivation, on its own.
TEST_CASE("safety budget: every term and every boundary of the derivation", "[monitor][buffer]") {
  auto loaded = LoadScene(kPaper + "scene.json");
  REQUIRE(loaded.ok());
  const Scene paper = loaded.value();
  const auto base = DeriveSafetyBudget(paper).value();
  REQUIRE(base.robots.size() == paper.robots.size());
  for (std::size_t i = 0; i < paper.robots.size(); ++i) CHECK(base.robots[i].name == paper.robots[i].name);

  // Z_r, the position uncertainty, is the third term of the buffer.
  Scene z = paper;
  z.timing.position_uncertainty_m = 0.01;
  const auto bz = DeriveSafetyBudget(z).value();
  CHECK(bz.robots[0].uncertainty_m == 0.01);
  CHECK(bz.robots[0].buffer_m == bz.robots[0].reaction_m + bz.robots[0].stopping_m + 0.01);
  CHECK(bz.buffer_m == Approx(base.buffer_m + 0.01).epsilon(1e-12));

  // A fixed buffer equal to the derived one is enough; a fixed edge equal to
  // the largest step is enough, and is the edge in use.
  Scene eq = paper;
  eq.buffer_m = base.derived_buffer_m;
  REQUIRE(DeriveSafetyBudget(eq).ok());
  CHECK(DeriveSafetyBudget(eq).value().buffer_m == base.derived_buffer_m);
  eq.min_edge_m = base.max_step_m;
  const auto be = DeriveSafetyBudget(eq);
  REQUIRE(be.ok());
  CHECK(be.value().min_edge_m == base.max_step_m);
  CHECK(be.value().speed_min_edge_m == base.max_step_m);
  eq.min_edge_m = 0.1;
  CHECK(DeriveSafetyBudget(eq).value().min_edge_m == 0.1);
  CHECK(DeriveSafetyBudget(eq).value().speed_min_edge_m == 0.1);

  // A step of exactly root / 2^8: that edge is the smallest root / 2^k at
  // least the step (1 m/s over a 1/32 s cycle: 8 m / 256, all exact).
  Scene dy = paper;
  for (auto& r : dy.robots) r.max_speed_mps = 1.0;
  for (auto& o : dy.objects) o.max_speed_mps = 0.0;
  dy.timing.cycle_s = 0.03125;
  const auto bd = DeriveSafetyBudget(dy).value();
  REQUIRE(bd.max_step_m == 0.03125);
  CHECK(bd.min_edge_m == dy.edge_m / 256);

  // Nothing moves: the halving stops at its floor, root / 2^24.
  Scene still = paper;
  still.robots.clear();
  still.attachments.clear();
  for (auto& o : still.objects) o.movable = false;
  const auto bs = DeriveSafetyBudget(still).value();
  CHECK(bs.max_step_m == 0.0);
  CHECK(bs.min_edge_m == still.edge_m / double(1 << 24));
}

TEST_CASE("bad scene input gets a clear, located error", "[monitor][errors]") {
  CHECK_THAT(SceneError(Mutated(R"("timing")", R"("timeing")")),
             Catch::Contains("bad.json: scene.timeing (line 4): unknown key \"timeing\""));
  CHECK_THAT(SceneError(Mutated(R"("type": "revolute", "parent": "base")", R"("parent": "base")")),
             Catch::Contains("robots[0].joints[0] (line 10): missing field \"type\""));
  CHECK_THAT(SceneError(Mutated(R"("radius_m": 0.05)", R"("radius_m": 500)")),
             Catch::Contains("robots[0].links[1].primitives[0].radius_m (line 8): 500 is outside [0, 10]: a radius is in metres"));
  CHECK_THAT(SceneError(Mutated(R"("rpy_rad": [0, 0, 1.5707963267948966])", R"("rpy_rad": [0, 0, 90])")),
             Catch::Contains("robots[0].base.rpy_rad[2] (line 6): 90 is outside [-6.283185307, 6.283185307]: angles are in radians"));
  CHECK_THAT(SceneError(Mutated(R"("velocity": 2)", R"("velocity": "fast")")),
             Catch::Contains("robots[0].joints[1].velocity (line 13): expected a number, got a string"));
  CHECK_THAT(SceneError(Mutated(R"("child": "l2")", R"("child": "l3")")),
             Catch::Contains("robots[0].joints[1].child (line 12): expected \"l2\""));
  CHECK_THAT(SceneError(Mutated(R"("cycle_s": 0.01)", R"("cycle_s": 10.5)")),
             Catch::Contains("timing.cycle_s (line 4): 10.5 is outside [1e-05, 10]: times are in seconds"));
  CHECK_THAT(SceneError(Mutated(R"("edge_m": 8})", R"("edge_m": 8,})")),
             Catch::Contains("bad.json: line 3, column"));
  CHECK_THAT(SceneError(Mutated(R"("type": "box", "half_extents_m": [0.1, 2, 2])", R"("type": "cone", "half_extents_m": [0.1, 2, 2])")),
             Catch::Contains("objects[1].shape.type (line 17): unknown primitive type \"cone\""));
  CHECK_THAT(SceneError(Mutated(R"("name": "wall")", R"("name": "crate")")), Catch::Contains("duplicate name \"crate\""));
  CHECK_THAT(SceneError(Mutated(R"("half_extents_m": [0.1, 0.1, 0.1])", R"("half_extents_m": [0.1, -0.1, 0.1])")),
             Catch::Contains("objects[0].shape.half_extents_m[1] (line 16): -0.1 is outside [0, 100]"));
  CHECK_THAT(LoadScene("/no/such/scene.json").error().message, Catch::Contains("/no/such/scene.json: cannot open the file"));
}

namespace {

// The trace tests' joints and movable object, and the message of the first
// error ParseTrace finds in a text of them ("(no error)" when it reads).
const std::vector<std::string> kArmJoints{"arm/j1", "arm/j2"};
const std::vector<std::pair<std::string, int>> kCrate{{"crate", 0}};
std::string TraceError(const std::string& text) {
  auto t = ParseTrace(text, "t.csv", kArmJoints, kCrate);
  return t.ok() ? std::string("(no error)") : t.error().message;
}

}  // namespace

TEST_CASE("bad trace input gets a clear, located error", "[monitor][errors]") {
  const auto& joints = kArmJoints;
  const auto& objects = kCrate;
  const auto err = TraceError;
  CHECK(ParseTrace("time_s,arm/j1,arm/j2\n0,0.1,0.2\n0.01,0.1,0.3\n", "t.csv", joints, objects).value().rows() == 2);
  CHECK_THAT(err("time_s,arm/j1,arm/j3\n0,0,0\n"), Catch::Contains("t.csv:1: column \"arm/j3\": the scene has no joint of that name"));
  CHECK_THAT(err("time_s,arm/j1\n0,0\n"), Catch::Contains("t.csv:1: no column for joint \"arm/j2\""));
  CHECK_THAT(err("time_s,arm/j1,arm/j2\n0,0,0\n0.01,0\n"), Catch::Contains("t.csv:3: expected 3 columns, got 2"));
  CHECK_THAT(err("time_s,arm/j1,arm/j2\n0,nan,0\n"), Catch::Contains("t.csv:2: column \"arm/j1\": nan is not a position (NaN or infinite)"));
  CHECK_THAT(err("time_s,arm/j1,arm/j2\n0,0.1x,0\n"), Catch::Contains("t.csv:2: column \"arm/j1\": \"0.1x\" is not a number"));
  CHECK_THAT(err("arm/j1,arm/j2,crate.x_m\n0,0,0\n"), Catch::Contains("object \"crate\" needs all six pose columns; missing .y_m"));
  CHECK_THAT(err("arm/j1,arm/j2,box.x_m\n0,0,0\n"), Catch::Contains("the scene has no movable object \"box\""));
  CHECK_THAT(err(""), Catch::Contains("empty trace"));
  CHECK_THAT(err("arm/j1,arm/j2\n"), Catch::Contains("has a header but no rows"));
  // Object poses are read.
  auto t = ParseTrace("arm/j1,arm/j2,crate.x_m,crate.y_m,crate.z_m,crate.roll_rad,crate.pitch_rad,crate.yaw_rad\n0,0,1,2,3,0,0,0.5\n",
                      "t.csv", joints, objects);
  REQUIRE(t.ok());
  CHECK(t.value().object_poses[0][0][1] == 2.0);
}

TEST_CASE("trace header: each column has its role and the header errors name the column", "[monitor][errors]") {
  // Found by the full mutation run of the file formats on b229243: no test
  // read an object's columns before the joints', left out one pose field at
  // a time, or checked the header errors' column numbers and hints.
  const auto& joints = kArmJoints;
  const auto& objects = kCrate;
  const auto err = TraceError;
  const char* fields[6] = {"x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"};
  // An object's six columns first, the joints after: each value where its
  // header puts it, and no object value taken for a joint.
  std::string header, row;
  for (int k = 0; k < 6; ++k) {
    header += std::string("crate.") + fields[k] + ",";
    row += std::to_string(k + 1) + ",";
  }
  auto t = ParseTrace(header + "arm/j1,arm/j2\n" + row + "0.25,-0.5\n", "t.csv", joints, objects);
  REQUIRE(t.ok());
  REQUIRE(t.value().object_poses.size() == 1);
  REQUIRE(t.value().object_poses[0].size() == 1);
  for (int k = 0; k < 6; ++k) CHECK(t.value().object_poses[0][0][static_cast<std::size_t>(k)] == k + 1.0);
  CHECK(t.value().joints[0] == std::vector<double>{0.25, -0.5});
  CHECK(t.value().source == "t.csv");
  CHECK(t.value().object_ids == std::vector<int>{0});
  CHECK_FALSE(t.value().has_time);
  CHECK(t.value().time_s == std::vector<double>{0.0});
  // The joints first, an object's columns after them (of four joints, so
  // that an object column taken for any joint index up to 3 is seen).
  const std::vector<std::string> four{"arm/j1", "arm/j2", "arm/j3", "arm/j4"};
  t = ParseTrace("arm/j1,arm/j2,arm/j3,arm/j4," + header.substr(0, header.size() - 1) + "\n0.1,0.2,0.3,0.4," +
                     row.substr(0, row.size() - 1) + "\n",
                 "t.csv", four, objects);
  REQUIRE(t.ok());
  CHECK(t.value().joints[0] == std::vector<double>{0.1, 0.2, 0.3, 0.4});
  for (int k = 0; k < 6; ++k) CHECK(t.value().object_poses[0][0][static_cast<std::size_t>(k)] == k + 1.0);
  // Each pose field left out in turn is the one the error names.
  for (int miss = 0; miss < 6; ++miss) {
    std::string h = "arm/j1,arm/j2", r = "0,0";
    for (int k = 0; k < 6; ++k)
      if (k != miss) {
        h += std::string(",crate.") + fields[k];
        r += ",0";
      }
    CHECK_THAT(err(h + "\n" + r + "\n"),
               Catch::Contains(std::string("object \"crate\" needs all six pose columns; missing .") + fields[miss]));
  }
  // A field that is no pose field, of a movable object: not taken for one.
  CHECK_THAT(err("arm/j1,arm/j2,crate.speed\n0,0,0\n"),
             Catch::Contains("t.csv:1: column \"crate.speed\": the scene has no joint of that name (expected robot/joint, "
                             "e.g. \"arm/j1\", or time_s, or object.x_m ...)"));
  // Every joint needs its column, the first one too.
  CHECK_THAT(err("time_s,arm/j2\n0,0\n"), Catch::Contains("t.csv:1: no column for joint \"arm/j1\""));
  // An empty or repeated name, located by column.
  CHECK_THAT(err("arm/j1,,arm/j2\n0,0,0\n"), Catch::Contains("t.csv:1: column 2 has no name"));
  CHECK_THAT(err("arm/j1,arm/j1,arm/j2\n0,0,0\n"), Catch::Contains("t.csv:1: column \"arm/j1\" appears twice"));
  // A header that looks like JSON (a brace or a quote) gets the hint; any
  // other unknown name does not.
  const std::string hint = "this looks like JSON";
  CHECK_THAT(err("{format\n0\n"), Catch::Contains(hint));
  CHECK_THAT(err("\"format\n0\n"), Catch::Contains(hint));
  CHECK_THAT(err("format\n0\n"), !Catch::Contains(hint) && Catch::Contains("no joint of that name"));
  CHECK(err("arm/j1,arm/j2\n") == "t.csv: the trace has a header but no rows");
  // The object's index in the scene is the one the caller gave.
  const std::vector<std::pair<std::string, int>> third{{"crate", 3}};
  auto o = ParseTrace(header + "arm/j1,arm/j2\n" + row + "0,0\n", "t.csv", joints, third);
  REQUIRE(o.ok());
  CHECK(o.value().object_ids == std::vector<int>{3});
  // A row read without a time column has time 0, also in a row object that
  // held a time before (the streaming reader fills every field).
  auto reader = TraceReader::FromText("arm/j1,arm/j2\n0,0\n", "t.csv", joints, {});
  REQUIRE(reader.ok());
  TraceRow r;
  r.time_s = 5.0;
  auto more = reader.value().Next(&r);
  REQUIRE(more.ok());
  CHECK(more.value());
  CHECK(r.time_s == 0.0);
}

TEST_CASE("M3: input faults are reported and never corrupt the index", "[monitor][faults]") {
  auto m = Monitor::Create(Parse(kTwoLink)).value();
  std::vector<double> q{0.0, 0.0};
  (void)m.Step(q, {}, 0.0);
  const Vec3 tip = m.ShapeOf(1).b;
  SECTION("NaN joint: fault, the robot keeps its pose") {
    q[1] = std::numeric_limits<double>::quiet_NaN();
    const CycleReport r = m.Step(q, {}, 0.01);
    REQUIRE(r.Any(MonitorEventKind::kInputFault));
    CHECK(std::string(r.events[0].detail) == "joint position is not finite");
    CHECK(m.JointNames()[r.events[0].joint] == "arm/j2");
    CHECK(m.ShapeOf(1).b == tip);
    CHECK(m.index().Validate());
  }
  SECTION("a joint beyond its limit") {
    q[0] = 3.2;
    const CycleReport r = m.Step(q, {}, 0.01);
    REQUIRE(r.Any(MonitorEventKind::kInputFault));
    CHECK_THAT(FormatEventText(m, r.cycle, r.events[0]), Catch::Contains("arm/j1  joint beyond its limit (3.2"));
  }
  SECTION("a time step far from the cycle") {
    const CycleReport r = m.Step(q, {}, 0.05);
    REQUIRE(r.Any(MonitorEventKind::kInputFault));
    CHECK(std::string(r.events[0].detail) == "time step far from the configured cycle");
  }
  SECTION("a wrong number of joints") {
    const std::vector<double> short_q{0.0};
    const CycleReport r = m.Step(short_q, {}, 0.01);
    REQUIRE(r.events.size() == 1);
    CHECK(std::string(r.events[0].detail) == "wrong number of joint positions");
  }
  SECTION("a jump faster than the speed bound") {
    q[0] = 0.5;  // 0.5 rad in 10 ms
    const CycleReport r = m.Step(q, {}, 0.01);
    REQUIRE(r.Any(MonitorEventKind::kSpeedBound));
    CHECK(m.index().Validate());
  }
}

TEST_CASE("the paper's three tasks: the collisions, and the same pairs under every index", "[monitor][paper]") {
  auto scene = LoadScene(kPaper + "scene.json");
  REQUIRE(scene.ok());
  struct Expect {
    const char* task;
    long cycles;
    long first_collision;  // -1: none
  };
  for (const Expect& e : {Expect{"task1", 1000, -1}, Expect{"task2", 150, 133}, Expect{"task3", 2000, 302}}) {
    std::uint64_t reference = 0;
    for (Strategy s : kAllStrategies) {
      MonitorOptions mo;
      mo.strategy = s;
      auto m = Monitor::Create(scene.value(), mo).value();
      auto t = LoadTrace(kPaper + e.task + ".csv", m.JointNames(), m.MovableObjects());
      REQUIRE(t.ok());
      REQUIRE(static_cast<long>(t.value().rows()) == e.cycles);
      StreamHash hash;
      long first = -1;
      std::string first_pair;
      long faults = 0;
      for (std::size_t row = 0; row < t.value().rows(); ++row) {
        const CycleReport r = m.Step(t.value().joints[row], {}, t.value().time_s[row]);
        for (const MonitorEvent& ev : r.events) {
          hash.Update(FormatEventRecord(m, r.cycle, ev));
          hash.Update("\n");
          if (ev.kind != MonitorEventKind::kImminentCollision) ++faults;
          if (ev.kind == MonitorEventKind::kImminentCollision && first < 0) {
            first = static_cast<long>(r.cycle);
            first_pair = m.PrimitiveName(ev.a) + " <-> " + m.PrimitiveName(ev.b);
          }
        }
      }
      INFO(e.task << " under " << ToString(s) << ": first collision " << first << " " << first_pair);
      CHECK(faults == 0);
      CHECK(first == e.first_collision);
      if (first >= 0) CHECK_THAT(first_pair, Catch::EndsWith("table_front/top"));
      if (s == Strategy::kOctree) reference = hash.value();
      else CHECK(hash.value() == reference);
    }
  }
}

TEST_CASE("M2: task 3's report stream has a pinned golden hash", "[monitor][paper][golden]") {
  // FNV-1a over every event line of `octoguard run` (text form) for task 3;
  // `octoguard run scenarios/paper/scene.json scenarios/paper/task3.csv`
  // prints the same value as its report hash. A change here is a change in
  // behaviour: explain it in the commit that updates the constant.
  auto scene = LoadScene(kPaper + "scene.json");
  REQUIRE(scene.ok());
  auto m = Monitor::Create(scene.value()).value();
  auto t = LoadTrace(kPaper + "task3.csv", m.JointNames(), m.MovableObjects()).value();
  StreamHash hash;
  std::size_t events = 0;
  for (std::size_t row = 0; row < t.rows(); ++row) {
    const CycleReport r = m.Step(t.joints[row], {}, t.time_s[row]);
    for (const MonitorEvent& ev : r.events) {
      hash.Update(FormatEventRecord(m, r.cycle, ev));
      hash.Update("\n");
      ++events;
    }
  }
  CHECK(events == 3396);
  CHECK(hash.value() == 0x3cab858b210e2135ULL);
}

TEST_CASE("M3: an object moved out of the workspace cube is reported: its primitive and the cube's edge and no other value",
          "[monitor][faults]") {
  // Found by mutation analysis (monitor.cpp: a 0 of the outside-workspace
  // event made 1 survived): no test read the event's fields.
  auto m = Monitor::Create(Parse(kTwoLink)).value();
  const auto names = m.PrimitiveNames();
  const int crate = static_cast<int>(std::find(names.begin(), names.end(), "crate") - names.begin());
  std::vector<double> q{0.0, 0.0};
  (void)m.Step(q);
  // The crate's half extent is 0.1 m: at x = 3.95 it pokes 5 cm out of the cube [-4, 4]^3.
  const ObjectPose out{0, PoseFromXyzRpy(Vec3(3.95, 1.0, 0.5), Vec3::Zero())};
  const CycleReport r = m.Step(q, {&out, 1});
  int found = 0;
  for (const MonitorEvent& e : r.events) {
    if (e.kind != MonitorEventKind::kOutsideWorkspace) continue;
    ++found;
    CHECK(e.a == crate);
    CHECK(e.b == -1);
    CHECK(e.joint == -1);
    CHECK(e.distance_m == 0.0);
    CHECK(e.clearance_m == 0.0);
    CHECK(e.value == 0.0);
    CHECK(e.bound == 8.0);
    CHECK(std::string(e.detail) == "left the workspace cube");
    CHECK(std::string(e.unit) == "m");
  }
  CHECK(found == 1);
  // Back well inside (its extended shape too): no such event.
  const ObjectPose in{0, PoseFromXyzRpy(Vec3(3.0, 1.0, 0.5), Vec3::Zero())};
  CHECK_FALSE(m.Step(q, {&in, 1}).Any(MonitorEventKind::kOutsideWorkspace));
}

TEST_CASE("a movable object moved by the input is tracked and warned about", "[monitor]") {
  // "If somebody walks into the robot's work area and moves a box, its new
  // position must be made available" (paper, Section VI).
  auto m = Monitor::Create(Parse(kTwoLink)).value();
  const auto names = m.PrimitiveNames();
  const int crate = static_cast<int>(std::find(names.begin(), names.end(), "crate") - names.begin());
  const int l2 = static_cast<int>(std::find(names.begin(), names.end(), "arm/l2") - names.begin());
  std::vector<double> q{0.0, 0.0};
  CHECK(m.Step(q).events.empty());  // the crate at (1.5, 1, 0.5) is 0.35 m from l2's axis
  // Move the crate 5 mm a cycle (0.5 m/s, under its speed bound) towards l2,
  // which runs from (1, 1, 0.5) to (1, 2, 0.5).
  bool warned = false;
  int cycles = 0;
  for (int k = 1; k <= 60 && !warned; ++k, ++cycles) {
    const ObjectPose pose{0, PoseFromXyzRpy(Vec3(1.5 - 0.005 * k, 1.0, 0.5), Vec3::Zero())};
    const CycleReport r = m.Step(q, {&pose, 1});
    CHECK_FALSE(r.Any(MonitorEventKind::kInputFault));
    CHECK_FALSE(r.Any(MonitorEventKind::kSpeedBound));
    CHECK((m.ShapeOf(crate).a - Vec3(1.5 - 0.005 * k, 1.0, 0.5)).norm() < 1e-12);
    for (const auto& e : r.events)
      if (e.kind == MonitorEventKind::kImminentCollision && e.a == l2 && e.b == crate) warned = true;
  }
  CHECK(warned);
  CHECK(cycles > 1);  // not at once: the crate had to come closer
  // A pose for the fixed wall is an input fault, and the wall stays put.
  const ObjectPose wall{1, PoseFromXyzRpy(Vec3(0, 0, 0), Vec3::Zero())};
  const CycleReport r = m.Step(q, {&wall, 1});
  REQUIRE(r.Any(MonitorEventKind::kInputFault));
}

TEST_CASE("monitor options reach the index: every optimization off changes the work, not the report", "[monitor][options]") {
  // Found by mutation analysis: with MonitorOptions::optimizations not passed
  // on, the monitor silently ran the index's defaults and no test noticed.
  auto scene = LoadScene(kPaper + "scene.json");
  REQUIRE(scene.ok());
  struct Run {
    std::uint64_t hash = 0;
    Counters counters;
  };
  const auto run = [&](const Optimizations& o) {
    MonitorOptions mo;
    mo.optimizations = o;
    auto m = Monitor::Create(scene.value(), mo).value();
    auto t = LoadTrace(kPaper + "task3.csv", m.JointNames(), m.MovableObjects());
    REQUIRE(t.ok());
    StreamHash hash;
    Run out;
    for (std::size_t row = 0; row < 600; ++row) {
      const CycleReport r = m.Step(t.value().joints[row], {}, t.value().time_s[row]);
      for (const MonitorEvent& ev : r.events) {
        hash.Update(FormatEventRecord(m, r.cycle, ev));
        hash.Update("\n");
      }
      out.counters.Add(r.counters);
    }
    out.hash = hash.value();
    return out;
  };
  const Run on = run(Optimizations{});
  const Run off = run(Optimizations{false, false, false, false, false});
  CHECK(on.hash == off.hash);  // the same events, bit for bit
  // Each optimization leaves its trace in the counters when on, none when off.
  CHECK(on.counters.unchanged > 0);   // carry_unchanged: task 3 holds arms still
  CHECK(off.counters.unchanged == 0);
  CHECK(on.counters.bbox_rejections > 0);  // bbox_prefilter
  CHECK(off.counters.bbox_rejections == 0);
  CHECK(off.counters.prim_prim_tests > on.counters.prim_prim_tests);  // redundant-test elimination, carrying
  CHECK(off.counters.neighbours > on.counters.neighbours);            // direction filter, inside-node check
}

TEST_CASE("a scene file's attachments: checked when read, and the object follows its link from the start",
          "[monitor][scene]") {
  // Found by coverage: no test read "attachments" from a file.
  const std::string with = Mutated(R"("objects": [)",
                                   R"("attachments": [{"object": "crate", "robot": "arm", "link": "l2"}],
  "objects": [)");
  Scene s = Parse(with);
  REQUIRE(s.attachments.size() == 1);
  CHECK(s.attachments[0].object == "crate");
  // An object attached in the file is movable though the file does not say
  // so (found by the mutation run on ae5dfe7: no attached object lacked
  // "movable": true, so dropping the rule survived).
  {
    std::string unsaid = with;
    const std::string flag = R"("name": "crate", "movable": true, )";
    const auto at = unsaid.find(flag);
    REQUIRE(at != std::string::npos);
    unsaid.replace(at, flag.size(), R"("name": "crate", )");
    const Scene u = Parse(unsaid);
    const auto crate_it = std::find_if(u.objects.begin(), u.objects.end(), [](const SceneObject& o) { return o.name == "crate"; });
    REQUIRE(crate_it != u.objects.end());
    CHECK(crate_it->movable);
    const Scene plain = Parse(Mutated(flag, R"("name": "crate", )"));
    const auto still = std::find_if(plain.objects.begin(), plain.objects.end(), [](const SceneObject& o) { return o.name == "crate"; });
    REQUIRE(still != plain.objects.end());
    CHECK_FALSE(still->movable);  // not attached, not said: static
  }
  auto m = Monitor::Create(s).value();
  const int crate = static_cast<int>(std::find(m.PrimitiveNames().begin(), m.PrimitiveNames().end(), "crate") -
                                     m.PrimitiveNames().begin());
  std::vector<double> q{0.0, 0.0};
  (void)m.Step(q);
  const Vec3 c0 = m.ShapeOf(crate).a;
  CHECK((c0 - Vec3(1.5, 1.0, 0.5)).norm() < 1e-12);  // where the file put it
  for (int k = 1; k <= 20; ++k) {
    q[0] = 0.005 * k;
    (void)m.Step(q);
  }
  CHECK((m.ShapeOf(crate).a - m.LinkPose(0, 2) * Vec3(0, -0.5, 0)).norm() < 1e-12);  // it rode along with l2
  // Each bad attachment is a located error naming the field.
  const auto bad = [&](const std::string& attachments) {
    return SceneError(Mutated(R"("objects": [)", "\"attachments\": " + attachments + ",\n  \"objects\": ["));
  };
  CHECK_THAT(bad(R"({"object": "crate"})"), Catch::Contains("attachments") && Catch::Contains("expected an array"));
  CHECK_THAT(bad(R"([{"object": "nothing", "robot": "arm", "link": "l2"}])"),
             Catch::Contains("attachments[0].object") && Catch::Contains("no object named \"nothing\""));
  CHECK_THAT(bad(R"([{"object": "crate", "robot": "nobody", "link": "l2"}])"),
             Catch::Contains("attachments[0].robot") && Catch::Contains("no robot named \"nobody\""));
  CHECK_THAT(bad(R"([{"object": "crate", "robot": "arm", "link": "l9"}])"),
             Catch::Contains("attachments[0].link") && Catch::Contains("has no link named \"l9\""));
  CHECK_THAT(bad(R"([{"object": "crate", "robot": "arm", "link": "l2", "extra": 1}])"),
             Catch::Contains("attachments[0]") && Catch::Contains("unknown key \"extra\""));
}

TEST_CASE("an object attached twice is refused, naming both attachments, by the reader and by the kernel", "[monitor][scene]") {
  // Before, the second attachment silently won.
  const std::string twice = Mutated(R"("objects": [)", R"("attachments": [{"object": "crate", "robot": "arm", "link": "l1"},
                  {"object": "crate", "robot": "arm", "link": "l2"}],
  "objects": [)");
  const std::string e = SceneError(twice);
  CHECK_THAT(e, Catch::Contains("attachments[1].object") && Catch::Contains("object \"crate\" is attached twice") &&
                    Catch::Contains("attachments[0] attaches it to \"arm/l1\"") &&
                    Catch::Contains("this entry to \"arm/l2\""));
  // A scene made in C++ is refused by Monitor::Create the same way.
  Scene s = Parse(Mutated(R"("objects": [)", R"("attachments": [{"object": "crate", "robot": "arm", "link": "l1"}],
  "objects": [)"));
  REQUIRE(Monitor::Create(s).ok());
  s.attachments.push_back({"crate", "arm", "l2"});
  auto m = Monitor::Create(s);
  REQUIRE_FALSE(m.ok());
  CHECK_THAT(m.error().message, Catch::Contains("object \"crate\" is attached twice, to \"arm/l1\" and to \"arm/l2\""));
}

TEST_CASE("the speed bound counts an attached object, and only an attachment that names its robot, object and link",
          "[monitor][safety]") {
  // Found by MC/DC: no test gave DeriveSafetyBudget an attachment it skips.
  // The scene reader refuses an attachment that names nothing; a Scene built
  // in code can hold one, and it must add nothing (Monitor::Create refuses it).
  const Scene plain = Parse(kTwoLink);
  // The crate beyond l2's tip (the arm points along +y), carried by l2.
  std::string text = Mutated(R"("objects": [)", R"("attachments": [{"object": "crate", "robot": "arm", "link": "l2"}],
  "objects": [)");
  text.replace(text.find("[1.5, 1.0, 0.5]"), 15, "[1.0, 2.5, 0.5]");
  const Scene with = Parse(text);
  const double v0 = DeriveSafetyBudget(plain).value().robots[0].derived_speed_mps;
  const double v1 = DeriveSafetyBudget(with).value().robots[0].derived_speed_mps;
  CHECK(v1 > v0);  // the crate reaches farther from j1's axis than the links
  // Exactly: the crate's extent is taken in l2's frame at the zero
  // configuration, where its world pose is given (found by mutation: the
  // zero configuration replaced by q = 1 rad went unseen).
  {
    const RobotSpec& arm = with.robots[0];
    std::vector<Pose> X(arm.links.size());
    const std::vector<double> zero(arm.joints.size(), 0.0);
    Forward(arm, zero, X);
    const auto crate = std::find_if(with.objects.begin(), with.objects.end(), [](const SceneObject& o) { return o.name == "crate"; });
    REQUIRE(crate != with.objects.end());
    const std::pair<int, Primitive> held{2, Transformed(crate->shape_O, X[2].inverse() * crate->X_WO)};
    CHECK(v1 == DerivedSpeedBound(arm, std::span(&held, 1)));
    std::vector<Pose> X1(arm.links.size());
    const std::vector<double> one(arm.joints.size(), 1.0);
    Forward(arm, one, X1);
    const std::pair<int, Primitive> moved{2, Transformed(crate->shape_O, X1[2].inverse() * crate->X_WO)};
    CHECK(DerivedSpeedBound(arm, std::span(&moved, 1)) != v1);  // the check above can tell q = 0 from q = 1
  }
  for (const Attachment& bad : {Attachment{"nothing", "arm", "l2"}, Attachment{"crate", "arm", "l9"},
                                Attachment{"crate", "someone-else", "l2"}}) {
    Scene s = with;
    s.attachments = {bad};
    INFO(bad.object << " on " << bad.robot << "/" << bad.link);
    CHECK(DeriveSafetyBudget(s).value().robots[0].derived_speed_mps == v0);
  }
  // A robot without links is refused like any link/joint mismatch.
  Scene none = plain;
  none.robots[0].links.clear();
  none.robots[0].joints.clear();
  CHECK_THAT(DeriveSafetyBudget(none).error().message, Catch::Contains("has 0 links and 0 joints"));
}

TEST_CASE("the canonical record names every event kind with its subject, detail and values", "[monitor][report]") {
  // Found by coverage: the golden hash covers collisions only.
  Scene s = Parse(kTwoLink);
  auto m = Monitor::Create(s).value();
  std::vector<double> q{0.0, 0.0};
  (void)m.Step(q);
  // A joint beyond its limit: an input fault.
  const CycleReport fault = m.Step(std::vector<double>{5.0, 0.0});
  REQUIRE(fault.Any(MonitorEventKind::kInputFault));
  for (const MonitorEvent& e : fault.events) {
    const std::string rec = FormatEventRecord(m, fault.cycle, e);
    const std::string text = FormatEventText(m, fault.cycle, e);
    const std::string json = FormatEventJson(m, fault.cycle, e);
    INFO(rec << "\n" << text << "\n" << json);
    CHECK_THAT(rec, Catch::StartsWith("cycle " + std::to_string(fault.cycle) + "  " + ToString(e.kind) + "  "));
    if (e.kind == MonitorEventKind::kInputFault) {
      CHECK_THAT(rec, Catch::Contains(e.detail) && Catch::Contains("("));
      CHECK_THAT(json, Catch::Contains("\"detail\":") && Catch::Contains("\"value\":") && Catch::Contains("\"bound\":"));
    }
  }
  // Too fast: a speed-bound event (0.5 rad in one 10 ms cycle, limit 1 rad/s).
  (void)m.Step(q);
  const CycleReport fast = m.Step(std::vector<double>{0.5, 0.0});
  bool speed = false;
  for (const MonitorEvent& e : fast.events) {
    if (e.kind != MonitorEventKind::kSpeedBound) continue;
    speed = true;
    const std::string rec = FormatEventRecord(m, fast.cycle, e);
    INFO(rec);
    CHECK_THAT(rec, Catch::Contains(" > ") && Catch::Contains(e.detail));
    CHECK_THAT(FormatEventText(m, fast.cycle, e), Catch::Contains("> bound"));
  }
  CHECK(speed);
  // Outside the workspace and over the index's budget: the subject and the
  // detail, nothing more. Found by the full mutation run of the file formats
  // (no test wrote the record of either).
  for (const MonitorEventKind kind : {MonitorEventKind::kOutsideWorkspace, MonitorEventKind::kIndexBudget}) {
    MonitorEvent e;
    e.kind = kind;
    e.a = 0;
    e.detail = "the detail";
    CHECK(FormatEventRecord(m, 9, e) ==
          "cycle 9  " + std::string(ToString(kind)) + "  " + m.PrimitiveName(0) + "  the detail");
  }
  // A cycle over its deadline: no subject, the detail, the time and the budget.
  MonitorEvent late;
  late.kind = MonitorEventKind::kDeadline;
  late.detail = "over the budget";
  late.value = 0.0012;
  late.bound = 0.001;
  CHECK(FormatEventRecord(m, 9, late) == "cycle 9  " + std::string(ToString(late.kind)) + "  -  over the budget: 0.0012 > 0.001");
  // Any number is written whole (a 64-byte buffer cut "%.6f" of 1e70 short).
  MonitorEvent far;
  far.kind = MonitorEventKind::kImminentCollision;
  far.a = 0;
  far.b = 1;
  far.distance_m = 1e70;
  char whole[400];
  std::snprintf(whole, sizeof whole, "%.6f", 1e70);
  CHECK_THAT(FormatEventRecord(m, 9, far), Catch::Contains(std::string("distance ") + whole + " m"));
}

TEST_CASE("every event kind and strategy has its documented name, unknown strategies are refused", "[monitor][names]") {
  // Found by coverage. The names are the "kind" field of the JSON output
  // (docs/formats.md): changing one breaks every reader of it.
  CHECK(std::string(ToString(MonitorEventKind::kImminentCollision)) == "imminent-collision");
  CHECK(std::string(ToString(MonitorEventKind::kSpeedBound)) == "speed-bound");
  CHECK(std::string(ToString(MonitorEventKind::kInputFault)) == "input-fault");
  CHECK(std::string(ToString(MonitorEventKind::kOutsideWorkspace)) == "outside-workspace");
  CHECK(std::string(ToString(MonitorEventKind::kIndexBudget)) == "index-budget");
  CHECK(std::string(ToString(MonitorEventKind::kDeadline)) == "deadline");
  CHECK(std::string(ToString(EventKind::kSpeedBound)) == "speed-bound");
  CHECK(std::string(ToString(EventKind::kOutsideWorkspace)) == "outside-workspace");
  CHECK(std::string(ToString(EventKind::kBadInput)) == "bad-input");
  CHECK(std::string(ToString(EventKind::kBudget)) == "budget");
  for (Strategy s : kAllStrategies) CHECK(ParseStrategy(ToString(s)).value() == s);
  const auto bad = ParseStrategy("kdtree");
  REQUIRE_FALSE(bad.ok());
  CHECK_THAT(bad.error().message, Catch::Contains("unknown index strategy 'kdtree'") &&
                                      Catch::Contains("octree, rebuild, reinsert, naive, grid"));
}

TEST_CASE("a time stamp that is not finite is an input fault, the cycle still runs", "[monitor][faults]") {
  // Found by coverage: M3's tests gave bad time steps, never an infinite
  // stamp (NaN means "no stamp": the nominal cycle is used).
  Scene s = Parse(kTwoLink);
  auto m = Monitor::Create(s).value();
  const std::vector<double> q{0.0, 0.0};
  (void)m.Step(q, {}, 0.0);
  const CycleReport r = m.Step(q, {}, std::numeric_limits<double>::infinity());
  bool named = false;
  for (const MonitorEvent& e : r.events)
    named = named || (e.kind == MonitorEventKind::kInputFault && std::string(e.detail) == "time stamp is not finite");
  CHECK(named);
  const CycleReport next = m.Step(q, {}, 0.01);
  CHECK_FALSE(next.Any(MonitorEventKind::kInputFault));
}

TEST_CASE("a value without a unit is printed bare, attaching an unknown object is refused", "[monitor][report]") {
  // Found by mutation analysis: no test printed a unitless value (a count),
  // and no test attached an object that does not exist.
  Scene s = Parse(kTwoLink);
  auto m = Monitor::Create(s).value();
  MonitorEvent e;
  e.kind = MonitorEventKind::kInputFault;
  e.detail = "a count";
  e.value = 3;
  e.unit = "";
  CHECK_THAT(FormatEventText(m, 7, e), Catch::EndsWith("a count (3)"));
  e.unit = nullptr;  // no unit at all
  CHECK_THAT(FormatEventText(m, 7, e), Catch::EndsWith("a count (3)"));
  e.unit = "s";
  CHECK_THAT(FormatEventText(m, 7, e), Catch::EndsWith("a count (3 s)"));
  const auto r = m.Attach("nothing", "arm", "l2");
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message == "no object named \"nothing\"");
  CHECK_THAT(m.Detach("nothing").error().message, Catch::Contains("no object named \"nothing\""));
}

TEST_CASE("an object pose is refused for each reason on its own: unknown index, fixed object, not rigid",
          "[monitor][faults]") {
  // Found by MC/DC: the four conditions of the pose check were only ever
  // false together.
  Scene s = Parse(kTwoLink);
  auto m = Monitor::Create(s).value();
  const std::vector<double> q{0.0, 0.0};
  (void)m.Step(q);
  // kTwoLink's objects: 0 the movable crate, 1 the fixed wall.
  Pose moved = Pose::Identity();
  moved.translation() = Vec3(1.5, 1.0, 0.52);
  const auto faults = [&](const ObjectPose& p) {
    const CycleReport r = m.Step(q, {&p, 1});
    int n = 0;
    for (const MonitorEvent& e : r.events)
      n += e.kind == MonitorEventKind::kInputFault &&
           std::string(e.detail) == "object pose for an unknown or fixed object, or not a rigid motion (finite, rotation orthonormal to 1e-9)";
    return n;
  };
  CHECK(faults(ObjectPose{0, moved}) == 0);  // the crate, a finite pose: accepted
  CHECK(faults(ObjectPose{-1, moved}) == 1);
  CHECK(faults(ObjectPose{2, moved}) == 1);  // one past the last object
  CHECK(faults(ObjectPose{1, moved}) == 1);  // the wall is fixed
  Pose bad = moved;
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  CHECK(faults(ObjectPose{0, bad}) == 1);
  // Not a rigid motion: a scale, a shear, a reflection, a NaN in the
  // rotation, each refused; a rotation 1e-10 off orthonormal is accepted.
  // Before, a sphere's or capsule's scaled pose was taken with its scale.
  const auto linear = [&](const Mat3& L) {
    Pose X = moved;
    X.linear() = L;
    return X;
  };
  CHECK(faults(ObjectPose{0, linear(2.0 * Mat3::Identity())}) == 1);
  CHECK(faults(ObjectPose{0, linear(Vec3(1.0, 1.0, 1.0 + 2e-9).asDiagonal())}) == 1);
  CHECK(faults(ObjectPose{0, linear(Vec3(1.0, 1.0, 1.0 + 1e-10).asDiagonal())}) == 0);
  Mat3 shear = Mat3::Identity();
  shear(0, 1) = 0.5;
  CHECK(faults(ObjectPose{0, linear(shear)}) == 1);
  CHECK(faults(ObjectPose{0, linear(Vec3(1.0, 1.0, -1.0).asDiagonal())}) == 1);
  Mat3 nan_r = Mat3::Identity();
  nan_r(2, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK(faults(ObjectPose{0, linear(nan_r)}) == 1);
  CHECK(faults(ObjectPose{0, linear(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix())}) == 0);
}

TEST_CASE("a pose that is not a rigid motion is refused at Create: base, joint origin, object", "[monitor][scene]") {
  // A scaled pose used to be accepted for a sphere or a capsule (its scale
  // taken into the capsule's length, its radius kept); only a box was
  // refused, and then only by the index as "malformed primitive".
  const Scene good = Parse(kTwoLink);
  REQUIRE(Monitor::Create(good).ok());
  REQUIRE(!good.robots.empty());
  REQUIRE(!good.robots[0].joints.empty());
  REQUIRE(!good.objects.empty());
  const auto refused = [](const Scene& s) {
    const auto m = Monitor::Create(s);
    return m.ok() ? std::string("accepted") : m.error().message;
  };
  Mat3 scale = Mat3::Identity();
  scale(1, 1) = 1.5;
  {
    Scene s = good;
    s.robots[0].X_WB.linear() = scale;
    CHECK_THAT(refused(s), Catch::Contains("robot \"" + s.robots[0].name + "\": base pose is not a rigid motion"));
    s.robots[0].X_WB = good.robots[0].X_WB;
    s.robots[0].X_WB.translation().y() = std::numeric_limits<double>::infinity();
    CHECK_THAT(refused(s), Catch::Contains("base pose is not a rigid motion"));
  }
  for (std::size_t j = 0; j < good.robots[0].joints.size(); ++j) {
    Scene s = good;
    s.robots[0].joints[j].X_PJ.linear() = Vec3(1.0, -1.0, 1.0).asDiagonal();  // a reflection
    CHECK_THAT(refused(s), Catch::Contains("joint \"" + s.robots[0].joints[j].name + "\": origin is not a rigid motion") &&
                               Catch::Contains("orthonormal to 1e-9"));
  }
  for (std::size_t o = 0; o < good.objects.size(); ++o) {
    Scene s = good;
    s.objects[o].X_WO.linear() = scale;
    CHECK_THAT(refused(s), Catch::Contains("object \"" + s.objects[o].name + "\": pose is not a rigid motion"));
    s.objects[o].X_WO = good.objects[o].X_WO;
    s.objects[o].X_WO.linear() = s.objects[o].X_WO.linear() * Eigen::AngleAxisd(0.3, Vec3::UnitX()).toRotationMatrix();
    CHECK(refused(s) == "accepted");  // a rotation is a rigid motion
  }
}

TEST_CASE("a scene's links and compatible pairs: each malformed form is refused", "[monitor][scene]") {
  // Found by MC/DC: "not an array" and "empty" were only ever false together.
  const auto links = [](const std::string& value) {
    std::string t = kTwoLink;
    const auto from = t.find("\"links\": [");
    const auto to = t.find("\"joints\":");
    REQUIRE((from != std::string::npos && to != std::string::npos));
    return SceneError(t.replace(from, to - from, "\"links\": " + value + ",\n    "));
  };
  CHECK_THAT(links("[]"), Catch::Contains("robots[0].links") && Catch::Contains("expected a non-empty array of links"));
  CHECK_THAT(links(R"({"name": "base"})"),
             Catch::Contains("robots[0].links") && Catch::Contains("expected a non-empty array of links"));
  const auto compat = [&](const std::string& pairs) {
    return SceneError(Mutated(R"("objects": [)", "\"compatible\": " + pairs + ",\n  \"objects\": ["));
  };
  CHECK_THAT(compat(R"([["crate"]])"), Catch::Contains("compatible[0]") && Catch::Contains("expected a pair [name, name]"));
  CHECK_THAT(compat(R"(["crate"])"), Catch::Contains("compatible[0]") && Catch::Contains("expected a pair [name, name]"));
  CHECK_THAT(compat(R"([["crate", "wall", "arm/l1"]])"), Catch::Contains("expected a pair [name, name]"));
}

TEST_CASE("a primitive is well formed only if every field is: each defect alone", "[geometry][factories]") {
  // Found by MC/DC: IsWellFormed (which Index::Step applies to every moved
  // shape) was only shown false for a NaN centre.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Primitive s = Primitive::Sphere(Vec3(1, 2, 3), 0.5).value();
  const Primitive c = Primitive::Capsule(Vec3(0, 0, 0), Vec3(1, 0, 0), 0.1).value();
  const Primitive b = Primitive::Box(Vec3(1, 1, 1), Mat3::Identity(), Vec3(0.1, 0.2, 0.3)).value();
  CHECK(s.IsWellFormed());
  CHECK(c.IsWellFormed());
  CHECK(b.IsWellFormed());
  const auto broken = [](Primitive p, auto&& f) {
    f(p);
    return p.IsWellFormed();
  };
  CHECK_FALSE(broken(c, [&](Primitive& p) { p.a.x() = nan; }));
  CHECK_FALSE(broken(c, [&](Primitive& p) { p.b.y() = nan; }));
  CHECK_FALSE(broken(c, [&](Primitive& p) { p.radius = nan; }));
  CHECK_FALSE(broken(c, [&](Primitive& p) { p.radius = -1e-9; }));
  CHECK(broken(c, [&](Primitive& p) { p.radius = 0.0; }));  // a bare segment
  CHECK_FALSE(broken(s, [&](Primitive& p) { p.b = p.a + Vec3(1e-9, 0, 0); }));  // a point with two ends
  CHECK_FALSE(broken(b, [&](Primitive& p) { p.b = p.a + Vec3(0, 1e-9, 0); }));
  CHECK_FALSE(broken(b, [&](Primitive& p) { p.half.z() = nan; }));
  CHECK_FALSE(broken(b, [&](Primitive& p) { p.half.y() = -1e-9; }));
  CHECK(broken(b, [&](Primitive& p) { p.half.y() = 0.0; }));  // a flat box is a rectangle
  CHECK_FALSE(broken(b, [&](Primitive& p) { p.R(0, 0) = 2.0; }));  // not a rotation
}

TEST_CASE("K1 K2 on a tree: two fingers on one hand, read from a scene file", "[monitor][kinematics][tree]") {
  // joints[2] moves "f2" relative to "hand" (links[1]), not to "f1": a tree.
  const std::string text = R"({
    "workspace": {"origin_m": [-4, -4, -4], "edge_m": 8}, "timing": {"cycle_s": 0.01},
    "robots": [{"name": "g",
      "links": [{"name": "base"},
                {"name": "hand", "primitives": [{"type": "box", "half_extents_m": [0.05, 0.1, 0.02]}]},
                {"name": "f1", "primitives": [{"type": "capsule", "a_m": [0, 0, 0], "b_m": [0, 0, 0.1], "radius_m": 0.01}]},
                {"name": "f2", "primitives": [{"type": "capsule", "a_m": [0, 0, 0], "b_m": [0, 0, 0.1], "radius_m": 0.01}]}],
      "joints": [{"name": "spin", "type": "continuous", "parent": "base", "child": "hand", "origin": {"xyz_m": [0, 0, 1]},
                  "axis": [0, 0, 1], "velocity": 1},
                 {"name": "s1", "type": "prismatic", "parent": "hand", "child": "f1", "origin": {"xyz_m": [0, 0.05, 0.02]},
                  "axis": [0, 1, 0], "lower": 0, "upper": 0.04, "velocity": 0.1},
                 {"name": "s2", "type": "prismatic", "parent": "hand", "child": "f2", "origin": {"xyz_m": [0, -0.05, 0.02]},
                  "axis": [0, -1, 0], "lower": 0, "upper": 0.04, "velocity": 0.1}]}]
  })";
  const Scene s = Parse(text);
  const RobotSpec& g = s.robots[0];
  REQUIRE(g.joints[2].parent_link == 1);
  CHECK(g.joints[1].parent_link == -1);  // a chain step is stored as -1
  CHECK(std::isinf(g.joints[0].lower));
  std::vector<Pose> X(4);
  const double q[3] = {M_PI / 2, 0.01, 0.02};
  Forward(g, q, X);
  // The hand turned 90 deg about z: its +y is world -x.
  CheckPose(X[2], Vec3(-0.06, 0, 1.02), Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix());
  CheckPose(X[3], Vec3(0.07, 0, 1.02), Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix());
  // The speed bound: the largest sum over one link's ancestors, not the sum
  // over every joint (the two fingers never add up).
  const std::vector<double> R = JointReach(g);
  CHECK(DerivedSpeedBound(g) == Approx(1.0 * R[0] + 0.1));
  // ... and it holds under finite differences, spin and both slides at their limits.
  std::vector<Pose> X1(4);
  double worst = 0;
  std::mt19937_64 rng(5);
  for (int t = 0; t < 500; ++t) {
    double q0[3], q1[3];
    q0[0] = std::uniform_real_distribution<double>(-10, 10)(rng);
    q0[1] = std::uniform_real_distribution<double>(0, 0.04)(rng);
    q0[2] = std::uniform_real_distribution<double>(0, 0.04)(rng);
    const double h = 1e-7;
    q1[0] = q0[0] + h * (rng() % 2 ? 1 : -1);
    q1[1] = q0[1] + h * 0.1;
    q1[2] = q0[2] + h * 0.1;
    Forward(g, q0, X);
    Forward(g, q1, X1);
    for (std::size_t l = 1; l < 4; ++l)
      for (const auto& lp : g.links[l].primitives)
        for (const Vec3& p : {lp.shape_L.a, lp.shape_L.b, Vec3(lp.shape_L.a + lp.shape_L.half)})
          worst = std::max(worst, (X1[l] * p - X[l] * p).norm() / h / DerivedSpeedBound(g));
  }
  CHECK(worst <= 1.0 + 1e-6);
  CHECK(worst > 0.3);  // not vacuous
  // Compatibility follows the tree: each finger with the hand, not with the other finger.
  auto m = Monitor::Create(s);
  REQUIRE(m);
  const Index& ix = m.value().index();
  CHECK(ix.IsCompatible(0, 1));
  CHECK(ix.IsCompatible(0, 2));
  CHECK_FALSE(ix.IsCompatible(1, 2));
  // A parent after its child is refused.
  RobotSpec bad = g;
  bad.joints[0].parent_link = 2;
  Scene sb = s;
  sb.robots[0] = bad;
  auto b = DeriveSafetyBudget(sb);
  REQUIRE_FALSE(b);
  CHECK(b.error().message.find("topological order") != std::string::npos);
  // A robot whose links and joints do not pair up is refused as well.
  Scene sc = s;
  sc.robots[0].joints.pop_back();
  auto bc = DeriveSafetyBudget(sc);
  REQUIRE_FALSE(bc);
  CHECK(bc.error().message.find("4 links and 2 joints") != std::string::npos);
  // A joint naming a later link as its parent: a located error.
  std::string later = text;
  const std::string from = "\"parent\": \"hand\", \"child\": \"f1\"";
  later.replace(later.find(from), from.size(), "\"parent\": \"f2\", \"child\": \"f1\"");
  auto e = ParseScene(later, "tree.json");
  REQUIRE_FALSE(e);
  INFO(e.error().message);
  CHECK(e.error().message.find("robots[0].joints[1].parent") != std::string::npos);
}

TEST_CASE("K1: an axis a hair off a coordinate axis turns about itself, not about the coordinate axis", "[monitor][kinematics]") {
  // Forward takes a two-column shortcut only for an axis exactly equal to
  // +x, +y or +z; every other unit axis (here unit to the last bit, but
  // 1e-9 off, or a coordinate axis reversed) takes the general rotation.
  // Each must agree with Eigen's angle-axis rotation about the axis as read.
  const std::vector<std::string> axes = {"[1, 1e-9, 0]", "[1, 0, 1e-9]", "[1e-9, 1, 0]", "[0, 1, 1e-9]",
                                         "[0, 1e-9, 1]", "[0, 0, -1]", "[1, 0, 0]", "[0, 0, 1]"};
  for (const std::string& axis : axes) {
    const std::string text = R"({
      "workspace": {"origin_m": [-4, -4, -4], "edge_m": 8}, "timing": {"cycle_s": 0.01},
      "robots": [{"name": "r",
        "links": [{"name": "base"},
                  {"name": "arm", "primitives": [{"type": "capsule", "a_m": [0, 0, 0], "b_m": [0.5, 0.2, 0.1], "radius_m": 0.02}]}],
        "joints": [{"name": "j", "type": "continuous", "parent": "base", "child": "arm", "origin": {"xyz_m": [0.1, 0.2, 0.3]},
                    "axis": )" + axis + R"(, "velocity": 1}]}]
    })";
    INFO("axis " << axis);
    const Scene s = Parse(text);
    const RobotSpec& r = s.robots[0];
    const Vec3 a = r.joints[0].axis_J;
    REQUIRE(a.norm() == 1.0);
    std::vector<Pose> X(2);
    for (const double q : {0.7, -2.1}) {
      const double qs[1] = {q};
      Forward(r, qs, X);
      CheckPose(X[1], Vec3(0.1, 0.2, 0.3), Eigen::AngleAxisd(q, a).toRotationMatrix());
    }
  }
}

TEST_CASE("K3: an attachment naming no link of the robot adds nothing to its reach", "[monitor][kinematics]") {
  const Scene s = Parse(R"({
    "workspace": {"origin_m": [-4, -4, -4], "edge_m": 8}, "timing": {"cycle_s": 0.01},
    "robots": [{"name": "r",
      "links": [{"name": "base"},
                {"name": "arm", "primitives": [{"type": "capsule", "a_m": [0, 0, 0], "b_m": [0.5, 0, 0], "radius_m": 0.02}]}],
      "joints": [{"name": "j", "type": "continuous", "parent": "base", "child": "arm", "axis": [0, 0, 1], "velocity": 1}]}]
  })");
  const RobotSpec& r = s.robots[0];
  const Primitive big = Primitive::Sphere(Vec3(3, 0, 0), 0.5).value();
  const std::vector<double> plain = JointReach(r);
  // Link -1 and one past the last link: ignored, never read out of range.
  const std::pair<int, Primitive> stray[2] = {{-1, big}, {2, big}};
  CHECK(JointReach(r, stray) == plain);
  // The same object on the arm's link does count.
  const std::pair<int, Primitive> held[1] = {{1, big}};
  CHECK(JointReach(r, held)[0] > plain[0] + 2.0);
}

// The kernel's public structs start from the values their headers document:
// a user who writes IndexConfig{} or Timing{} gets exactly these, so a
// change is a change of the API and must be made here too. (Found by the
// full mutation run: each default could be changed and no test noticed.)
TEST_CASE("API defaults: every public kernel struct starts from its documented values", "[monitor][api]") {
  using namespace octoguard;
  const Primitive p;
  CHECK(p.kind == CoreKind::kPoint);
  CHECK(p.a == Vec3::Zero());
  CHECK(p.b == Vec3::Zero());
  CHECK(p.half == Vec3::Zero());
  CHECK(p.radius == 0.0);
  const Aabb box;
  CHECK(box.lo == Vec3::Zero());
  CHECK(box.hi == Vec3::Zero());
  const Cell cell;
  CHECK(cell.lo == Vec3::Zero());
  CHECK(cell.edge == 1.0);
  CHECK(cell.hi() == Vec3::Ones());
  const DistanceResult d;
  CHECK(d.distance == 0.0);
  CHECK(d.lower == 0.0);
  CHECK(d.upper == 0.0);
  const Proximity prox;
  CHECK_FALSE(prox.may_be_within);
  CHECK(prox.distance_m == 0.0);

  const IndexConfig c;
  CHECK(c.strategy == Strategy::kOctree);
  CHECK(c.origin_m == Vec3::Constant(-4.0));
  CHECK(c.root_edge_m == 8.0);
  CHECK(c.min_edge_m == 1.0 / 32.0);
  CHECK(c.split_threshold == 10);
  CHECK(c.grid_cells == 16);
  CHECK(c.buffer_m == 0.0);
  CHECK(c.speed_guard);
  CHECK(c.budget_fallback);
  CHECK_FALSE(c.planted_skip_diagonal_neighbours);
  CHECK(c.reserve_primitives == 256);
  CHECK(c.reserve_nodes == 4096);
  CHECK(c.reserve_entries == 16384);
  CHECK(c.reserve_pairs == 4096);
  CHECK(c.node_budget == 0);
  CHECK(c.entry_budget == 0);
  const Optimizations o;
  CHECK(o.redundant_test_elimination);
  CHECK(o.direction_filter);
  CHECK(o.inside_node_check);
  CHECK(o.bbox_prefilter);
  CHECK(o.carry_unchanged);
  CHECK(o.split_must_pay);
  CHECK(o.moving_membership_weight == 20);
  const Counters k;
  for (const std::uint64_t v : {k.prim_node_tests, k.prim_prim_tests, k.bbox_rejections, k.neighbours, k.splits, k.merges,
                                k.reinsertions, k.unchanged, k.capacity_growths, k.budget_refusals, k.fallback_prims})
    CHECK(v == 0u);
  const PairHit hit;
  CHECK(hit.a == -1);
  CHECK(hit.b == -1);
  CHECK(hit.distance_m == 0.0);
  const IndexEvent ie;
  CHECK(ie.kind == EventKind::kBadInput);
  CHECK(ie.id == -1);
  CHECK(ie.value_m == 0.0);
  CHECK(ie.bound_m == 0.0);
  const Move mv;
  CHECK(mv.id == -1);

  const MonitorEvent e;
  CHECK(e.kind == MonitorEventKind::kInputFault);
  CHECK(e.a == -1);
  CHECK(e.b == -1);
  CHECK(e.joint == -1);
  CHECK(e.distance_m == 0.0);
  CHECK(e.clearance_m == 0.0);
  CHECK(e.value == 0.0);
  CHECK(e.bound == 0.0);
  CHECK(std::string(e.detail).empty());
  CHECK(std::string(e.unit).empty());
  const CycleReport r;
  CHECK(r.cycle == 0u);
  CHECK(r.events.empty());
  const ObjectPose op;
  CHECK(op.object == -1);
  CHECK(op.X_WO.matrix() == Pose::Identity().matrix());
  const MonitorOptions mo;
  CHECK(mo.strategy == Strategy::kOctree);
  CHECK(mo.grid_cells == 16);
  CHECK_FALSE(mo.planted_skip_diagonal_neighbours);

  const Timing t;
  CHECK(t.cycle_s == 0.03);
  CHECK(t.latency_s == 0.0);
  CHECK(t.stop_issue_s == 0.0);
  CHECK(t.braking_s == 0.0);
  CHECK(t.position_uncertainty_m == 0.0);
  CHECK(t.time_tolerance == 0.5);
  const SceneObject so;
  CHECK_FALSE(so.movable);
  CHECK(so.max_speed_mps == 0.0);
  const Scene s;
  CHECK(s.origin_m == Vec3::Constant(-4.0));
  CHECK(s.edge_m == 8.0);
  CHECK(s.split_threshold == 10);
  CHECK_FALSE(s.min_edge_m.has_value());
  CHECK_FALSE(s.buffer_m.has_value());
  CHECK(s.node_budget == 0);
  CHECK(s.entry_budget == 0);
  const JointSpec j;
  CHECK(j.type == JointType::kRevolute);
  CHECK(j.axis_J == Vec3::UnitZ());
  CHECK(j.lower == -M_PI);
  CHECK(j.upper == M_PI);
  CHECK(j.velocity == 1.0);
  CHECK(j.parent_link == -1);
  const RobotSpec rs;
  CHECK(rs.max_speed_mps == 0.0);
  const SafetyBudget sb;
  CHECK(sb.robots.empty());
  for (const double v : {sb.derived_buffer_m, sb.buffer_m, sb.max_step_m, sb.speed_min_edge_m, sb.min_edge_m, sb.max_speed_mps})
    CHECK(v == 0.0);
  const SafetyBudget::PerRobot pr;
  for (const double v : {pr.speed_mps, pr.derived_speed_mps, pr.reaction_m, pr.stopping_m, pr.uncertainty_m, pr.buffer_m})
    CHECK(v == 0.0);
}

// The default resource budgets are the formula docs/formats.md states, at
// each of its boundaries (found by the full mutation run: `64 * n` made
// `64 / n`, and 64 made 65, went unseen, as every test scene is small enough
// for the floor of 4096).
TEST_CASE("default budgets: 64 and 256 per primitive, within [4096, 2^22] and [16384, 2^24]", "[monitor][limits]") {
  CHECK(DefaultNodeBudget(0) == 4096);
  CHECK(DefaultNodeBudget(64) == 4096);
  CHECK(DefaultNodeBudget(65) == 64 * 65);
  CHECK(DefaultNodeBudget(1000) == 64000);
  CHECK(DefaultNodeBudget(std::size_t{1} << 16) == 1 << 22);
  CHECK(DefaultNodeBudget((std::size_t{1} << 16) + 1) == 1 << 22);
  CHECK(DefaultEntryBudget(0) == 16384);
  CHECK(DefaultEntryBudget(64) == 16384);
  CHECK(DefaultEntryBudget(65) == 256 * 65);
  CHECK(DefaultEntryBudget(1000) == 256000);
  CHECK(DefaultEntryBudget(std::size_t{1} << 16) == 1 << 24);
  CHECK(DefaultEntryBudget(std::size_t{1} << 30) == 1 << 24);
}

namespace {
LinkPrimitive Ball(const std::string& name, const Vec3& c) { return LinkPrimitive{name, Primitive::Sphere(c, 0.01).value()}; }
SceneObject Object(const std::string& name, bool movable, const Vec3& c, double radius = 0.01) {
  SceneObject o;
  o.name = name;
  o.shape_O = Primitive::Sphere(Vec3::Zero(), radius).value();
  o.X_WO = Pose::Identity();
  o.X_WO.translation() = c;
  o.movable = movable;
  return o;
}
int IdOf(const Monitor& m, const std::string& name) {
  const auto& names = m.PrimitiveNames();
  return static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin());
}
bool Collides(const CycleReport& r, int a, int b) {
  for (const MonitorEvent& e : r.events)
    if (e.kind == MonitorEventKind::kImminentCollision && std::min(e.a, e.b) == std::min(a, b) && std::max(e.a, e.b) == std::max(a, b))
      return true;
  return false;
}
}  // namespace

// Attach finds a link by its name, the base link (index 0) too, and names a
// link the robot does not have (found by the full mutation run: the search
// could skip link 0, read past the last link, or take a missing link for
// link 0, unseen).
TEST_CASE("Attach: to the base link, and to a link the robot does not have", "[monitor]") {
  Scene s = Parse(kTwoLink);
  auto m = Monitor::Create(s).value();
  const int crate = IdOf(m, "crate");
  const auto missing = m.Attach("crate", "arm", "l3");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message == "robot \"arm\" has no link named \"l3\"");
  // On the base link the crate keeps its place however the joints turn.
  REQUIRE(m.Attach("crate", "arm", "base").ok());
  const Vec3 c0 = m.ShapeOf(crate).a;
  std::vector<double> q{0.0, 0.0};
  for (int k = 1; k <= 20; ++k) {
    q[0] = 0.005 * k;
    (void)m.Step(q);
  }
  CHECK((m.ShapeOf(crate).a - c0).norm() < 1e-12);
  // The same turn moves it on l1, the control that the turn is seen.
  REQUIRE(m.Attach("crate", "arm", "l1").ok());
  for (int k = 19; k >= 0; --k) {
    q[0] = 0.005 * k;
    (void)m.Step(q);
  }
  CHECK((m.ShapeOf(crate).a - c0).norm() > 0.05);
}


// The reservations follow the scene's counts (docs/formats.md, "Limits"):
// every possible pair, m (n - m) + m (m - 1) / 2 with m of the n primitives
// moving (movable objects and the primitives of every link but the base),
// within [1024, 2^20]; a slot per primitive and 8 more. Found by the full
// mutation run: a static object, the base link's primitives or link 1's
// could be miscounted unseen, as every test scene needed the floor of 1024.
TEST_CASE("reservations: every possible pair and every primitive of the scene, within their bounds", "[monitor][limits]") {
  Scene s = Parse(kTwoLink);  // l1, l2 one capsule each; the crate movable, the wall static
  CHECK(Monitor::Create(s).value().index().Config().reserve_pairs == 1024);  // 3 (1) + 3 = 6 pairs, the floor
  auto& links = s.robots[0].links;
  for (int i = 0; i < 3; ++i) links[0].primitives.push_back(Ball("base/" + std::to_string(i), Vec3(0.1 * i, 0, 0)));
  for (int i = 0; i < 9; ++i) links[1].primitives.push_back(Ball("l1/" + std::to_string(i), Vec3(0.1 * i, 0, 0)));
  for (int i = 0; i < 19; ++i) links[2].primitives.push_back(Ball("l2/" + std::to_string(i), Vec3(0.1 * i, 0, 0)));
  for (int i = 0; i < 20; ++i) s.objects.push_back(Object("static/" + std::to_string(i), false, Vec3(-2, 0.1 * i, 0)));
  for (int i = 0; i < 2; ++i) s.objects.push_back(Object("movable/" + std::to_string(i), true, Vec3(2, 0.1 * i, 0)));
  // n = 24 objects + 3 + 10 + 20 link primitives = 57; m = 3 movable + 30 = 33.
  const auto m = Monitor::Create(s);
  REQUIRE(m.ok());
  const IndexConfig& c = m.value().index().Config();
  CHECK(c.reserve_pairs == 33 * 24 + 33 * 32 / 2);  // 1320
  CHECK(c.reserve_primitives == 57 + 8);
  CHECK(c.node_budget == DefaultNodeBudget(57));
  CHECK(c.entry_budget == DefaultEntryBudget(57));
  // Over 2^20 possible pairs: the reservation stops there.
  for (int i = 0; i < 1500; ++i) links[2].primitives.push_back(Ball("l2/more/" + std::to_string(i), Vec3(0.001 * i, 0, 0)));
  const auto big = Monitor::Create(s);
  REQUIRE(big.ok());
  CHECK(big.value().index().Config().reserve_pairs == 1 << 20);  // 1533 (24) + 1533 (1532) / 2 = 1 211 070 possible
}

// The primitive limit counts every primitive, the base link's too: a scene
// of exactly kMaxScenePrimitives passes it, one more is refused. The scene's
// origin is off the edge's grid, so that the scene is refused after the
// limit, before an index is built (found by the full mutation run: the
// limit's `>` made `>=`, and the links' count dropped, went unseen).
TEST_CASE("the primitive limit: exactly 65536 pass it, one more on the base link is refused", "[monitor][limits]") {
  Scene s = Parse(kTwoLink);  // 2 link primitives and 2 objects
  s.origin_m = Vec3(-4.01, -4, -4);
  s.objects.resize(kMaxScenePrimitives - 2, s.objects[1]);
  const auto at = Monitor::Create(s);
  REQUIRE_FALSE(at.ok());
  CHECK_THAT(at.error().message, Catch::Contains("is not a multiple of the minimum node edge") && !Catch::Contains("more than"));
  s.robots[0].links[0].primitives.push_back(Ball("base/0", Vec3::Zero()));
  const auto over = Monitor::Create(s);
  REQUIRE_FALSE(over.ok());
  CHECK_THAT(over.error().message, Catch::Contains("the scene holds 65537 primitives, more than the 65536 a scene may hold"));
}

// Monitor::Create hands the scene and the options to the index, field by
// field, with the budgets of docs/formats.md ("Limits"): the scene's own
// where it sets one (1 too), else the default; on the grid the default
// entry budget grows by G^3 + n G^2, up to 2^24. Found by the full mutation
// run: the strategy, the grid size, the root edge and the reservation could
// each be left at the index's default, and the grid's terms changed, unseen.
TEST_CASE("Create hands the scene and the options to the index: every field, and each budget", "[monitor][limits]") {
  Scene s = Parse(kTwoLink);  // 4 primitives
  s.edge_m = 16;  // not the index's defaults (8 m at -4 m)
  s.origin_m = Vec3(-8, -8, -8);
  MonitorOptions grid;
  grid.strategy = Strategy::kGrid;
  grid.grid_cells = 12;
  const auto made = Monitor::Create(s, grid);
  REQUIRE(made.ok());
  const Monitor& m = made.value();
  const IndexConfig& c = m.index().Config();
  CHECK(c.strategy == Strategy::kGrid);
  CHECK(c.grid_cells == 12);
  CHECK(c.root_edge_m == 16.0);
  CHECK(c.origin_m == Vec3(-8, -8, -8));
  CHECK(c.min_edge_m == m.Budget().min_edge_m);
  CHECK(c.buffer_m == m.Budget().buffer_m);
  CHECK(c.split_threshold == s.split_threshold);
  CHECK(c.reserve_primitives == 4 + 8);
  CHECK(c.node_budget == DefaultNodeBudget(4));
  CHECK(c.reserve_nodes == c.node_budget);
  CHECK(c.entry_budget == DefaultEntryBudget(4) + 12 * 12 * 12 + 4 * 12 * 12);
  CHECK(c.reserve_entries == c.entry_budget);
  // The octree's entry budget is the default alone.
  CHECK(Monitor::Create(s).value().index().Config().entry_budget == DefaultEntryBudget(4));
  // The grid's terms stop at 2^24: 256^3 is 2^24 already.
  grid.grid_cells = 256;
  CHECK(Monitor::Create(s, grid).value().index().Config().entry_budget == 1 << 24);
  grid.grid_cells = 12;
  // Budgets the scene sets are used as they are, on the grid too.
  s.node_budget = 5000;
  s.entry_budget = 50000;
  const auto set = Monitor::Create(s, grid);
  REQUIRE(set.ok());
  CHECK(set.value().index().Config().node_budget == 5000);
  CHECK(set.value().index().Config().entry_budget == 50000);
  // Reserved whole (the index's own defaults, 4096 nodes and 16384
  // memberships, are the default budgets of a small scene: another value
  // tells them apart).
  CHECK(set.value().index().Config().reserve_nodes == 5000);
  CHECK(set.value().index().Config().reserve_entries == 50000);
  // A budget of 1 is the scene's as well: one membership cannot hold four
  // primitives, and the message names it.
  s.node_budget = 0;
  s.entry_budget = 1;
  const auto tiny = Monitor::Create(s);
  REQUIRE_FALSE(tiny.ok());
  CHECK_THAT(tiny.error().message, Catch::Contains("octree.entry_budget 1"));
  s.entry_budget = 0;
  s.node_budget = 1;
  // One node, the root, holds any scene: every split is refused (X7), and
  // the index stays complete.
  const auto one_node = Monitor::Create(s);
  INFO((one_node.ok() ? std::string() : one_node.error().message));
  REQUIRE(one_node.ok());
  CHECK(one_node.value().index().Config().node_budget == 1);
}


// Found by the full mutation run, each unseen before: the home pose's
// clamp into the joint limits dropped; the base link's primitives moving;
// an object's own speed bound ignored where it is at most 1 m/s; an
// attached object not made compatible with its link's primitives.
TEST_CASE("set-up: the home pose within the limits, a base link that stays, an object's own speed bound", "[monitor]") {
  SECTION("a joint whose limits exclude 0 starts at its lower limit") {
    const Scene s = Parse(Mutated("\"lower\": -3", "\"lower\": 0.5"));  // j1 in [0.5, 3]
    const auto m = Monitor::Create(s).value();
    std::vector<Pose> X(3);
    const double home[2] = {0.5, 0.0};
    Forward(s.robots[0], home, X);
    CheckPose(m.LinkPose(0, 1), X[1].translation(), X[1].linear());
    CheckPose(m.LinkPose(0, 2), X[2].translation(), X[2].linear());
  }
  SECTION("a primitive of the base link is static: no buffer, so a static object closer than the buffer is no collision") {
    Scene s = Parse(kTwoLink);
    s.robots[0].links[0].primitives.push_back({"arm/base/ball", Primitive::Sphere(Vec3::Zero(), 0.05).value()});
    const double buffer = Monitor::Create(s).value().Budget().buffer_m;
    REQUIRE(buffer > 0.01);
    // The base frame is at (1, 0, 0); a static ball half a buffer from it.
    s.objects.push_back(Object("near", false, Vec3(1.0, -(0.1 + 0.5 * buffer), 0.0), 0.05));
    auto m = Monitor::Create(s).value();
    const CycleReport r = m.Step(std::vector<double>{0.0, 0.0});
    CHECK_FALSE(Collides(r, IdOf(m, "arm/base/ball"), IdOf(m, "near")));
    // The control: the same ball on l1, which moves, is extended by the buffer.
    Scene moved = s;
    moved.robots[0].links[0].primitives.clear();
    moved.robots[0].links[1].primitives.push_back({"arm/l1/ball", Primitive::Sphere(Vec3::Zero(), 0.05).value()});
    moved.robots[0].joints[0].X_PJ = Pose::Identity();  // l1's frame on the base's
    auto mm = Monitor::Create(moved).value();
    REQUIRE((mm.ShapeOf(IdOf(mm, "arm/l1/ball")).a - Vec3(1, 0, 0)).norm() < 1e-12);
    CHECK(Collides(mm.Step(std::vector<double>{0.0, 0.0}), IdOf(mm, "arm/l1/ball"), IdOf(mm, "near")));
  }
  SECTION("the base link and its child are compatible: a base ball touching l1 is no collision") {
    Scene s = Parse(kTwoLink);
    // l1's capsule starts at j1's origin, 0.5 m above the base frame.
    s.robots[0].links[0].primitives.push_back({"arm/base/post", Primitive::Sphere(Vec3(0, 0, 0.5), 0.1).value()});
    auto m = Monitor::Create(s).value();
    const int post = IdOf(m, "arm/base/post"), l1 = 1;  // the base's primitives first
    REQUIRE_THAT(m.PrimitiveName(l1), Catch::Contains("l1"));
    REQUIRE((m.ShapeOf(post).a - m.ShapeOf(l1).a).norm() < 1e-12);  // they overlap
    CHECK_FALSE(Collides(m.Step(std::vector<double>{0.0, 0.0}), post, l1));
    // l2 is not the base's child: the same post at l2's start collides with it.
    s.robots[0].links[0].primitives.back().shape_L = Primitive::Sphere(Vec3(1, 0, 0.5), 0.1).value();
    auto far = Monitor::Create(s).value();
    REQUIRE_THAT(far.PrimitiveName(2), Catch::Contains("l2"));
    CHECK(Collides(far.Step(std::vector<double>{0.0, 0.0}), IdOf(far, "arm/base/post"), 2));
  }
  SECTION("an object's own speed bound of 0.5 m/s, below the robots' bound, is the one it is held to") {
    Scene s = Parse(kTwoLink);
    s.objects[0].max_speed_mps = 0.5;  // the crate
    auto m = Monitor::Create(s).value();
    REQUIRE(m.Budget().max_speed_mps > 0.8);
    const int crate = IdOf(m, "crate");
    std::vector<ObjectPose> poses{{0, s.objects[0].X_WO}};
    const std::vector<double> q{0.0, 0.0};
    (void)m.Step(q, poses, 0.0);
    poses[0].X_WO.translation() += Vec3(0.008, 0, 0);  // 0.8 m/s
    const CycleReport r = m.Step(q, poses, 0.01);
    bool seen = false;
    for (const MonitorEvent& e : r.events)
      if (e.kind == MonitorEventKind::kSpeedBound && e.a == crate) {
        seen = true;
        CHECK(e.value == Approx(0.8));
        CHECK(e.bound == 0.5);
      }
    CHECK(seen);
  }
}

TEST_CASE("Attach: a held object is compatible with its link's primitives, not with the next link's", "[monitor]") {
  Scene s = Parse(kTwoLink);
  // The crate in the middle of l2's capsule at the home pose.
  s.objects[0].X_WO.translation() = Monitor::Create(s).value().LinkPose(0, 2) * Vec3(0.5, 0, 0);
  auto m = Monitor::Create(s).value();
  const int crate = IdOf(m, "crate"), l2 = 1;  // the robots' primitives first: l1's, then l2's
  REQUIRE_THAT(m.PrimitiveName(l2), Catch::Contains("l2"));
  const std::vector<double> q{0.0, 0.0};
  CHECK(Collides(m.Step(q), crate, l2));  // loose, it collides with l2
  REQUIRE(m.Attach("crate", "arm", "l2").ok());
  CHECK_FALSE(Collides(m.Step(q), crate, l2));  // held by l2: compatible
  auto other = Monitor::Create(s).value();
  REQUIRE(other.Attach("crate", "arm", "l1").ok());
  CHECK(Collides(other.Step(q), crate, l2));  // held by l1: still l2's collision
}

// Coarsening the minimum edge to fit the node budget (proofs/octree-
// completeness.md, "Choosing the minimum edge") is for the three octree
// strategies, up to the root edge itself; the grid and naive strategies keep
// the edge. Found by the full mutation run: the strategy test's `==` made
// `!=` for kRebuild and kReinsert, and `coarser <= root` made `<`, unseen.
TEST_CASE("the minimum edge is coarsened to fit the node budget, up to the root edge, for the octree strategies only", "[monitor][limits]") {
  // 64 balls 2 m apart over the workspace [0, 8]^3, one of them movable:
  // every split separates them.
  Scene s;
  s.source = "coarsen.json";
  s.origin_m = Vec3::Zero();
  s.edge_m = 8;
  s.timing.cycle_s = 0.01;
  for (int i = 0; i < 64; ++i) {
    s.objects.push_back(Object("ball" + std::to_string(i), i == 0, Vec3::Zero(), 0.05));  // placed per origin below
    s.objects.back().max_speed_mps = i == 0 ? 1.0 : 0.0;
  }
  s.split_threshold = 1;
  s.node_budget = 1;  // the root only: no split can be paid, so no edge finer than the root fits
  const double speed_edge = DeriveSafetyBudget(s).value().speed_min_edge_m;
  REQUIRE(speed_edge < 1.0);
  for (const double origin : {0.0, -4.0}) {
    s.origin_m = Vec3::Constant(origin);
    // At -4 m the origin is on the grid of 4 m, not of 8 m: the coarsest edge is 4 m.
    const double coarsest = origin == 0.0 ? 8.0 : 4.0;
    for (int k = 0; k < 64; ++k) s.objects[k].X_WO.translation() = Vec3(1 + 2 * (k % 4), 1 + 2 * (k / 4 % 4), 1 + 2 * (k / 16)) + s.origin_m;
    for (const Strategy st : kAllStrategies) {
      MonitorOptions o;
      o.strategy = st;
      const auto m = Monitor::Create(s, o);
      INFO(ToString(st) << " at origin " << origin << ": " << (m.ok() ? std::string() : m.error().message));
      REQUIRE(m.ok());
      const bool tree = st == Strategy::kOctree || st == Strategy::kRebuild || st == Strategy::kReinsert;
      CHECK(m.value().Budget().min_edge_m == (tree ? coarsest : speed_edge));
      CHECK(m.value().index().Config().min_edge_m == m.value().Budget().min_edge_m);
      CHECK(m.value().Budget().speed_min_edge_m == speed_edge);
    }
  }
}

namespace {
// Every field of one event, exactly (a NaN value compares as NaN).
void CheckEvent(const MonitorEvent& e, MonitorEventKind kind, int a, int b, int joint, double value, double bound,
                const std::string& detail, const std::string& unit) {
  INFO(ToString(e.kind) << " " << e.detail);
  CHECK(e.kind == kind);
  CHECK(e.a == a);
  CHECK(e.b == b);
  CHECK(e.joint == joint);
  CHECK(e.distance_m == 0.0);
  CHECK(e.clearance_m == 0.0);
  CHECK((std::isnan(value) ? std::isnan(e.value) : e.value == value));
  CHECK(e.bound == bound);
  CHECK(std::string(e.detail) == detail);
  CHECK(std::string(e.unit) == unit);
}
// The one event of a report with this detail.
const MonitorEvent& Only(const CycleReport& r, const std::string& detail) {
  const MonitorEvent* found = nullptr;
  int n = 0;
  for (const MonitorEvent& e : r.events)
    if (std::string(e.detail) == detail) found = &e, ++n;
  INFO(detail);
  REQUIRE(n == 1);
  return *found;
}
bool HasDetail(const CycleReport& r, const std::string& detail) {
  for (const MonitorEvent& e : r.events)
    if (std::string(e.detail) == detail) return true;
  return false;
}
}  // namespace

// The index budget's two events as Step reports them, every field. Found
// open by the full mutation runs of monitor.cpp: no test reached a budget in
// a Step (a scene's budget is checked at Create, where a fixed minimum edge
// keeps a saturated structure), so any field of the event could change
// unseen. kTwoLink with split threshold 1, a fixed edge of 0.25 m and 64 balls
// on a 2 m grid; the crate crosses the root's octants: with 9 nodes (the
// root and its children) each octant it enters would split and cannot (id
// -1); with 73 nodes and 85 memberships the octants are split and the crate
// runs out of memberships (the primitive's own id, among them 0).
TEST_CASE("index budget events in Step: the refused split and the primitive on the fallback, every field", "[monitor][budget]") {
  Scene s = Parse(kTwoLink);
  s.split_threshold = 1;
  s.min_edge_m = 0.25;
  for (int i = 0; i < 64; ++i) {
    SceneObject o;
    o.name = "ball" + std::to_string(i);
    o.shape_O = Primitive::Sphere(Vec3::Zero(), 0.05).value();
    o.X_WO.translation() = Vec3(-3 + 2 * (i % 4), -3 + 2 * (i / 4 % 4), -3 + 2 * (i / 16));
    s.objects.push_back(o);
  }
  const std::string refused = "node budget used up: a split was refused (the check stays complete, slower)";
  const std::string fallback = "membership budget used up: tested against every primitive (complete, slower)";
  // The budget events of the first cycle that has any (first), or of all
  // 300 cycles; j1 turns at w1 rad per cycle.
  const auto budget_events = [](Monitor& m, bool first, double w1) {
    std::vector<MonitorEvent> got;
    for (int i = 0; i < 300 && !(first && !got.empty()); ++i) {
      Pose X = Pose::Identity();
      X.translation() = Vec3(1.5 - 0.01 * i, 1.0 - 0.005 * i, 0.5);
      const ObjectPose op{0, X};
      const std::vector<double> q{w1 * i, 0.006 * i};
      const CycleReport r = m.Step(q, {&op, 1}, 0.01 * i);
      for (const MonitorEvent& e : r.events)
        if (e.kind == MonitorEventKind::kIndexBudget) got.push_back(e);
    }
    return got;
  };
  SECTION("a refused split: id -1") {
    s.node_budget = 9;
    auto m = Monitor::Create(s).value();
    REQUIRE(m.index().Stats().nodes == 9);
    const auto got = budget_events(m, true, 0.003);
    REQUIRE(got.size() == 1);
    CheckEvent(got[0], MonitorEventKind::kIndexBudget, -1, -1, -1, 0, 0, refused, "");
  }
  SECTION("a primitive on the fallback: its id") {
    s.node_budget = 73;
    s.entry_budget = 85;
    auto m = Monitor::Create(s).value();
    REQUIRE(m.index().Stats().nodes == 73);
    // j1 at 0.9 rad/s (its bound 1): the arm's first link, primitive 0,
    // goes on the fallback too (an id of 0 is a primitive's, not -1's).
    const auto got = budget_events(m, false, 0.009);
    REQUIRE(!got.empty());
    for (const MonitorEvent& e : got) {
      REQUIRE(e.a >= 0);
      REQUIRE(e.a < static_cast<int>(m.PrimitiveNames().size()));
      CheckEvent(e, MonitorEventKind::kIndexBudget, e.a, -1, -1, 0, 0, fallback, "");
    }
    // Only a moving primitive enters new cells: each one named is an arm
    // link's or the crate, never one of the static balls.
    for (const MonitorEvent& e : got) {
      const std::string name = m.PrimitiveNames()[static_cast<std::size_t>(e.a)];
      INFO(name);
      CHECK((name.rfind("arm/", 0) == 0 || name == "crate"));
    }
    REQUIRE(IdOf(m, m.PrimitiveNames()[0]) == 0);
    CHECK(std::any_of(got.begin(), got.end(), [](const MonitorEvent& e) { return e.a == 0; }));
  }
}

// Each fault and bound event of a step names its fields exactly, and the
// bounds that raise it are exactly where the code and docs/formats.md put
// them. Found by the full-profile mutation run of monitor.cpp: each field of
// these events (a, b, the joint, distance and clearance 0, the value, the
// bound) and each tolerance (a joint's 1e-9 beyond its limits, the speed
// check's 1e-6 and 1e-12, the time step's tolerance) could change unseen.
TEST_CASE("Step's events name exactly their fields, and each bound is where it is documented", "[monitor]") {
  const Scene s = Parse(kTwoLink);
  const std::vector<double> q{0.0, 0.0};
  const double inf = std::numeric_limits<double>::infinity();
  SECTION("time stamps") {
    auto m = Monitor::Create(s).value();
    CheckEvent(Only(m.Step(q, {}, inf), "time stamp is not finite"), MonitorEventKind::kInputFault, -1, -1, -1, inf, 0,
               "time stamp is not finite", "s");
    (void)m.Step(q, {}, 0.0);
    CheckEvent(Only(m.Step(q, {}, 0.05), "time step far from the configured cycle"), MonitorEventKind::kInputFault, -1, -1,
               -1, 0.05, 0.01, "time step far from the configured cycle", "s");
  }
  SECTION("a time step exactly at the tolerance is no fault, and a step of 0 keeps the cycle for the speed check") {
    // cycle 2^-7 s, tolerance 0.5: |step - cycle| <= 2^-8 s, all exact.
    Scene d = Parse(Mutated("\"cycle_s\": 0.01", "\"cycle_s\": 0.0078125"));
    REQUIRE(d.timing.time_tolerance == 0.5);
    auto m = Monitor::Create(d).value();
    (void)m.Step(q, {}, 0.0);
    CHECK_FALSE(HasDetail(m.Step(q, {}, 0.01171875), "time step far from the configured cycle"));  // 1.5 cycles
    CHECK(HasDetail(m.Step(q, {}, std::nextafter(0.01171875 + 0.01171875, inf)), "time step far from the configured cycle"));
    // A repeated stamp (step 0) is a fault, but the speed check keeps the
    // configured cycle: a slow joint motion is no speed event.
    auto z = Monitor::Create(d).value();
    (void)z.Step(q, {}, 1.0);
    const CycleReport r = z.Step(std::vector<double>{1e-4, 0.0}, {}, 1.0);
    CHECK(HasDetail(r, "time step far from the configured cycle"));
    CHECK_FALSE(r.Any(MonitorEventKind::kSpeedBound));
  }
  SECTION("a time step of two cycles allows twice the motion") {
    // l1's capsule tip is 1 m from j1: 1.5 rad/s x 0.02 s moves it 0.03 m,
    // beyond one cycle's bound of j1's 1 rad/s but within two cycles'.
    auto m = Monitor::Create(s).value();
    (void)m.Step(q, {}, 0.0);
    const CycleReport r = m.Step(std::vector<double>{0.03, 0.0}, {}, 0.02);
    CHECK_FALSE(r.Any(MonitorEventKind::kSpeedBound));
    auto one = Monitor::Create(s).value();  // the control: the same motion in one cycle
    (void)one.Step(q, {}, 0.0);
    CHECK(one.Step(std::vector<double>{0.03, 0.0}, {}, 0.01).Any(MonitorEventKind::kSpeedBound));
  }
  SECTION("joint positions") {
    auto m = Monitor::Create(s).value();
    CheckEvent(Only(m.Step(std::vector<double>{0.0}), "wrong number of joint positions"), MonitorEventKind::kInputFault, -1,
               -1, -1, 1, 2, "wrong number of joint positions", "");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CheckEvent(Only(m.Step(std::vector<double>{nan, 0.0}), "joint position is not finite"), MonitorEventKind::kInputFault,
               -1, -1, 0, nan, 0, "joint position is not finite", "rad");
    CheckEvent(Only(m.Step(std::vector<double>{0.0, 3.5}), "joint beyond its limit"), MonitorEventKind::kInputFault, -1, -1,
               1, 3.5, 3, "joint beyond its limit", "rad");
    CheckEvent(Only(m.Step(std::vector<double>{-3.5, 0.0}), "joint beyond its limit"), MonitorEventKind::kInputFault, -1,
               -1, 0, -3.5, -3, "joint beyond its limit", "rad");
    // The limits hold to 1e-9 inclusive, on both sides.
    for (const double side : {-1.0, 1.0}) {
      const double edge = side * 3.0 + side * 1e-9;  // the code's `upper + 1e-9`, `lower - 1e-9`
      INFO("side " << side);
      CHECK_FALSE(HasDetail(m.Step(std::vector<double>{edge, 0.0}), "joint beyond its limit"));
      CHECK_FALSE(HasDetail(m.Step(std::vector<double>{side * 3.0 + side * 0.5e-9, 0.0}), "joint beyond its limit"));
      CHECK(HasDetail(m.Step(std::vector<double>{std::nextafter(edge, side * inf), 0.0}), "joint beyond its limit"));
      CHECK(HasDetail(m.Step(std::vector<double>{side * 3.0 + side * 1.5e-9, 0.0}), "joint beyond its limit"));
    }
  }
  SECTION("object poses") {
    auto m = Monitor::Create(s).value();
    (void)m.Step(q);
    CheckEvent(Only(m.Step(q, std::vector<ObjectPose>{{5, Pose::Identity()}}),
                    "object pose for an unknown or fixed object, or not a rigid motion (finite, rotation orthonormal to 1e-9)"),
               MonitorEventKind::kInputFault, -1, -1, -1, 5, 0, "object pose for an unknown or fixed object, or not a rigid motion (finite, rotation orthonormal to 1e-9)", "");
    // A pose that is not a rigid motion is refused by the monitor itself,
    // the object named by its index (before M5 the index refused the
    // crate's box as malformed, and a sphere's scale was taken).
    Pose scaled = s.objects[0].X_WO;
    scaled.linear() *= 2.0;
    CheckEvent(Only(m.Step(q, std::vector<ObjectPose>{{0, scaled}}),
                    "object pose for an unknown or fixed object, or not a rigid motion (finite, rotation orthonormal to 1e-9)"),
               MonitorEventKind::kInputFault, -1, -1, -1, 0, 0,
               "object pose for an unknown or fixed object, or not a rigid motion (finite, rotation orthonormal to 1e-9)", "");
  }
  SECTION("a box whose rotation and pose are each within tolerance, their product not") {
    // R = diag(1, 1, 1 + 4e-10): R^T R - I is 8e-10 off, a rotation to 1e-9;
    // R R is 1.6e-9 off, not. The pose passes M5, the moved box is
    // malformed, and the index's refusal names the primitive.
    const Mat3 R = Vec3(1.0, 1.0, 1.0 + 4e-10).asDiagonal();
    REQUIRE(IsRotation(R));
    REQUIRE_FALSE(IsRotation(R * R));
    Scene d = s;
    d.objects[0].shape_O = Primitive::Box(Vec3::Zero(), R, Vec3(0.1, 0.1, 0.1), 0.0).value();
    auto m = Monitor::Create(d).value();
    (void)m.Step(q);
    Pose nearly = d.objects[0].X_WO;
    nearly.linear() = R;
    REQUIRE(IsRigid(nearly));
    const int crate = IdOf(m, "crate");
    CheckEvent(Only(m.Step(q, std::vector<ObjectPose>{{0, nearly}}), "malformed primitive"), MonitorEventKind::kInputFault,
               crate, -1, -1, 0, 0, "malformed primitive", "");
  }
  SECTION("the object's own speed bound, at its margins") {
    // The crate's own bound 0.5 m/s over the cycle 0.01 s: a step of
    // 0.005 (1 + 1e-6) m + 1e-12 m is allowed, a step beyond it is not.
    Scene d = s;
    d.objects[0].max_speed_mps = 0.5;
    d.objects[0].shape_O = Primitive::Sphere(Vec3::Zero(), 0.1).value();  // a sphere: its displacement is the step, exactly
    const double allowed = 0.5 * 0.01 * (1 + 1e-6) + 1e-12;  // the code's expression
    const auto moved_by = [&](double dx) {
      auto m = Monitor::Create(d).value();
      std::vector<ObjectPose> poses{{0, d.objects[0].X_WO}};
      poses[0].X_WO.translation() = Vec3(0, 1.0, 0.5);  // the crate's centre at x = 0: its step is exact
      (void)m.Step(q, poses, 0.0);
      poses[0].X_WO.translation().x() += dx;
      REQUIRE(poses[0].X_WO.translation().x() == dx);
      const CycleReport r = m.Step(q, poses, 0.01);
      return HasDetail(r, "moved faster than the speed bound");
    };
    CHECK_FALSE(moved_by(allowed));
    CHECK_FALSE(moved_by(0.005 * (1 + 0.5e-6)));
    CHECK_FALSE(moved_by(0.005 * (1 + 1e-6) + 0.5e-12));
    CHECK(moved_by(std::nextafter(allowed, inf)));
    CHECK(moved_by(0.005 * (1 + 1.5e-6)));
    CHECK(moved_by(0.005 * (1 + 1e-6) + 1.5e-12));
    // The event itself.
    auto m = Monitor::Create(d).value();
    std::vector<ObjectPose> poses{{0, d.objects[0].X_WO}};
    (void)m.Step(q, poses, 0.0);
    poses[0].X_WO.translation() += Vec3(0.008, 0, 0);
    const MonitorEvent& e = Only(m.Step(q, poses, 0.01), "moved faster than the speed bound");
    CHECK(e.value == Approx(0.8).epsilon(1e-9));
    CheckEvent(e, MonitorEventKind::kSpeedBound, IdOf(m, "crate"), -1, -1, e.value, 0.5, "moved faster than the speed bound",
               "m/s");
  }
  SECTION("the index's speed bound: farther than the minimum edge in one step that its own bound allows") {
    auto m = Monitor::Create(s).value();
    const double edge = m.Budget().min_edge_m;
    std::vector<ObjectPose> poses{{0, s.objects[0].X_WO}};
    (void)m.Step(q, poses, 0.0);
    poses[0].X_WO.translation() += Vec3(1.5 * edge, 0, 0);
    const CycleReport r = m.Step(q, poses, 1.0);  // a long step: the speed check allows it
    CHECK_FALSE(HasDetail(r, "moved faster than the speed bound"));
    const MonitorEvent& e = Only(r, "moved farther than the minimum node edge in one cycle");
    CHECK(e.value > e.bound);
    CHECK(e.bound > 0.0);
    CheckEvent(e, MonitorEventKind::kSpeedBound, IdOf(m, "crate"), -1, -1, e.value, e.bound,
               "moved farther than the minimum node edge in one cycle", "m");
  }
  SECTION("an imminent collision: the estimated distance plus the buffers, and the buffers") {
    Scene d = s;
    d.objects.push_back(Object("near", false, Vec3(1.0, 0.5, 0.5), 0.05));  // on l1's capsule, which lies along +y
    auto m = Monitor::Create(d).value();
    const CycleReport r = m.Step(q);
    const int l1 = 0, near = IdOf(m, "near");
    REQUIRE(Collides(r, l1, near));
    for (const MonitorEvent& e : r.events)
      if (e.kind == MonitorEventKind::kImminentCollision && e.a == std::min(l1, near) && e.b == std::max(l1, near)) {
        const double ext = m.Budget().buffer_m;  // l1 moves (its whole buffer), the ball is static (none)
        CHECK(e.joint == -1);
        CHECK(e.clearance_m == ext);
        CHECK(e.distance_m == Approx(-0.1).margin(1e-12));  // the cores meet: 0 less both radii, unextended
        CHECK(e.value == 0.0);
        CHECK(e.bound == 0.0);
        CHECK(std::string(e.detail).empty());
        CHECK(std::string(e.unit) == "m");
      }
  }
}

// Attach and Detach answer true when they act, and refuse unknown names;
// an attached object is compatible with every primitive of its link, the
// first one too; MovableObjects lists the first object. (Mutation analysis:
// the not-found markers initialized to 0, the compatibility loop from 1,
// their `return true` and MovableObjects' loop from 1 survived.)
TEST_CASE("Attach, Detach and MovableObjects: names checked, the values returned, the first of each included", "[monitor]") {
  Scene s = Parse(kTwoLink);
  auto m = Monitor::Create(s).value();
  CHECK(m.MovableObjects() == std::vector<std::pair<std::string, int>>{{"crate", 0}});
  auto no_object = m.Attach("nothing", "arm", "l1");
  REQUIRE_FALSE(no_object.ok());
  CHECK(no_object.error().message == "no object named \"nothing\"");
  auto no_robot = m.Attach("crate", "nobody", "l1");
  REQUIRE_FALSE(no_robot.ok());
  CHECK(no_robot.error().message == "no robot named \"nobody\"");
  auto attached = m.Attach("crate", "arm", "l1");
  REQUIRE(attached.ok());
  CHECK(attached.value());
  auto detached = m.Detach("crate");
  REQUIRE(detached.ok());
  CHECK(detached.value());
  // The crate held on l1's capsule (primitive 0): no collision with it.
  s.objects[0].X_WO.translation() = Vec3(1.0, 0.5, 0.5);
  auto held = Monitor::Create(s).value();
  REQUIRE_THAT(held.PrimitiveName(0), Catch::Contains("l1"));
  const std::vector<double> q{0.0, 0.0};
  REQUIRE(Collides(held.Step(q), 0, IdOf(held, "crate")));
  REQUIRE(held.Attach("crate", "arm", "l1").ok());
  CHECK_FALSE(Collides(held.Step(q), 0, IdOf(held, "crate")));
}

// Two primitives of one link are compatible: they may overlap. (Mutation
// analysis: the compatibility test's first `||` made `&&` survived, as no
// test gave a link two primitives that meet.)
TEST_CASE("two overlapping primitives of one link are no collision, one of its child's neither", "[monitor]") {
  Scene s = Parse(kTwoLink);
  s.robots[0].links[1].primitives.push_back({"arm/l1/ball", Primitive::Sphere(Vec3(0.5, 0, 0), 0.1).value()});
  auto m = Monitor::Create(s).value();
  const int capsule = 0, ball = IdOf(m, "arm/l1/ball");  // l1's capsule is the first primitive
  REQUIRE_THAT(m.PrimitiveName(capsule), Catch::Contains("l1"));
  REQUIRE(ball < static_cast<int>(m.PrimitiveNames().size()));
  const CycleReport r = m.Step(std::vector<double>{0.0, 0.0});
  REQUIRE(Distance(m.ShapeOf(capsule), m.ShapeOf(ball)) < 0.0);  // they overlap
  CHECK_FALSE(Collides(r, capsule, ball));
}

// A robot of one joint: its speed bound is that joint's own term, revolute
// or prismatic (no other test had a robot of one joint, whose only link's sum
// is the largest; written while judging the survivor robot.cpp:122:24, which
// is argued equivalent in docs/mutation-equivalent.toml).
TEST_CASE("K2: a robot of one joint has that joint's speed bound", "[monitor][kinematics]") {
  RobotSpec r;
  r.name = "one";
  r.links = {LinkSpec{"base", {}}, LinkSpec{"arm", {{"one/arm", Primitive::Capsule(Vec3::Zero(), Vec3(0.5, 0, 0), 0.05).value()}}}};
  JointSpec j;
  j.name = "j";
  j.axis_J = Vec3::UnitZ();
  j.velocity = 2.0;
  r.joints = {j};
  const std::vector<double> R = JointReach(r);
  REQUIRE(R.size() == 1);
  CHECK(R[0] > 0.5);  // at least the capsule's far end and radius
  CHECK(DerivedSpeedBound(r) == 2.0 * R[0]);
  j.type = JointType::kPrismatic;
  r.joints = {j};
  CHECK(DerivedSpeedBound(r) == 2.0);  // a slide moves every point of its link at its speed
}

// K1 with a plan: PlanForward decides each joint's axis and origin rotation
// once; Forward with the plan gives the same poses, bit for bit, as Forward
// without it, for random configurations of every robot of the paper's
// scene (a revolute arm) and the dual-arm scenario when present. The
// negative control: a plan that names another axis gives other poses, so
// the comparison can see a difference.
TEST_CASE("K1: forward kinematics with a plan is bit-identical to the unplanned one", "[monitor][K1]") {
  auto scene = LoadScene(std::string(OCTOGUARD_SOURCE_DIR) + "/scenarios/paper/scene.json");
  REQUIRE(scene.ok());
  std::mt19937_64 rng(7);
  int compared = 0;
  for (const RobotSpec& r : scene.value().robots) {
    const ForwardPlan plan = PlanForward(r);
    REQUIRE(plan.axis.size() == r.joints.size());
    std::vector<Pose> a(r.links.size()), b(r.links.size());
    std::vector<double> q(r.joints.size());
    for (int k = 0; k < 200; ++k) {
      for (std::size_t j = 0; j < q.size(); ++j)
        q[j] = std::uniform_real_distribution<double>(r.joints[j].lower, r.joints[j].upper)(rng);
      Forward(r, q, a);
      Forward(r, plan, q, b);
      for (std::size_t l = 0; l < a.size(); ++l) {
        REQUIRE(a[l].matrix() == b[l].matrix());
        ++compared;
      }
    }
    ForwardPlan wrong = plan;
    for (auto& ax : wrong.axis) ax = static_cast<std::int8_t>(ax >= 0 ? (ax + 1) % 3 : -1);
    Forward(r, q, a);
    Forward(r, wrong, q, b);
    bool differs = false;
    for (std::size_t l = 0; l < a.size(); ++l) differs = differs || a[l].matrix() != b[l].matrix();
    CHECK(differs);
  }
  CHECK(compared > 1000);
}

TEST_CASE("K2: a joint without a usable velocity limit (NaN, infinite, 0) needs the robot's own speed bound", "[monitor][buffer]") {
  auto scene = LoadScene(kPaper + "scene.json");
  REQUIRE(scene.ok());
  REQUIRE(scene.value().robots[0].max_speed_mps > 0);  // the paper gives the speed bound itself
  for (const double v : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 0.0}) {
    INFO("velocity " << v);
    Scene s = scene.value();
    RobotSpec& r = s.robots[0];
    r.joints[2].velocity = v;
    REQUIRE(DeriveSafetyBudget(s).ok());  // the robot's bound holds without it
    CHECK(DeriveSafetyBudget(s).value().robots[0].speed_mps == r.max_speed_mps);
    CHECK(DeriveSafetyBudget(s).value().robots[0].derived_speed_mps == 0.0);
    r.max_speed_mps = 0;
    auto refused = DeriveSafetyBudget(s);
    REQUIRE_FALSE(refused.ok());
    CHECK_THAT(refused.error().message, Catch::Contains("robot \"" + r.name + "\": joints \"" + r.joints[2].name +
                                                        "\" have no usable velocity limit"));
    r.joints[2].velocity = 1.0;  // every joint with a limit: the derived bound
    REQUIRE(DeriveSafetyBudget(s).ok());
    CHECK(DeriveSafetyBudget(s).value().robots[0].derived_speed_mps > 0);
  }
}

TEST_CASE("SweepMotion: a joint without a usable velocity limit (NaN, infinite) sweeps at 0.5 rad/s", "[monitor][buffer]") {
  auto scene = LoadScene(kPaper + "scene.json");
  REQUIRE(scene.ok());
  for (const double v : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 2.0}) {
    INFO("velocity " << v);
    Scene s = scene.value();
    JointSpec& j = s.robots[0].joints[1];
    j.velocity = v;
    const auto rows = SweepMotion(s, 400);
    REQUIRE(rows.size() == 400);
    double fastest = 0;
    for (std::size_t t = 0; t < rows.size(); ++t) {
      for (const double x : rows[t]) REQUIRE(std::isfinite(x));
      if (t > 0) fastest = std::max(fastest, std::abs(rows[t][1] - rows[t - 1][1]) / s.timing.cycle_s);
    }
    const double limit = std::isfinite(v) ? v : 0.5;
    CHECK(fastest <= 0.9 * limit * (1 + 1e-6) + 1e-6);  // the sweep's 0.9 margin
    CHECK(fastest > 0.5 * 0.9 * limit);                 // and it does move at about that speed
  }
}

// What each input fault does to the world (docs/formats.md, "Input faults"),
// shown by the primitives' shapes and the index's leaves before and after the
// step: a value the monitor cannot use changes nothing but the event; a value
// it can still use is used and reported.
namespace {

struct WorldState {
  std::vector<Primitive> shapes;
  std::vector<std::pair<Cell, std::vector<PrimId>>> leaves;
};

WorldState WorldOf(const Monitor& m) {
  WorldState w;
  for (PrimId id = 0; id < m.index().NumPrimitives(); ++id) w.shapes.push_back(m.index().Shape(id));
  w.leaves = m.index().Leaves();
  return w;
}

bool SameWorld(const WorldState& x, const WorldState& y) {
  if (x.shapes.size() != y.shapes.size() || x.leaves.size() != y.leaves.size()) return false;
  for (std::size_t i = 0; i < x.shapes.size(); ++i) {
    const Primitive &p = x.shapes[i], &q = y.shapes[i];
    if (p.kind != q.kind || p.a != q.a || p.b != q.b || p.R != q.R || p.half != q.half || p.radius != q.radius) return false;
  }
  for (std::size_t i = 0; i < x.leaves.size(); ++i)
    if (x.leaves[i].first.lo != y.leaves[i].first.lo || x.leaves[i].first.edge != y.leaves[i].first.edge ||
        x.leaves[i].second != y.leaves[i].second)
      return false;
  return true;
}

int Faults(const CycleReport& r) {
  int n = 0;
  for (const MonitorEvent& e : r.events) n += e.kind == MonitorEventKind::kInputFault;
  return n;
}

}  // namespace

TEST_CASE("M3: an input the monitor cannot use changes nothing but its event: the shapes and the index stay as they were",
          "[monitor][faults]") {
  auto m = Monitor::Create(Parse(kTwoLink)).value();
  const std::vector<double> q0{0.2, -0.1};
  (void)m.Step(q0);
  const WorldState before = WorldOf(m);
  // The check can see a change: a usable step moves the arm (then back).
  const std::vector<double> q1{0.21, -0.1};
  (void)m.Step(q1);
  CHECK_FALSE(SameWorld(before, WorldOf(m)));
  (void)m.Step(q0);
  REQUIRE(SameWorld(before, WorldOf(m)));
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  SECTION("a NaN joint angle") {
    const CycleReport r = m.Step(std::vector<double>{nan, -0.1});
    CHECK(Faults(r) == 1);
    CHECK(SameWorld(before, WorldOf(m)));
  }
  SECTION("an infinite joint angle, the other joint of the robot changed") {
    const CycleReport r = m.Step(std::vector<double>{0.2, -inf});
    CHECK(Faults(r) == 1);
    CHECK(SameWorld(before, WorldOf(m)));
    const CycleReport r2 = m.Step(std::vector<double>{0.25, inf});  // the robot keeps its whole pose
    CHECK(Faults(r2) == 1);
    CHECK(SameWorld(before, WorldOf(m)));
  }
  SECTION("a step with the wrong number of values") {
    CHECK(Faults(m.Step(std::vector<double>{0.3})) == 1);
    CHECK(Faults(m.Step(std::vector<double>{0.3, 0.1, 0.0})) == 1);
    CHECK(SameWorld(before, WorldOf(m)));
  }
  SECTION("an object pose for an unknown or a fixed object, or not a rigid motion") {
    Pose moved = Pose::Identity();
    moved.translation() = Vec3(1.4, 1.0, 0.5);
    Pose scaled = moved;
    scaled.linear() = 2.0 * Mat3::Identity();
    Pose nan_pose = moved;
    nan_pose.translation().y() = nan;
    for (const ObjectPose& p : {ObjectPose{-1, moved}, ObjectPose{2, moved}, ObjectPose{1, moved}, ObjectPose{0, scaled},
                                ObjectPose{0, nan_pose}}) {
      CAPTURE(p.object);
      CHECK(Faults(m.Step(q0, {&p, 1})) == 1);
      CHECK(SameWorld(before, WorldOf(m)));  // the crate and the wall where they were
    }
    const ObjectPose ok{0, moved};  // a usable pose does move the crate
    CHECK(Faults(m.Step(q0, {&ok, 1})) == 0);
    CHECK_FALSE(SameWorld(before, WorldOf(m)));
  }
}

TEST_CASE("M3: a joint beyond its limit is used and reported: the robot is where its joints put it", "[monitor][faults]") {
  // The same motion through a scene whose limits hold it: the shapes agree
  // bit for bit, and only the first scene reports the joint.
  const std::string wide = [] {
    std::string t = kTwoLink;
    for (std::size_t at = t.find("\"upper\": 3"); at != std::string::npos; at = t.find("\"upper\": 3", at + 1))
      t.replace(at, 10, "\"upper\": 4");
    return t;
  }();
  REQUIRE(wide != std::string(kTwoLink));
  auto m = Monitor::Create(Parse(kTwoLink)).value();
  auto w = Monitor::Create(Parse(wide)).value();
  for (double v = 2.9; v <= 3.2; v += 0.002) {  // within the speed bound, past the limit of 3 rad
    const std::vector<double> q{v, 0.0};
    const CycleReport r = m.Step(q);
    (void)w.Step(q);
    CAPTURE(v);
    bool reported = false;
    for (const MonitorEvent& e : r.events)
      reported = reported || (e.kind == MonitorEventKind::kInputFault && std::string(e.detail) == "joint beyond its limit" &&
                              e.joint == 0 && e.value == v && e.bound == 3.0);
    CHECK(reported == (v > 3.0 + 1e-9));
    CHECK(SameWorld(WorldOf(m), WorldOf(w)));
  }
}

TEST_CASE("scene files: an object's speed bound is written only when it has one, and reads back", "[scene][output]") {
  // Found by the mutation sample (scene_writer.cpp, `max_speed_mps > 0`
  // made `>=` survived): no test wrote an object without a speed bound.
  Scene s = Parse(kTwoLink);
  REQUIRE(s.objects.size() == 2);
  REQUIRE(s.objects[0].max_speed_mps == 0.0);  // the crate: the robots' largest, by default
  const std::string plain = WriteScene(s);
  CHECK(plain.find("max_speed_mps\": 0") == std::string::npos);
  s.objects[0].max_speed_mps = 0.75;
  const std::string with = WriteScene(s);
  CHECK(with.find("\"movable\": true, \"max_speed_mps\": 0.75") != std::string::npos);
  auto again = ParseScene(with, "again.json");
  REQUIRE(again.ok());
  CHECK(again.value().objects[0].max_speed_mps == 0.75);
  CHECK(WriteScene(again.value()) == with);
}

// Found by the mutation run on ae5dfe7: no test read the sweep's values, its
// range or the work-unit sum, and CalibrateTiming ran in no test. Only what
// does not depend on the machine's speed is asserted: counts, the motion,
// and the model's own relations between the times it measured.
TEST_CASE("SweepMotion: each joint follows the documented sweep, within its limits, at 90 % of its speed", "[monitor][timing]") {
  Scene s = Parse(kTwoLink);
  REQUIRE(s.robots.size() == 1);
  REQUIRE(s.robots[0].joints.size() >= 2);
  s.robots[0].joints[0].velocity = 0.8;
  s.robots[0].joints[1].velocity = 0.0;  // not positive: 0.5 rad/s
  s.robots[0].joints[1].lower = -1.0;    // off centre, and a sweep under 1 rad
  s.robots[0].joints[1].upper = 0.5;
  CHECK(SweepMotion(s, 0).empty());
  CHECK(SweepMotion(s, -3).empty());
  const int cycles = 3000;
  const auto rows = SweepMotion(s, cycles);
  REQUIRE(rows.size() == static_cast<std::size_t>(cycles));
  const double dt = s.timing.cycle_s;
  std::size_t k = 0;
  for (const JointSpec& j : s.robots[0].joints) {
    INFO("joint " << k);
    const double lo = std::isfinite(j.lower) ? j.lower : -M_PI, hi = std::isfinite(j.upper) ? j.upper : M_PI;
    const double mid = (lo + hi) / 2, amp = 0.95 * std::min((hi - lo) / 2, M_PI);
    const double v = j.velocity > 0 && std::isfinite(j.velocity) ? j.velocity : 0.5;
    const double w = amp > 0 ? 0.9 * v / amp : 0.0;
    double top = -INFINITY, bottom = INFINITY, fastest = 0;
    for (std::size_t t = 0; t < rows.size(); ++t) {
      REQUIRE(rows[t].size() == s.robots[0].joints.size());
      const double x = rows[t][k];
      const double want = std::clamp(mid + amp * std::sin(w * dt * static_cast<double>(t) + 0.7 * static_cast<double>(k)) +
                                         (t % 2 ? 1e-9 : -1e-9), lo, hi);
      if (std::abs(x - want) > 1e-12) FAIL("cycle " << t << ": " << x << ", the sweep gives " << want);
      REQUIRE(x >= lo);
      REQUIRE(x <= hi);
      top = std::max(top, x);
      bottom = std::min(bottom, x);
      if (t > 0) fastest = std::max(fastest, std::abs(x - rows[t - 1][k]) / dt);
    }
    // Over a whole period (3000 cycles hold one): the sweep's range and speed.
    if (2 * M_PI / (w * dt) < cycles) {
      CHECK(std::abs((top - bottom) - 2 * amp) < 1e-3);
      CHECK(std::abs((top + bottom) / 2 - mid) < 1e-3);
      CHECK(fastest <= 0.9 * v * (1 + 1e-6) + 2e-9 / dt);
      CHECK(fastest >= 0.99 * 0.9 * v);
    }
    ++k;
  }
  // A joint of one position (lower == upper) stays there.
  Scene fixed = s;
  fixed.robots[0].joints[0].lower = fixed.robots[0].joints[0].upper = 0.25;
  for (const auto& row : SweepMotion(fixed, 10)) CHECK(row[0] == 0.25);
}

TEST_CASE("timing: a cycle's work units are its counted operations and the fixed units, summed", "[monitor][timing]") {
  Counters c;
  c.prim_node_tests = 1;
  c.prim_prim_tests = 2;
  c.decision_tests = 4;
  c.neighbours = 8;
  c.node_visits = 16;
  c.splits = 32;
  c.merges = 64;
  c.membership_changes = 128;
  c.queue_pops = 256;
  c.entry_reads = 512;
  c.bbox_rejections = 1 << 20;  // not a unit of work of its own: part of the tests counted
  c.reinsertions = 1 << 21;
  CHECK(WorkUnits(c, 1024) == 2047u);
  CHECK(WorkUnits(Counters{}, 7) == 7u);
}

TEST_CASE("timing: CalibrateTiming counts the cycles, the rounds and the peaks, and its model covers every cycle it measured",
          "[monitor][timing]") {
  const Scene s = Parse(kTwoLink);
  const auto rows = SweepMotion(s, 40);
  const TimingModel tm = CalibrateTiming(s, MonitorOptions{}, rows, 2);
  CHECK(tm.rounds == 2);
  CHECK(tm.cycles == rows.size() - 1);  // the first cycle places everything: set-up
  auto probe = Monitor::Create(s);
  REQUIRE(probe);
  const WorkInputs work = probe.value().index().SceneWork(false);
  CHECK(tm.fixed_units == probe.value().JointNames().size() + static_cast<std::uint64_t>(work.movers));
  CHECK(tm.scene_work.primitives == work.primitives);
  CHECK(tm.peak_nodes >= 1);
  CHECK(tm.peak_memberships >= tm.scene_work.primitives);  // each primitive in at least one leaf
  // The times are the machine's; their relations are the model's.
  CHECK(tm.fixed_s > 0);
  CHECK(tm.fixed_s <= tm.mean_s);
  CHECK(tm.mean_s <= tm.worst_s);
  CHECK(tm.cost_per_unit_s >= 0);
  CHECK(tm.predicted_scene_s ==
        tm.fixed_s + tm.cost_per_unit_s * static_cast<double>(tm.scene_bound.Total() + tm.fixed_units));
  CHECK(tm.predicted_fallback_s >= tm.predicted_scene_s);
  CHECK(tm.predicted_step_s >= tm.fixed_s);
  // Two motions: their cycles are added; a motion of one row adds none; one of two rows adds one.
  const TimingModel two = CalibrateTiming(s, MonitorOptions{}, {rows, {rows[0]}, {rows[0], rows[1]}}, 1);
  CHECK(two.cycles == rows.size() - 1 + 1);
  CHECK(two.rounds == 1);
  CHECK(two.peak_nodes >= 1);
  // No round, or a scene the monitor refuses: nothing measured.
  const TimingModel none = CalibrateTiming(s, MonitorOptions{}, rows, 0);
  CHECK(none.cycles == 0u);
  CHECK(none.rounds == 0);
  CHECK(none.fixed_s == 0.0);
  Scene bad = s;
  bad.timing.cycle_s = -1;
  const TimingModel refused = CalibrateTiming(bad, MonitorOptions{}, rows, 2);
  CHECK(refused.cycles == 0u);
  CHECK(refused.rounds == 2);
}

TEST_CASE("timing: from the clock it is given, CalibrateTiming's t0, c and every prediction are the model's arithmetic",
          "[monitor][timing]") {
  // With a scripted clock the times are known, so every number of the model
  // can be computed beside it (found by the mutation run on ae5dfe7: with
  // the machine's clock no test could check the fit, so a work bound less
  // the fixed units, a first cycle left out of c, or a prediction without
  // the fixed units all survived).
  const Scene s = Parse(kTwoLink);
  const auto rows = SweepMotion(s, 12);
  const int rounds = 2;
  // Step k takes an exact binary fraction of a second; round 1 is faster on
  // even cycles, and the first cycle measured (row 1) is the slowest, so it
  // sets c.
  std::vector<double> d;
  for (int round = 0; round < rounds; ++round)
    for (std::size_t r = 0; r < rows.size(); ++r)
      d.push_back(r == 1 ? 0.0625 : static_cast<double>(1 + (r * 7) % 5) / 1024 - (round == 1 && r % 2 == 0 ? 1.0 / 4096 : 0.0));
  std::size_t calls = 0;
  const TimingClock clock = [&] {
    const std::size_t k = calls / 2;
    const double t = 100.0 + static_cast<double>(k) + (calls % 2 ? d.at(k) : 0.0);
    ++calls;
    return t;
  };
  const TimingModel tm = CalibrateTiming(s, MonitorOptions{}, {rows}, rounds, clock);
  CHECK(calls == 2 * d.size());
  // The same cycles beside it: fastest round, work units and step bounds.
  Monitor m = Monitor::Create(s).value();
  const std::uint64_t fixed = m.JointNames().size() + static_cast<std::uint64_t>(m.index().SceneWork(false).movers);
  const WorkBound fallback = BoundWork(m.index().SceneWork(true));
  REQUIRE(tm.fixed_units == fixed);
  std::vector<double> fastest;
  std::vector<std::uint64_t> units, bound;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const CycleReport rep = m.Step(rows[r]);
    if (r == 0) continue;
    fastest.push_back(std::min(d[r], d[rows.size() + r]));
    units.push_back(WorkUnits(rep.counters, fixed));
    bound.push_back(BoundWork(m.index().LastStepWork()).Total() + fixed);
  }
  REQUIRE(tm.cycles == fastest.size());
  const double t0 = *std::min_element(fastest.begin(), fastest.end());
  double c = 0, worst = 0, sum = 0;
  for (std::size_t i = 0; i < fastest.size(); ++i) {
    c = std::max(c, (fastest[i] - t0) / static_cast<double>(units[i]));
    worst = std::max(worst, fastest[i]);
    sum += fastest[i];
  }
  REQUIRE(c > 0);
  REQUIRE(c == (fastest[0] - t0) / static_cast<double>(units[0]));  // the first cycle measured sets c
  const auto model = [&](std::uint64_t w) { return t0 + c * static_cast<double>(w); };
  CHECK(tm.fixed_s == t0);
  CHECK(tm.cost_per_unit_s == Approx(c).epsilon(1e-12));
  CHECK(tm.worst_s == worst);
  CHECK(tm.mean_s == Approx(sum / static_cast<double>(fastest.size())).epsilon(1e-12));
  CHECK(tm.predicted_step_s == Approx(model(*std::max_element(bound.begin(), bound.end()))).epsilon(1e-12));
  CHECK(tm.predicted_scene_s == Approx(model(tm.scene_bound.Total() + fixed)).epsilon(1e-12));
  CHECK(tm.predicted_fallback_s == Approx(model(fallback.Total() + fixed)).epsilon(1e-12));
  // The model covers every cycle it measured: t <= t0 + c W.
  for (std::size_t i = 0; i < fastest.size(); ++i) CHECK(fastest[i] <= model(units[i]) * (1 + 1e-12));
  // The steady clock reads forward.
  const double a = SteadySeconds(), b = SteadySeconds();
  CHECK(b >= a);
  CHECK(a > 0);
}

TEST_CASE("WriteScene: budgets of 1, a robot's speed under 1 m/s and every attachment are written back", "[monitor][scene]") {
  // Found by the mutation run on ae5dfe7: no scene written in a test had a
  // budget of 1, a robot speed under 1 m/s, or an attachment.
  std::string text = Mutated(R"("objects": [)", R"("attachments": [{"object": "crate", "robot": "arm", "link": "l2"}],
  "objects": [)");
  const std::string name = R"("name": "arm", )";
  const auto at = text.find(name);
  REQUIRE(at != std::string::npos);
  text.insert(at + name.size(), R"("max_speed_mps": 0.5, )");
  Scene s = Parse(text);
  s.node_budget = 1;
  s.entry_budget = 1;
  const Scene back = Parse(WriteScene(s));
  CHECK(back.node_budget == 1);
  CHECK(back.entry_budget == 1);
  REQUIRE(back.robots.size() == 1);
  CHECK(back.robots[0].max_speed_mps == 0.5);
  REQUIRE(back.attachments.size() == 1);
  CHECK(back.attachments[0].object == "crate");
  CHECK(back.attachments[0].robot == "arm");
  CHECK(back.attachments[0].link == "l2");
}

TEST_CASE("WriteScene: a revolute joint with one limit infinite is never written as a continuous joint", "[monitor][scene]") {
  // The format holds a revolute joint with both limits or a continuous one
  // with neither. A Scene built in code may hold one limit infinite: the
  // writer writes that limit as it is, and the file is refused on read
  // (an infinity is no JSON number), rather than read back silently
  // without the finite limit. Found by the mutation run on ae5dfe7
  // (the continuous test's && as ||).
  Scene s = Parse(kTwoLink);
  REQUIRE(s.robots[0].joints.size() == 2);
  JointSpec& j = s.robots[0].joints[0];
  for (const bool lower_infinite : {true, false}) {
    j.lower = lower_infinite ? -std::numeric_limits<double>::infinity() : -3.0;
    j.upper = lower_infinite ? 3.0 : std::numeric_limits<double>::infinity();
    const std::string text = WriteScene(s);
    INFO(text);
    CHECK(text.find("\"continuous\"") == std::string::npos);
    CHECK(text.find(lower_infinite ? "\"upper\": 3" : "\"lower\": -3") != std::string::npos);
    CHECK_FALSE(ParseScene(text, "one-limit.json").ok());
  }
  // Both infinite: the continuous joint, read back without limits.
  j.lower = -std::numeric_limits<double>::infinity();
  j.upper = std::numeric_limits<double>::infinity();
  const Scene back = Parse(WriteScene(s));
  CHECK(std::isinf(back.robots[0].joints[0].lower));
  CHECK(std::isinf(back.robots[0].joints[0].upper));
  CHECK(back.robots[0].joints[1].upper == 3.0);
}
