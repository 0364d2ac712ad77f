// URDF import against the exact oracle (REQ-URDF-2, REQ-URDF-5): every mesh
// vertex lies inside its fitted primitive, and the dual-arm iiwa scenario is
// reported exactly as the oracle finds, cycle by cycle.
#include <algorithm>
#include <catch2/catch.hpp>
#include <memory>
#include <string>

#include "octoguard/core/monitor.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/trace.h"
#include "octoguard/io/urdf.h"
#include "oracle.h"
#include "urdf_support.h"

using namespace octoguard;
using namespace octoguard::test;

namespace {

// The distance from a point to a primitive's core, written here (not the
// kernel's): segment by projection, box by clamping in its frame.
double PlainDistance(const Primitive& p, const Vec3& x) {
  if (p.kind == CoreKind::kBox) {
    const Vec3 l = p.R.transpose() * (x - p.a);
    return (l - l.cwiseMax(-p.half).cwiseMin(p.half)).norm();
  }
  const Vec3 ab = p.b - p.a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((x - p.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (x - (p.a + t * ab)).norm();
}

}  // namespace

// Every part of every mesh's fit holds every vertex it names, exactly, and
// the parts together name every vertex of the mesh (with one part per mesh,
// the single fit; with up to 16 per link, the cover, whose cut points are
// checked too). Returns the fits checked and the vertices they hold.
std::pair<std::size_t, std::size_t> CheckFits(const RobotCase& rc, int max_primitives) {
  std::size_t fits = 0, vertices = 0;
  const UrdfRobot r = Import(rc, true, max_primitives);
  for (const MeshFit& f : r.fits) {
    INFO(rc.label << ": " << f.file << " in " << f.parts.size() << " part(s), slack " << f.slack_m);
    REQUIRE(!f.parts.empty());
    CHECK(static_cast<int>(f.parts.size()) <= f.max_parts);
    CHECK(f.max_parts <= max_primitives);
    CHECK(f.met == (f.slack_m <= f.target_m));
    CHECK(f.slack_m >= 0);
    CHECK(f.slack_m < 0.15);  // a swept-sphere fit of an arm link: centimetres, not decimetres
    REQUIRE(f.vertices_L.size() >= f.vertices);
    std::vector<char> held(f.vertices_L.size(), 0);
    for (const MeshPart& part : f.parts) {
      INFO(part.primitive);
      const LinkPrimitive* lp = nullptr;
      for (const LinkSpec& l : r.robot.links)
        for (const LinkPrimitive& p : l.primitives)
          if (p.name == part.primitive) lp = &p;
      REQUIRE(lp);
      // Inside, judged independently: a plain double distance settles the
      // vertices deeper than 1e-9 m (its rounding is ~1e-16 m), the exact
      // oracle every other one.
      const auto outside_of = [&](const Primitive& shape, bool first_only) {
        Primitive core = shape;
        core.radius = 0;
        std::size_t out = 0;
        for (int i : part.vertices) {
          const Vec3& v = f.vertices_L[i];
          if (PlainDistance(shape, v) < shape.radius - 1e-9) continue;
          Primitive pt;
          pt.a = pt.b = v;
          out += oracle::CompareCoreDistance(pt, core, shape.radius) > 0;
          if (first_only && out > 0) break;
        }
        return out;
      };
      CHECK(outside_of(lp->shape_L, false) == 0);
      // Negative control: the primitive shrunk by 0.1 % about its centre leaves
      // some vertex out (the fit is tight, and the check can fail).
      Primitive shrunk = lp->shape_L;
      const Vec3 mid = (shrunk.a + shrunk.b) / 2;
      shrunk.a = mid + 0.999 * (shrunk.a - mid);
      shrunk.b = mid + 0.999 * (shrunk.b - mid);
      shrunk.half *= 0.999;
      shrunk.radius *= 0.999;
      CHECK(outside_of(shrunk, true) > 0);
      for (int i : part.vertices) held[i] = 1;
    }
    CHECK(std::count(held.begin(), held.end(), 0) == 0);
    ++fits;
    vertices += f.vertices;
  }
  return {fits, vertices};
}

TEST_CASE("URDF REQ-URDF-2: every mesh vertex lies inside its primitive, exactly, and each fit reports its slack",
          "[urdf][oracle]") {
  std::size_t fits = 0, vertices = 0;
  for (const RobotCase& rc : AllRobots()) {
    const auto [n, v] = CheckFits(rc, 1);
    fits += n;
    vertices += v;
  }
  CHECK(fits == 22);
  INFO(vertices << " vertices");
  CHECK(vertices > 60000);
}

TEST_CASE("URDF REQ-URDF-2: a cover of up to 16 primitives per link holds every vertex and every cut point, exactly",
          "[urdf][oracle]") {
  // The three arms with mesh collision models (the dual iiwa's polytopes and
  // the Drake Panda's are the same meshes again).
  std::size_t fits = 0;
  for (const RobotCase& rc : AllRobots())
    if (rc.label == "iiwa14 primitive" || rc.label == "panda moveit" || rc.label == "ur10e") fits += CheckFits(rc, 16).first;
  CHECK(fits == 2 + 11 + 7);
}

namespace {

// Replays a scenario; the first cycle where the monitor's imminent pairs
// differ from the exact oracle's, or -1. `drop_after` (a negative control)
// drops the monitor's reports from that cycle on. A primitive moves when a
// robot or a movable object carries it; the others are static.
int FirstMismatch(const std::string& folder, const std::string& trace_file, std::size_t* cycles_with_pairs,
                  std::size_t* pairs, std::size_t* rows, int drop_after = -1, std::size_t* cross_robot = nullptr) {
  const std::string dir = std::string(OCTOGUARD_SOURCE_DIR) + "/scenarios/" + folder + "/";
  auto scene = LoadScene(dir + "scene.json");
  INFO((scene ? "" : scene.error().message));
  REQUIRE(scene);
  auto monitor = Monitor::Create(scene.value());
  REQUIRE(monitor);
  Monitor& m = monitor.value();
  auto trace = LoadTrace(dir + trace_file, m.JointNames(), m.MovableObjects());
  INFO((trace ? "" : trace.error().message));
  REQUIRE(trace);
  *rows = trace.value().rows();
  const Index& ix = m.index();
  std::unique_ptr<bool[]> moving(new bool[ix.NumPrimitives()]);
  for (int id = 0; id < ix.NumPrimitives(); ++id) {
    moving[id] = true;
    for (const SceneObject& o : scene.value().objects)
      if (o.name == m.PrimitiveName(id) && !o.movable) moving[id] = false;
  }
  const auto robot_of = [&](int id) { return m.PrimitiveName(id).substr(0, m.PrimitiveName(id).find('/')); };
  for (std::size_t t = 0; t < trace.value().rows(); ++t) {
    const CycleReport r = m.Step(trace.value().joints[t], {}, trace.value().time_s[t]);
    std::vector<std::pair<int, int>> reported;
    for (const MonitorEvent& e : r.events) {
      REQUIRE(e.kind == MonitorEventKind::kImminentCollision);  // no fault, no speed event in these traces
      if (drop_after < 0 || static_cast<int>(t) < drop_after) reported.emplace_back(e.a, e.b);
    }
    // The exact oracle decides every pair that a bounding-sphere test (plain
    // geometry, independent of the kernel, with a margin far above its
    // rounding) cannot show to be apart.
    std::vector<std::pair<int, int>> exact;
    const int n = ix.NumPrimitives();
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) {
        if ((!moving[a] && !moving[b]) || ix.IsCompatible(a, b)) continue;
        const Primitive &pa = ix.Shape(a), &pb = ix.Shape(b);
        const auto sphere = [](const Primitive& p, Vec3* c) {
          if (p.kind == CoreKind::kBox) {
            *c = p.a;
            return p.half.norm() + p.radius;
          }
          *c = 0.5 * (p.a + p.b);
          return 0.5 * (p.b - p.a).norm() + p.radius;
        };
        Vec3 ca, cb;
        const double ra = sphere(pa, &ca), rb = sphere(pb, &cb);
        if ((ca - cb).norm() > ra + rb + 1e-6) continue;  // certainly apart
        if (oracle::Within(pa, pb, 0.0)) exact.emplace_back(a, b);
      }
    std::sort(reported.begin(), reported.end());
    std::sort(exact.begin(), exact.end());
    if (reported != exact) return static_cast<int>(t);
    *cycles_with_pairs += !exact.empty();
    *pairs += exact.size();
    if (cross_robot) {
      bool cross = false;
      for (const auto& [a, b] : exact) cross = cross || (moving[a] && moving[b] && robot_of(a) != robot_of(b));
      *cross_robot += cross;
    }
  }
  return -1;
}

}  // namespace

TEST_CASE("URDF REQ-URDF-5: the dual-arm iiwa scenario's report matches the exact oracle at every cycle", "[urdf][oracle]") {
  std::size_t cycles_with_pairs = 0, pairs = 0, rows = 0;
  CHECK(FirstMismatch("dual_iiwa", "approach.csv", &cycles_with_pairs, &pairs, &rows) == -1);
  INFO(cycles_with_pairs << " of " << rows << " cycles with imminent pairs");
  // The arms do come within the buffer, and part again.
  CHECK(cycles_with_pairs > 100);
  CHECK(cycles_with_pairs < rows / 2);
  CHECK(pairs == cycles_with_pairs);  // one pair: the two link_7s
  // Negative control: a monitor that stops reporting at cycle 800 (inside the
  // approach) is caught there.
  std::size_t c2 = 0, p2 = 0, r2 = 0;
  CHECK(FirstMismatch("dual_iiwa", "approach.csv", &c2, &p2, &r2, 800) == 800);
}

TEST_CASE("URDF REQ-URDF-5: the whole-arm showcase scenes match the exact oracle at every cycle", "[urdf][oracle]") {
  // Two iiwa14 arms (the primitive collision model, every link) sharing a
  // table; a Panda (MoveIt's description and SRDF) and a UR10e sharing a
  // table with boxes on it. Each trace is made by octoguard interpolate from
  // its waypoints; the arms come within the buffer of each other and part.
  for (const char* folder : {"two_iiwa", "panda_ur10e"}) {
    CAPTURE(folder);
    std::size_t cycles_with_pairs = 0, pairs = 0, rows = 0, cross = 0;
    CHECK(FirstMismatch(folder, "shared.csv", &cycles_with_pairs, &pairs, &rows, -1, &cross) == -1);
    INFO(cycles_with_pairs << " of " << rows << " cycles with imminent pairs, " << cross << " between the two robots");
    CHECK(cross > 40);       // the robots come within the buffer of each other
    CHECK(cross < rows / 4);  // and part again
    CHECK(pairs > cycles_with_pairs);  // whole arms: several pairs at once
    // Negative control: a monitor that stops reporting halfway is caught at
    // the first cycle with a pair after that.
    std::size_t c2 = 0, p2 = 0, r2 = 0;
    const int drop = static_cast<int>(rows / 2);
    const int at = FirstMismatch(folder, "shared.csv", &c2, &p2, &r2, drop);
    CHECK(at >= drop);
  }
}
