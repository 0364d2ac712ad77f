// URDF/SRDF import (REQ-URDF-1, 3, 4): every robot of scenarios/robots
// imports; its forward kinematics matches a second, independent evaluation of
// the URDF chain (tinyxml2 and 4x4 matrices, written here) to 1e-12 m; no
// mesh vertex is dropped; the scene route ("urdf" key) and `octoguard
// import` give the same robot; bad input is refused with the file, the
// element and the line. The exact-oracle checks are in urdf_oracle_test.cpp.
#include <tinyxml2.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#ifdef OCTOGUARD_HAVE_CONSOLE_BRIDGE
#include <console_bridge/console.h>
#endif
#include "octoguard/core/monitor.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/urdf.h"
#include "urdf/mesh.h"  // src/io: the fit itself
#include "urdf_support.h"

using namespace octoguard;
using namespace octoguard::test;
namespace fs = std::filesystem;

namespace {

// --- The independent evaluation: tinyxml2 and 4x4 matrices. ---
using M4 = Eigen::Matrix4d;

Vec3 Triple(const tinyxml2::XMLElement* e, const char* attr, Vec3 def) {
  if (!e || !e->Attribute(attr)) return def;
  std::istringstream in(e->Attribute(attr));
  in >> def.x() >> def.y() >> def.z();
  return def;
}

M4 Origin(const tinyxml2::XMLElement* parent) {
  const tinyxml2::XMLElement* o = parent->FirstChildElement("origin");
  const Vec3 xyz = Triple(o, "xyz", Vec3::Zero()), rpy = Triple(o, "rpy", Vec3::Zero());
  const auto rot = [](int axis, double a) {
    M4 m = M4::Identity();
    const double c = std::cos(a), s = std::sin(a);
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    m(u, u) = c;
    m(u, v) = -s;
    m(v, u) = s;
    m(v, v) = c;
    return m;
  };
  M4 t = M4::Identity();
  t.block<3, 1>(0, 3) = xyz;
  return t * rot(2, rpy.z()) * rot(1, rpy.y()) * rot(0, rpy.x());
}

struct RefJoint {
  std::string name, type, parent;
  M4 origin;
  Vec3 axis;
  double lower = -M_PI, upper = M_PI;
};

struct RefModel {
  std::map<std::string, RefJoint> by_child;  // the joint above each link
  std::vector<std::string> links;
  std::map<std::string, std::vector<std::pair<M4, double>>> spheres;  // link -> (origin, radius)
};

RefModel ReadRef(const std::string& path) {
  tinyxml2::XMLDocument doc;
  REQUIRE(doc.LoadFile(path.c_str()) == tinyxml2::XML_SUCCESS);
  RefModel m;
  for (const tinyxml2::XMLElement* e = doc.RootElement()->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    if (tag == "link") {
      m.links.push_back(e->Attribute("name"));
      for (const tinyxml2::XMLElement* c = e->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision")) {
        const tinyxml2::XMLElement* s = c->FirstChildElement("geometry")->FirstChildElement("sphere");
        if (s) m.spheres[m.links.back()].emplace_back(Origin(c), s->DoubleAttribute("radius"));
      }
    } else if (tag == "joint") {
      RefJoint j;
      j.name = e->Attribute("name");
      j.type = e->Attribute("type");
      j.parent = e->FirstChildElement("parent")->Attribute("link");
      j.origin = Origin(e);
      j.axis = Triple(e->FirstChildElement("axis"), "xyz", Vec3(1, 0, 0));
      if (const tinyxml2::XMLElement* l = e->FirstChildElement("limit")) {
        j.lower = l->DoubleAttribute("lower", -M_PI);
        j.upper = l->DoubleAttribute("upper", M_PI);
      }
      if (j.type == "continuous") j.lower = -M_PI, j.upper = M_PI;
      m.by_child[e->FirstChildElement("child")->Attribute("link")] = j;
    }
  }
  return m;
}

M4 RefPose(const RefModel& m, const std::string& link, const std::map<std::string, double>& q) {
  const auto it = m.by_child.find(link);
  if (it == m.by_child.end()) return M4::Identity();  // the root
  const RefJoint& j = it->second;
  M4 motion = M4::Identity();
  if (j.type == "revolute" || j.type == "continuous") {
    motion.block<3, 3>(0, 0) = Eigen::AngleAxisd(q.at(j.name), j.axis.normalized()).toRotationMatrix();
  } else if (j.type == "prismatic") {
    motion.block<3, 1>(0, 3) = q.at(j.name) * j.axis.normalized();
  }
  return RefPose(m, j.parent, q) * j.origin * motion;
}

// Writes test inputs into dir (made if missing); returns each file's path.
auto FileWriter(const fs::path& dir) {
  fs::create_directories(dir);
  return [dir](const std::string& name, const std::string& text) {
    const std::string p = (dir / name).string();
    std::ofstream(p) << text;
    return p;
  };
}

}  // namespace

TEST_CASE("URDF REQ-URDF-1: every robot of scenarios/robots imports, with the expected links, joints and primitives",
          "[urdf]") {
  for (const RobotCase& rc : AllRobots()) {
    INFO(rc.label);
    const UrdfRobot r = Import(rc);
    CHECK(r.robot.links.size() == rc.links);
    CHECK(r.robot.joints.size() == rc.joints);
    std::size_t prims = 0;
    for (const LinkSpec& l : r.robot.links) prims += l.primitives.size();
    CHECK(prims == rc.primitives);
    CHECK(r.fits.size() == rc.meshes);
    // A monitor takes it: the scene is well formed (limits, tree order).
    Scene s;
    s.robots.push_back(r.robot);
    s.compatible = r.compatible;
    auto m = Monitor::Create(s);
    INFO((m ? "" : m.error().message));
    CHECK(m);
  }
}

TEST_CASE("URDF REQ-URDF-1: forward kinematics matches an independent evaluation of the URDF chain to 1e-12 m",
          "[urdf]") {
  std::mt19937_64 rng(20261216);
  for (const RobotCase& rc : AllRobots()) {
    INFO(rc.label);
    const UrdfRobot r = Import(rc);
    const RefModel ref = ReadRef(rc.urdf);
    REQUIRE(r.frames.size() == ref.links.size());  // every URDF link has a frame
    std::vector<Pose> X_WL(r.robot.links.size());
    double worst = 0;
    for (int sample = 0; sample < 50; ++sample) {
      std::map<std::string, double> q;
      for (const auto& [child, j] : ref.by_child)
        q[j.name] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng);
      std::vector<double> qi;
      for (const JointSpec& js : r.robot.joints) qi.push_back(q.at(js.name));
      Forward(r.robot, qi, X_WL);
      for (const UrdfLinkFrame& f : r.frames) {
        const Pose X = X_WL[f.link] * f.X_LU;
        const M4 R = RefPose(ref, f.urdf_link, q);
        worst = std::max(worst, (X.matrix() - R).cwiseAbs().maxCoeff());
      }
      // Every URDF sphere is an imported sphere at the same place.
      for (const auto& [link, spheres] : ref.spheres)
        for (const auto& [origin, radius] : spheres) {
          const Vec3 c = (RefPose(ref, link, q) * origin).block<3, 1>(0, 3);
          double best = INFINITY;
          for (std::size_t l = 0; l < r.robot.links.size(); ++l)
            for (const LinkPrimitive& p : r.robot.links[l].primitives)
              if (p.shape_L.kind == CoreKind::kPoint && p.shape_L.radius == radius)
                best = std::min(best, (Transformed(p.shape_L, X_WL[l]).a - c).norm());
          worst = std::max(worst, best);
        }
    }
    INFO("largest difference " << worst);
    CHECK(worst <= 1e-12);
  }
}


TEST_CASE("URDF REQ-URDF-2: no vertex of the mesh files is dropped (triangle counts read independently)", "[urdf]") {
  // Binary STL: an 80-byte header and a 32-bit triangle count; OBJ: "f" lines.
  const auto triangles = [](const std::string& file) -> std::size_t {
    std::ifstream in(file, std::ios::binary);
    if (file.size() > 4 && file.substr(file.size() - 4) == ".stl") {
      char header[84];
      in.read(header, 84);
      std::uint32_t n = 0;
      std::memcpy(&n, header + 80, 4);
      return n;
    }
    std::size_t n = 0;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("f ", 0) != 0) continue;
      std::istringstream ls(line.substr(2));
      std::size_t corners = 0;
      for (std::string w; ls >> w;) ++corners;
      n += corners - 2;  // a polygon of k corners is k - 2 triangles
    }
    return n;
  };
  for (const RobotCase& rc : AllRobots())
    for (const MeshFit& f : Import(rc).fits) {
      INFO(f.file);
      CHECK(f.vertices == 3 * triangles(f.file));
    }
}

TEST_CASE("URDF REQ-URDF-3: the scene's \"urdf\" robot and `octoguard import`'s written scene are the same robot",
          "[urdf]") {
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_test";
  fs::create_directories(dir);
  const std::string scene_json = (dir / "panda_urdf.json").string();
  std::ofstream(scene_json) << R"({"workspace": {"origin_m": [-4, -4, -4], "edge_m": 8}, "timing": {"cycle_s": 0.01},
    "robots": [{"urdf": ")" << kPandaMoveit << R"(panda_description/urdf/panda.urdf", "srdf": ")" << kPandaSrdf
                            << R"(", "packages": {"moveit_resources_panda_description": ")" << kPandaMoveit
                            << R"(panda_description"}, "name": "arm", "base": {"xyz_m": [0.5, 0, 0]}}]})";
  auto a = LoadScene(scene_json);
  INFO((a ? "" : a.error().message));
  REQUIRE(a);
  const std::string written = (dir / "panda_written.json").string();
  std::ofstream(written) << WriteScene(a.value());
  auto b = LoadScene(written);
  INFO((b ? "" : b.error().message));
  REQUIRE(b);
  const RobotSpec& ra = a.value().robots.at(0);
  const RobotSpec& rb = b.value().robots.at(0);
  REQUIRE(ra.links.size() == rb.links.size());
  REQUIRE(ra.joints.size() == rb.joints.size());
  CHECK(a.value().compatible == b.value().compatible);
  CHECK(a.value().compatible.size() > 30);  // the SRDF's pairs
  // Joint by joint the same fields, a serial chain's parent marked -1 in
  // both (found by mutation analysis: the import naming the previous link
  // by its index instead survived, as every reader resolves either form).
  for (std::size_t j = 0; j < ra.joints.size(); ++j) {
    INFO("joint " << ra.joints[j].name);
    CHECK(ra.joints[j].name == rb.joints[j].name);
    CHECK(ra.joints[j].parent_link == rb.joints[j].parent_link);
    CHECK(ra.joints[j].parent_link == (ra.joints[j].name == "panda_finger_joint2" ? 7 : -1));  // the hand
    CHECK(ra.joints[j].type == rb.joints[j].type);
  }
  std::mt19937_64 rng(7);
  std::vector<Pose> xa(ra.links.size()), xb(rb.links.size());
  double worst = 0;
  for (int k = 0; k < 20; ++k) {
    std::vector<double> q;
    for (const JointSpec& j : ra.joints) q.push_back(std::uniform_real_distribution<double>(j.lower, j.upper)(rng));
    Forward(ra, q, xa);
    Forward(rb, q, xb);
    for (std::size_t l = 0; l < ra.links.size(); ++l) {
      REQUIRE(ra.links[l].primitives.size() == rb.links[l].primitives.size());
      for (std::size_t p = 0; p < ra.links[l].primitives.size(); ++p) {
        CHECK(ra.links[l].primitives[p].name == rb.links[l].primitives[p].name);
        const Primitive pa = Transformed(ra.links[l].primitives[p].shape_L, xa[l]);
        const Primitive pb = Transformed(rb.links[l].primitives[p].shape_L, xb[l]);
        worst = std::max({worst, (pa.a - pb.a).norm(), (pa.b - pb.b).norm(), (pa.R - pb.R).cwiseAbs().maxCoeff(),
                          std::abs(pa.radius - pb.radius)});
      }
    }
  }
  CHECK(worst <= 1e-12);
}

// A scene's "urdf" robot asks for a cover with fit_max_primitives and
// fit_slack_m: the same robot as ImportUrdf with those options, a link's
// parts named after it (_p1, _p2, ...), every part of one link compatible
// with the others (one link), and the SRDF's pairs spread to every part.
// Bad values are located errors.
TEST_CASE("URDF REQ-URDF-2: a scene's urdf robot takes the cover's options, and its parts keep the link's compatibility",
          "[urdf]") {
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_test";
  fs::create_directories(dir);
  const auto scene = [&](const std::string& extra) {
    const std::string path = (dir / "panda_cover.json").string();
    std::ofstream(path) << R"({"workspace": {"origin_m": [-4, -4, -4], "edge_m": 8}, "timing": {"cycle_s": 0.01},
      "robots": [{"urdf": ")" << kPandaMoveit << R"(panda_description/urdf/panda.urdf", "srdf": ")" << kPandaSrdf
                            << R"(", "packages": {"moveit_resources_panda_description": ")" << kPandaMoveit
                            << R"(panda_description"}, "name": "arm")" << extra << "}]}";
    return LoadScene(path);
  };
  auto single = scene("");
  auto cover = scene(R"(, "fit_max_primitives": 4, "fit_slack_m": 0.005)");
  INFO((cover ? "" : cover.error().message));
  REQUIRE(single);
  REQUIRE(cover);
  const RobotSpec& rs = single.value().robots.at(0);
  const RobotSpec& rc = cover.value().robots.at(0);
  std::size_t ns = 0, nc = 0;
  for (std::size_t l = 0; l < rc.links.size(); ++l) {
    ns += rs.links[l].primitives.size();
    nc += rc.links[l].primitives.size();
    CHECK(rc.links[l].primitives.size() <= 4 * std::max<std::size_t>(1, rs.links[l].primitives.size()));
  }
  CHECK(nc > ns);
  CHECK(rc.links[1].primitives.at(0).name == "arm/panda_link1/panda_link1_p1");
  CHECK(rc.links[1].primitives.at(1).name == "arm/panda_link1/panda_link1_p2");
  // Each mesh's note names its fit: one primitive by its shape and name, a
  // cover by its count and its first and last parts (found by the mutation
  // run on ae5dfe7: no test read these notes).
  const auto noted = [](const Scene& sc, const std::string& pattern) {
    const std::regex rx(pattern);
    return std::any_of(sc.notes.begin(), sc.notes.end(), [&](const std::string& n) { return std::regex_search(n, rx); });
  };
  CHECK(noted(single.value(), R"(^arm: mesh \S*link1\.\w+ \(\d+ vertices\) -> (capsule|box|sphere) arm/panda_link1, slack )"));
  const std::string parts = std::to_string(rc.links[1].primitives.size());
  CHECK(noted(cover.value(), "^arm: mesh \\S*link1\\.\\w+ \\(\\d+ vertices\\) -> " + parts +
                                 " primitives arm/panda_link1/panda_link1_p1 \\.\\. arm/panda_link1/panda_link1_p" + parts + ", slack "));
  // The SRDF disables link1 against link3 (panda.srdf): every part of one
  // against every part of the other is a compatible pair.
  const auto& comp = cover.value().compatible;
  std::size_t l1l3 = 0;
  for (const auto& [a, b] : comp)
    l1l3 += a.rfind("arm/panda_link1/", 0) == 0 && b.rfind("arm/panda_link3/", 0) == 0;
  CHECK(l1l3 == rc.links[1].primitives.size() * rc.links[3].primitives.size());
  // A monitor of the cover: no two parts of one link warn (the kernel's own
  // rule for one link).
  auto m = Monitor::Create(cover.value());
  INFO((m ? "" : m.error().message));
  REQUIRE(m);
  std::vector<double> home(rc.joints.size(), 0.0);
  home[3] = -1.5;  // panda_joint4's range excludes 0
  home[5] = 1.5;
  Monitor& mon = m.value();
  const CycleReport r = mon.Step(home);
  std::size_t imminent = 0;
  for (const MonitorEvent& e : r.events) {
    if (e.kind != MonitorEventKind::kImminentCollision) continue;
    const std::string a(mon.PrimitiveName(e.a)), b(mon.PrimitiveName(e.b));
    INFO(a << " <-> " << b);
    CHECK(a.substr(0, a.rfind('/')) != b.substr(0, b.rfind('/')));
    ++imminent;
  }
  INFO(imminent << " imminent pairs at this pose");
  CHECK(imminent <= r.counters.prim_prim_tests);  // each one a pair the narrow phase tested
  auto bad = scene(R"(, "fit_slack_m": -0.01)");
  REQUIRE_FALSE(bad);
  CHECK_THAT(bad.error().message, Catch::Contains("robots[0].fit_slack_m"));
  auto bad2 = scene(R"(, "fit_max_primitives": 0)");
  REQUIRE_FALSE(bad2);
  CHECK_THAT(bad2.error().message, Catch::Contains("robots[0].fit_max_primitives"));
  // The scene's slack target is the import's (found by the mutation run on
  // ae5dfe7: dropping it left the default 0.01 m, and no test told): a
  // looser 0.05 m makes the cover ImportUrdf makes with it, of fewer parts
  // than 0.005 m's.
  auto loose = scene(R"(, "fit_max_primitives": 4, "fit_slack_m": 0.05)");
  INFO((loose ? "" : loose.error().message));
  REQUIRE(loose);
  UrdfOptions o;
  o.robot_name = "arm";
  o.srdf = kPandaSrdf;
  o.packages = {{"moveit_resources_panda_description", kPandaMoveit + "panda_description"}};
  o.fit_max_primitives = 4;
  o.fit_slack_m = 0.05;
  auto direct = ImportUrdf(kPandaMoveit + "panda_description/urdf/panda.urdf", o);
  INFO((direct ? "" : direct.error().message));
  REQUIRE(direct);
  const RobotSpec& rl = loose.value().robots.at(0);
  REQUIRE(rl.links.size() == direct.value().robot.links.size());
  std::size_t nl = 0;
  for (std::size_t l = 0; l < rl.links.size(); ++l) {
    REQUIRE(rl.links[l].primitives.size() == direct.value().robot.links[l].primitives.size());
    for (std::size_t p = 0; p < rl.links[l].primitives.size(); ++p)
      CHECK(rl.links[l].primitives[p].shape_L.radius == direct.value().robot.links[l].primitives[p].shape_L.radius);
    nl += rl.links[l].primitives.size();
  }
  CHECK(nl < nc);
}

#ifdef OCTOGUARD_HAVE_CONSOLE_BRIDGE
// The import captures urdfdom's messages with its own console_bridge handler
// and restores the one it found. Found by mutation analysis (urdf.cpp:
// dropping restorePreviousOutputHandler survived: the process's handler
// would have pointed at the import's capture, a dead local, afterwards).
TEST_CASE("URDF REQ-URDF-4: an import leaves urdfdom's log handler as it found it", "[urdf]") {
  console_bridge::OutputHandler* const before = console_bridge::getOutputHandler();
  REQUIRE(before != nullptr);
  for (const RobotCase& rc : AllRobots())
    if (rc.label == "panda moveit") (void)Import(rc);
  CHECK(console_bridge::getOutputHandler() == before);
  // And after a URDF that urdfdom itself refuses (a joint without a type).
  auto bad = ImportUrdfText(R"(<robot name="r"><link name="a"/><link name="b"/>)"
                            R"(<joint name="j"><parent link="a"/><child link="b"/></joint></robot>)",
                            "bad.urdf", UrdfOptions{});
  CHECK_FALSE(bad);
  CHECK(console_bridge::getOutputHandler() == before);
}
#endif

// urdfdom's refusal is reported with what urdfdom said: its warnings and
// errors, joined in order, and not its debug chatter. urdfdom 3 logs an
// undefined visual material as a warning (and goes on), then a joint limit
// without an effort as an error (and refuses). Found by mutation analysis (urdf.cpp: the capture's
// level test as > instead of >=, and the capture never installed, survived).
TEST_CASE("URDF REQ-URDF-4: urdfdom's refusal carries its warnings and errors, not its debug messages", "[urdf]") {
  auto r = ImportUrdfText(R"(<robot name="r"><link name="a"><visual><geometry><sphere radius="0.1"/></geometry>)"
                          R"(<material name="nowhere"/></visual></link><link name="b"/>)"
                          R"(<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>)"
                          R"(<limit lower="-1" upper="1" velocity="1"/></joint></robot>)",
                          "no_effort.urdf", UrdfOptions{});
  REQUIRE_FALSE(r);
  const std::string& m = r.error().message;
  INFO(m);
  CHECK(m.rfind("no_effort.urdf: urdfdom refused the URDF: ", 0) == 0);
  const std::size_t warn = m.find("material 'nowhere' undefined");
  const std::size_t error = m.find("joint limit: no effort");
  CHECK(warn != std::string::npos);
  CHECK(error != std::string::npos);
  CHECK(warn < error);
  CHECK(m.find("no reason given") == std::string::npos);
  CHECK(m.find("successfully added") == std::string::npos);  // urdfdom's debug level
}

TEST_CASE("URDF REQ-URDF-4: bad input is refused with the file, the element and the line, nothing half-loaded", "[urdf]") {
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_test";
  const auto write = FileWriter(dir);
  const std::string head = "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n";
  const std::string links =
      "<link name=\"a\"/>\n<link name=\"b\"><collision><geometry><sphere radius=\"0.1\"/></geometry></collision></link>\n";
  const std::string joint =
      "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/>"
      "<limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>\n";
  struct Bad {
    std::string name, text, expect;
  };
  const std::vector<Bad> bad = {
      {"malformed.urdf", head + "<link name=\"a\">\n</robot>\n", "malformed.urdf:3: malformed XML"},
      // Line 1 is a line like any other; an error with no line (an empty
      // document) names none, not ":0". Found by the full mutation run of
      // the file formats on 91f96b5 (Line()'s `line > 0` as `>= 0`, `> 1`).
      {"one_line.urdf", "<robot name=\"r\"><link/></robot>\n", "one_line.urdf:1: <link> without a name"},
      {"empty.urdf", "", "empty.urdf: malformed XML"},
      {"missing_mesh.urdf",
       head + "<link name=\"a\"/>\n<link name=\"b\">\n<collision><geometry><mesh filename=\"nope.stl\"/></geometry></collision></link>\n" +
           joint + "</robot>\n",
       "missing_mesh.urdf:5: link \"b\", <collision> 0: \"nope.stl\": no such file"},
      {"missing_parent.urdf",
       head + links +
           "<joint name=\"j\" type=\"revolute\"><parent link=\"zz\"/><child link=\"b\"/><limit velocity=\"1\"/></joint>\n</robot>\n",
       "missing_parent.urdf:5: joint \"j\": its parent link \"zz\" is not defined"},
      {"loop.urdf",
       head + links + joint +
           "<joint name=\"k\" type=\"revolute\"><parent link=\"b\"/><child link=\"a\"/><limit velocity=\"1\"/></joint>\n</robot>\n",
       "loop.urdf: the joints form a kinematic loop (joint \"k\" (line 6), joint \"j\" (line 5))"},
      // A loop beside the tree, not through its root: found walking up from
      // b, and named from the link where the walk passed the number of links
      // (found by mutation analysis: the walk's count started at 1 named the
      // loop from b, and survived).
      {"side_loop.urdf",
       head + "<link name=\"r\"/>\n<link name=\"a\"/>\n<link name=\"b\"/>\n<link name=\"c\"/>\n" +
           "<joint name=\"j\" type=\"revolute\"><parent link=\"r\"/><child link=\"a\"/><limit velocity=\"1\"/></joint>\n" +
           "<joint name=\"jb\" type=\"revolute\"><parent link=\"c\"/><child link=\"b\"/><limit velocity=\"1\"/></joint>\n" +
           "<joint name=\"jc\" type=\"revolute\"><parent link=\"b\"/><child link=\"c\"/><limit velocity=\"1\"/></joint>\n</robot>\n",
       "side_loop.urdf: the joints form a kinematic loop (joint \"jc\" (line 9), joint \"jb\" (line 8))"},
      {"nan_origin.urdf",
       head + links +
           "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>\n<origin xyz=\"0 nan 0\"/>"
           "<limit velocity=\"1\"/></joint>\n</robot>\n",
       "nan_origin.urdf:6: joint \"j\", <origin>: xyz and rpy must be three finite numbers"},
      {"negative_radius.urdf",
       head + "<link name=\"a\"/>\n<link name=\"b\">\n<collision><geometry><sphere radius=\"-0.1\"/></geometry></collision></link>\n" +
           joint + "</robot>\n",
       "negative_radius.urdf:5: link \"b\", <collision>: <sphere> radius must be a positive number"},
      {"floating.urdf",
       head + links + "<joint name=\"j\" type=\"floating\"><parent link=\"a\"/><child link=\"b\"/></joint>\n</robot>\n",
       "floating.urdf:5: joint \"j\": floating joints are not supported"},
      {"unknown_geometry.urdf",
       head + "<link name=\"a\">\n<collision><geometry><cone radius=\"1\"/></geometry></collision></link>\n</robot>\n",
       "unknown_geometry.urdf:4: link \"a\", <collision>: unknown geometry <cone>"},
      {"bad_utf8.urdf",  // a fuzz finding (fuzz/corpus/urdf/a2961b28...): the name could not be written as a scene
       head + links +
           "<joint name=\"j\x96\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><limit lower=\"-1\" upper=\"1\" "
           "velocity=\"1\" effort=\"1\"/></joint>\n</robot>\n",
       "bad_utf8.urdf:5: joint \"j\x96\": a name must be valid UTF-8"},
      {"far_sphere.urdf",  // a fuzz finding (fuzz/corpus/urdf/41122bf3...): written as a scene, it did not read back
       head + "<link name=\"a\"/>\n<link name=\"b\">\n<collision><origin xyz=\"0 8502 0\"/><geometry><sphere radius=\"0.1\"/>"
              "</geometry></collision></link>\n" + joint + "</robot>\n",
       "far_sphere.urdf:5: link \"b\", <collision> 0: the shape reaches more than 100 m from its link's frame"},
      {"long_link.urdf",  // the error names the link's own line ('/' is escaped now, a name too long is not)
       head + "<link name=\"a\"/>\n<link name=\"" + std::string(300, 'c') +
           "\"><collision><geometry><sphere radius=\"0.1\"/></geometry></collision></link>\n" +
           "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"" + std::string(300, 'c') +
           "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>\n</robot>\n",
       "long_link.urdf:4: link \"" + std::string(300, 'c') + "\": a name is at most 256 bytes"},
      // Each half of <parent link=...> and <child link=...> missing alone (found by
      // mutation analysis: an `||` of the test made `&&` survived).
      {"no_parent.urdf", head + links + "<joint name=\"j\" type=\"fixed\"><child link=\"b\"/></joint>\n</robot>\n",
       "no_parent.urdf:5: joint \"j\" needs <parent link=...> and <child link=...>"},
      {"parent_without_link.urdf",
       head + links + "<joint name=\"j\" type=\"fixed\"><parent/><child link=\"b\"/></joint>\n</robot>\n",
       "parent_without_link.urdf:5: joint \"j\" needs <parent link=...> and <child link=...>"},
      {"no_child.urdf", head + links + "<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/></joint>\n</robot>\n",
       "no_child.urdf:5: joint \"j\" needs <parent link=...> and <child link=...>"},
      {"child_without_link.urdf",
       head + links + "<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child/></joint>\n</robot>\n",
       "child_without_link.urdf:5: joint \"j\" needs <parent link=...> and <child link=...>"},
      // A word and a number past the double's range in an origin: std::stod
      // throws, and the throw is a refusal, not a zero (found by the mutation
      // run: no test gave an origin a word, so `return false` in ParseTriple's
      // catch made `return true` survived).
      {"word_in_origin.urdf",
       head + links +
           "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>\n<origin xyz=\"0 zz 0\"/>"
           "<limit velocity=\"1\"/></joint>\n</robot>\n",
       "word_in_origin.urdf:6: joint \"j\", <origin>: xyz and rpy must be three finite numbers each"},
      {"huge_in_origin.urdf",
       head + links +
           "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>\n<origin rpy=\"0 0 1e999\"/>"
           "<limit velocity=\"1\"/></joint>\n</robot>\n",
       "huge_in_origin.urdf:6: joint \"j\", <origin>: xyz and rpy must be three finite numbers each"},
      // Two links without a parent: the error names the first two roots, each
      // once (found by the mutation run: no test had two roots).
      {"two_roots.urdf", head + links + "<link name=\"c\"/>\n" + joint + "</robot>\n",
       "two_roots.urdf: 2 links have no parent (\"a\", \"c\"...): a URDF has one root"},
  };
  for (const Bad& b : bad) {
    INFO(b.name);
    auto r = ImportUrdf(write(b.name, b.text), {});
    REQUIRE_FALSE(r);
    INFO(r.error().message);
    CHECK(r.error().message.find(b.expect) != std::string::npos);
  }
  // The same robot without the fault imports (the cases differ from it in one place).
  auto good = ImportUrdf(write("good.urdf", head + links + joint + "</robot>\n"), {});
  INFO((good ? "" : good.error().message));
  REQUIRE(good);
  CHECK(good.value().robot.joints.size() == 1);
  // A huge axis (a fuzz finding: its norm overflowed and the axis became zero) is a direction like any other.
  auto huge = ImportUrdf(write("huge_axis.urdf", head + links +
                                                     "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>"
                                                     "<axis xyz=\"1e308 1e308 0\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" "
                                                     "effort=\"1\"/></joint>\n</robot>\n"),
                         {});
  INFO((huge ? "" : huge.error().message));
  REQUIRE(huge);
  CHECK((huge.value().robot.joints[0].axis_J - Vec3(1, 1, 0).normalized()).norm() < 1e-15);
  // An SRDF naming links the URDF lacks: an error naming every one of them.
  const std::string srdf = write("bad.srdf", "<robot name=\"r\">\n<disable_collisions link1=\"a\" link2=\"q1\"/>\n"
                                             "<disable_collisions link1=\"q2\" link2=\"b\"/>\n</robot>\n");
  UrdfOptions o;
  o.srdf = srdf;
  auto s = ImportUrdf(write("good2.urdf", head + links + joint + "</robot>\n"), o);
  REQUIRE_FALSE(s);
  INFO(s.error().message);
  CHECK(s.error().message.find("\"q1\" (line 2), \"q2\" (line 3)") != std::string::npos);
  // A scene naming a URDF that fails: the scene file, the JSON path and the URDF's own message.
  const std::string scene = write("scene.json", "{\"workspace\": {\"origin_m\": [-4,-4,-4], \"edge_m\": 8}, \"timing\": "
                                                "{\"cycle_s\": 0.01},\n \"robots\": [{\"urdf\": \"loop.urdf\"}]}");
  auto sc = LoadScene(scene);
  REQUIRE_FALSE(sc);
  INFO(sc.error().message);
  CHECK(sc.error().message.find("scene.json: robots[0].urdf (line 2)") != std::string::npos);
  CHECK(sc.error().message.find("kinematic loop") != std::string::npos);
}

// Found by MC/DC: each condition of the reader's checks decides the result
// on its own. Every case differs from the good robot in one place, and the
// error must be the check's own message (not urdfdom's, not another check's).
TEST_CASE("URDF REQ-URDF-4: each condition of each size, limit, origin and SRDF check refuses alone", "[urdf]") {
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_test_mcdc";
  const auto write = FileWriter(dir);
  const std::string head = "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n<link name=\"a\"/>\n";
  const auto link_b = [](const std::string& collision) {
    return "<link name=\"b\"><collision>" + collision + "</collision></link>\n";
  };
  const std::string sphere = "<geometry><sphere radius=\"0.1\"/></geometry>";
  const auto joint = [](const std::string& type, const std::string& inner) {
    return "<joint name=\"j\" type=\"" + type + "\"><parent link=\"a\"/><child link=\"b\"/>" + inner + "</joint>\n";
  };
  const std::string axis = "<axis xyz=\"0 0 1\"/>";
  const auto limit = [](const std::string& lower, const std::string& upper, const std::string& velocity) {
    return "<limit lower=\"" + lower + "\" upper=\"" + upper + "\" velocity=\"" + velocity + "\" effort=\"1\"/>";
  };
  const std::string good_joint = joint("revolute", axis + limit("-1", "1", "1"));
  const auto robot = [&](const std::string& collision, const std::string& j) {
    return head + link_b(collision) + j + "</robot>\n";
  };
  struct Bad {
    std::string name, text, expect;
  };
  const std::string sizes = "must be a positive number of metres up to 100";
  const std::string box = "<box> size must be three numbers of metres in [0, 100]";
  const std::string corigin = "<origin> xyz and rpy must be three finite numbers each";
  const std::string jorigin = "<origin>: xyz and rpy must be three finite numbers each";
  const std::string lim = "must be finite, ordered and within";
  const std::vector<Bad> bad = {
      {"radius_inf", robot("<geometry><sphere radius=\"inf\"/></geometry>", good_joint), sizes},
      {"radius_zero", robot("<geometry><sphere radius=\"0\"/></geometry>", good_joint), sizes},
      {"radius_large", robot("<geometry><sphere radius=\"200\"/></geometry>", good_joint), sizes},
      {"length_large", robot("<geometry><cylinder radius=\"0.1\" length=\"101\"/></geometry>", good_joint), sizes},
      {"box_two", robot("<geometry><box size=\"1 2\"/></geometry>", good_joint), box},
      {"box_inf", robot("<geometry><box size=\"1 inf 1\"/></geometry>", good_joint), box},
      {"box_negative", robot("<geometry><box size=\"1 -1 1\"/></geometry>", good_joint), box},
      {"box_large", robot("<geometry><box size=\"1 200 1\"/></geometry>", good_joint), box},
      {"origin_xyz_two", robot("<origin xyz=\"1 2\"/>" + sphere, good_joint), corigin},
      {"origin_xyz_four", robot("<origin xyz=\"1 2 3 4\"/>" + sphere, good_joint), corigin},
      {"origin_rpy_two", robot("<origin rpy=\"1 2\"/>" + sphere, good_joint), corigin},
      {"origin_xyz_nan", robot("<origin xyz=\"0 nan 0\"/>" + sphere, good_joint), corigin},
      {"origin_rpy_nan", robot("<origin rpy=\"0 nan 0\"/>" + sphere, good_joint), corigin},
      // Drake's capsule: its radius and length are sizes like any other, and
      // it needs both.
      {"capsule_radius_zero", robot("<geometry><capsule radius=\"0\" length=\"0.5\"/></geometry>", good_joint), sizes},
      {"capsule_length_zero", robot("<geometry><capsule radius=\"0.1\" length=\"0\"/></geometry>", good_joint), sizes},
      {"capsule_no_radius", robot("<geometry><capsule length=\"0.5\"/></geometry>", good_joint),
       "<capsule> needs a positive radius and a length"},
      {"capsule_no_length", robot("<geometry><capsule radius=\"0.1\"/></geometry>", good_joint),
       "<capsule> needs a positive radius and a length"},
      {"capsule_xyz_two", robot("<origin xyz=\"1 2\"/><geometry><capsule radius=\"0.1\" length=\"0.5\"/></geometry>", good_joint),
       "<origin> needs three numbers in xyz and rpy"},
      {"capsule_rpy_two", robot("<origin rpy=\"1 2\"/><geometry><capsule radius=\"0.1\" length=\"0.5\"/></geometry>", good_joint),
       "<origin> needs three numbers in xyz and rpy"},
      // A number with a word after it, first or last: all three must be
      // whole numbers (found by mutation analysis: reading from the second,
      // or taking a part-read word, survived).
      {"capsule_xyz_word", robot("<origin xyz=\"1x 0 0\"/><geometry><capsule radius=\"0.1\" length=\"0.5\"/></geometry>", good_joint),
       "<origin> needs three numbers in xyz and rpy"},
      {"capsule_rpy_tail", robot("<origin rpy=\"0 0 1rad\"/><geometry><capsule radius=\"0.1\" length=\"0.5\"/></geometry>", good_joint),
       "<origin> needs three numbers in xyz and rpy"},
      {"origin_xyz_word", robot("<origin xyz=\"0.1m 0 0\"/>" + sphere, good_joint), corigin},
      {"joint_xyz_word", robot(sphere, joint("revolute", "<origin xyz=\"1x 0 0\"/>" + axis + limit("-1", "1", "1"))), jorigin},
      {"box_word", robot("<geometry><box size=\"1cm 1 1\"/></geometry>", good_joint), box},
      {"joint_xyz_two", robot(sphere, joint("revolute", "<origin xyz=\"1 2\"/>" + axis + limit("-1", "1", "1"))), jorigin},
      {"joint_rpy_two", robot(sphere, joint("revolute", "<origin rpy=\"1 2\"/>" + axis + limit("-1", "1", "1"))), jorigin},
      {"joint_rpy_nan", robot(sphere, joint("revolute", "<origin rpy=\"0 nan 0\"/>" + axis + limit("-1", "1", "1"))), jorigin},
      {"lower_beyond", robot(sphere, joint("revolute", axis + limit("-20", "1", "1"))), lim},
      {"upper_beyond", robot(sphere, joint("revolute", axis + limit("-1", "20", "1"))), lim},
      // Just past 4 pi rad (found by mutation analysis: 5 pi survived).
      {"lower_past_4pi", robot(sphere, joint("revolute", axis + limit("-13", "1", "1"))), lim},
      {"upper_past_4pi", robot(sphere, joint("revolute", axis + limit("-1", "13", "1"))), lim},
      {"unordered", robot(sphere, joint("revolute", axis + limit("1", "-1", "1"))), lim},
      {"prismatic_beyond", robot(sphere, joint("prismatic", axis + limit("0", "200", "1"))), lim},
      {"far_end", robot("<origin xyz=\"0 0 60\"/><geometry><cylinder radius=\"0.1\" length=\"100\"/></geometry>", good_joint),
       "the shape reaches more than 100 m from its link's frame"},
      {"not_robot", "<?xml version=\"1.0\"?>\n<robotx name=\"r\"/>\n", "expected a <robot> element at the top (is this a URDF?)"},
      {"axis_zero", robot(sphere, joint("revolute", "<axis xyz=\"0 0 0\"/>" + limit("-1", "1", "1"))), "its <axis> must be a non-zero vector"},
      {"axis_nan", robot(sphere, joint("revolute", "<axis xyz=\"nan 0 1\"/>" + limit("-1", "1", "1"))), "urdfdom refused the URDF"},
      {"axis_inf", robot(sphere, joint("revolute", "<axis xyz=\"inf 0 1\"/>" + limit("-1", "1", "1"))), "urdfdom refused the URDF"},
      // urdfdom itself refuses a non-finite axis, limit or mesh scale; the
      // reader's own finite checks behind it are defence in depth, which no
      // file reaches (their MC/DC conditions stay uncovered).
      {"lower_inf", robot(sphere, joint("revolute", axis + limit("-inf", "1", "1"))), "urdfdom refused the URDF"},
      {"upper_nan", robot(sphere, joint("revolute", axis + limit("-1", "nan", "1"))), "urdfdom refused the URDF"},
      {"mesh_scale_zero", robot("<geometry><mesh filename=\"tri.stl\" scale=\"1 0 1\"/></geometry>", good_joint),
       "mesh scale must be three non-zero finite numbers"},
      {"mesh_scale_nan", robot("<geometry><mesh filename=\"tri.stl\" scale=\"1 nan 1\"/></geometry>", good_joint),
       "urdfdom lost this collision"},
  };
  write("tri.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.1 0 0\nvertex 0 0.1 0\nendloop\nendfacet\n"
                   "endsolid t\n");
  for (const Bad& b : bad) {
    INFO(b.name);
    auto r = ImportUrdf(write(b.name + ".urdf", b.text), {});
    REQUIRE_FALSE(r);
    INFO(r.error().message);
    CHECK(r.error().message.find(b.expect) != std::string::npos);
  }
  // The good robot imports, and so do the limits and sizes at their bounds.
  const std::vector<std::pair<std::string, std::string>> good = {
      {"good", robot(sphere, good_joint)},
      {"mesh", robot("<geometry><mesh filename=\"tri.stl\" scale=\"1 -1 1\"/></geometry>", good_joint)},
      {"at_bounds", robot("<geometry><box size=\"0 100 1\"/></geometry>", joint("revolute", axis + limit("-12.5", "12.5", "50")))},
      {"prismatic_at_bounds", robot("<geometry><cylinder radius=\"0.1\" length=\"100\"/></geometry>",
                                    joint("prismatic", axis + limit("-100", "100", "20")))},
      // A joint's origin exactly 100 m away, and a range of one position
      // (found by mutation analysis: the bounds made strict survived).
      {"joint_origin_at_bound", robot(sphere, joint("revolute", "<origin xyz=\"0 -100 0\"/>" + axis + limit("-1", "1", "1")))},
      {"one_position", robot(sphere, joint("revolute", axis + limit("0.5", "0.5", "1")))},
  };
  for (const auto& [name, text] : good) {
    auto r = ImportUrdf(write(name + ".urdf", text), {});
    INFO(name << ": " << (r ? "" : r.error().message));
    CHECK(r);
  }
  // A file over one read buffer (64 KiB) is read whole.
  std::string big = robot(sphere, good_joint);
  big.insert(big.find("<link"), "<!--" + std::string(70000, 'x') + "-->\n");
  auto rb = ImportUrdf(write("big.urdf", big), {});
  INFO((rb ? "" : rb.error().message));
  CHECK(rb);
  // The SRDF: missing, not an SRDF, a <disable_collisions> without one of its links.
  const std::string urdf = write("srdf_robot.urdf", robot(sphere, good_joint));
  const std::vector<Bad> srdfs = {
      {"", "", "missing.srdf: no such file (an SRDF)"},
      {"root.srdf", "<?xml version=\"1.0\"?>\n<foo/>\n", "expected a <robot> element at the top (is this an SRDF?)"},
      {"no_link1.srdf", "<robot name=\"r\">\n<disable_collisions link2=\"b\"/>\n</robot>\n", "needs link1 and link2"},
      {"no_link2.srdf", "<robot name=\"r\">\n<disable_collisions link1=\"a\"/>\n</robot>\n", "needs link1 and link2"},
  };
  for (const Bad& b : srdfs) {
    INFO(b.name);
    UrdfOptions o;
    o.srdf = b.name.empty() ? (dir / "missing.srdf").string() : write(b.name, b.text);
    auto r = ImportUrdf(urdf, o);
    REQUIRE_FALSE(r);
    INFO(r.error().message);
    CHECK(r.error().message.find(b.expect) != std::string::npos);
  }
  UrdfOptions ok;
  ok.srdf = write("ok.srdf", "<robot name=\"r\">\n<disable_collisions link1=\"a\" link2=\"b\"/>\n</robot>\n");
  auto rs = ImportUrdf(urdf, ok);
  INFO((rs ? "" : rs.error().message));
  CHECK(rs);
  // At most 0 primitives per link (or fewer) is refused, 1 imports (found by
  // mutation analysis: the bound's 1 as 0 let 0 through and survived).
  for (const int n : {0, -1, 1}) {
    UrdfOptions o;
    o.fit_max_primitives = n;
    auto r = ImportUrdf(urdf, o);
    INFO(n << " primitives per link: " << (r ? "imported" : r.error().message));
    CHECK(bool(r) == (n == 1));
    if (!r) CHECK(r.error().message.find("primitives per link: a link's meshes need at least one") != std::string::npos);
  }
}

TEST_CASE("URDF REQ-URDF-3: Drake's collision filter groups make their members compatible with the groups they ignore", "[urdf]") {
  // Found by MC/DC: no test read a <drake:collision_filter_group>.
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_test_groups";
  fs::create_directories(dir);
  const auto import = [&](const std::string& name, const std::string& groups) {
    const std::string p = (dir / name).string();
    const std::string ball = "<collision><geometry><sphere radius=\"0.1\"/></geometry></collision>";
    const auto joint = [](const std::string& j, const std::string& parent, const std::string& child) {
      return "<joint name=\"" + j + "\" type=\"revolute\"><parent link=\"" + parent + "\"/><child link=\"" + child +
             "\"/><origin xyz=\"0 0 0.5\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>\n";
    };
    std::ofstream(p) << "<?xml version=\"1.0\"?>\n<robot name=\"r\" xmlns:drake=\"http://drake.mit.edu\">\n<link name=\"a\">" + ball +
                            "</link>\n<link name=\"b\">" + ball + "</link>\n<link name=\"c\">" + ball + "</link>\n" +
                            joint("j1", "a", "b") + joint("j2", "b", "c") + groups + "</robot>\n";
    return ImportUrdf(p, {});
  };
  const auto pairs = [](const UrdfRobot& r) {
    std::set<std::pair<std::string, std::string>> out(r.compatible.begin(), r.compatible.end());
    return out;
  };
  auto none = import("none.urdf", "");
  REQUIRE(none);
  // g1 = {a} ignores g2 = {c}; an element of another kind inside a group is skipped.
  auto g = import("groups.urdf",
                  "<drake:collision_filter_group name=\"g1\">\n<drake:member link=\"a\"/>\n"
                  "<drake:ignored_collision_filter_group name=\"g2\"/>\n<drake:note text=\"skipped\"/>\n"
                  "</drake:collision_filter_group>\n"
                  "<drake:collision_filter_group name=\"g2\">\n<drake:member link=\"c\"/>\n</drake:collision_filter_group>\n");
  INFO((g ? "" : g.error().message));
  REQUIRE(g);
  const auto added = pairs(g.value());
  CHECK(added.size() == pairs(none.value()).size() + 1);
  CHECK(std::any_of(added.begin(), added.end(), [](const auto& p) {
    return p.first.find("a") != std::string::npos && p.second.find("c") != std::string::npos;
  }));
  CHECK(std::any_of(g.value().notes.begin(), g.value().notes.end(),
                    [](const std::string& n) { return n.find("2 Drake collision filter group(s) read") != std::string::npos; }));
  // Refused: a member without its link, a member naming no link, an ignored group that does not exist.
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"<drake:collision_filter_group name=\"g\"><drake:member/></drake:collision_filter_group>\n", "<drake:member> without its attribute"},
      {"<drake:collision_filter_group name=\"g\"><drake:member link=\"zz\"/></drake:collision_filter_group>\n",
       "<drake:member link=\"zz\">: no such link"},
      // The group's errors name its line, the eighth (found by mutation
      // analysis: the group's line left unset survived).
      {"<drake:collision_filter_group name=\"g\"><drake:member link=\"a\"/><drake:ignored_collision_filter_group name=\"h\"/>"
       "</drake:collision_filter_group>\n",
       "bad2.urdf:8: <drake:ignored_collision_filter_group name=\"h\">: no such group"},
      {"<drake:collision_filter_group><drake:member link=\"a\"/></drake:collision_filter_group>\n",
       "bad3.urdf:8: <drake:collision_filter_group> without a name"},
  };
  int k = 0;
  for (const auto& [groups, expect] : bad) {
    auto r = import("bad" + std::to_string(k++) + ".urdf", groups);
    REQUIRE_FALSE(r);
    INFO(r.error().message);
    CHECK(r.error().message.find(expect) != std::string::npos);
  }
}

// A link's child joints are visited in the file's order, so its children's
// kernel links are numbered that way; on one line (a minified URDF) too,
// where their line numbers are equal, and where urdfdom's own order (by
// name) differs. Found by mutation analysis: the children were sorted by
// line only, and the sort's < as <= survived.
TEST_CASE("URDF REQ-URDF-1: a link's child joints keep the file's order on one line too", "[urdf]") {
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_test";
  fs::create_directories(dir);
  const std::string ball = "<collision><geometry><sphere radius=\"0.1\"/></geometry></collision>";
  const auto joint = [](const std::string& j, const std::string& child) {
    return "<joint name=\"" + j + "\" type=\"revolute\"><parent link=\"base\"/><child link=\"" + child +
           "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>";
  };
  for (const std::string sep : {"", "\n"}) {
    const std::string p = (dir / (sep.empty() ? "one_line_children.urdf" : "lines_children.urdf")).string();
    std::ofstream(p) << "<?xml version=\"1.0\"?>\n<robot name=\"r\">" + sep + "<link name=\"base\">" + ball + "</link>" + sep +
                            "<link name=\"zz\">" + ball + "</link>" + sep + "<link name=\"mm\">" + ball + "</link>" + sep +
                            "<link name=\"aa\">" + ball + "</link>" + sep + joint("j_z", "zz") + sep + joint("j_a", "aa") + sep +
                            joint("j_m", "mm") + sep + "</robot>\n";
    auto r = ImportUrdf(p, {});
    INFO(p << ": " << (r ? "" : r.error().message));
    REQUIRE(r);
    std::vector<std::string> order;
    for (const UrdfLinkFrame& f : r.value().frames) order.push_back(f.urdf_link);
    CHECK(order == std::vector<std::string>{"base", "zz", "aa", "mm"});
    std::vector<std::string> joints;
    for (const JointSpec& j : r.value().robot.joints) joints.push_back(j.name);
    CHECK(joints == std::vector<std::string>{"j_z", "j_a", "j_m"});
  }
}

TEST_CASE("URDF: Drake's <capsule>, mimic joints, continuous joints and fixed-joint merging", "[urdf]") {
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_test";
  fs::create_directories(dir);
  const std::string p = (dir / "features.urdf").string();
  std::ofstream(p) << R"(<?xml version="1.0"?>
<robot name="r" xmlns:drake="http://drake.mit.edu">
  <link name="base"><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
  <link name="arm"><collision><origin xyz="0.01 -0.02 0.25"/><geometry><capsule radius="0.05" length="0.4"/></geometry></collision>
    <collision><geometry><cylinder radius="0.04" length="0.1"/></geometry></collision></link>
  <link name="tool"><collision><geometry><sphere radius="0.03"/></geometry></collision></link>
  <link name="f1"/><link name="f2"/>
  <joint name="spin" type="continuous"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/><limit velocity="2" effort="1"/></joint>
  <joint name="weld" type="fixed"><parent link="arm"/><child link="tool"/><origin xyz="0 0 0.5"/><axis xyz="0 0 0"/></joint>
  <joint name="g1" type="prismatic"><parent link="tool"/><child link="f1"/><axis xyz="1 0 0"/><limit lower="0" upper="0.04" velocity="0.1" effort="1"/></joint>
  <joint name="g2" type="prismatic"><parent link="tool"/><child link="f2"/><axis xyz="-1 0 0"/><limit lower="0" upper="0.04" velocity="0.1" effort="1"/><mimic joint="g1"/></joint>
</robot>
)";
  auto r = ImportUrdf(p, {});
  INFO((r ? "" : r.error().message));
  REQUIRE(r);
  const RobotSpec& rb = r.value().robot;
  REQUIRE(rb.links.size() == 4);  // base, arm (+ tool merged), f1, f2
  CHECK(rb.links[1].name == "arm");
  CHECK(rb.links[1].primitives.size() == 3);  // the capsule, the cylinder's capsule, the tool's sphere
  CHECK(std::isinf(rb.joints[0].lower));     // continuous
  CHECK(rb.joints[2].parent_link == 1);      // f2 hangs on the arm, not on f1: a tree
  // The tool's sphere sits 0.5 m up the arm's frame; Drake's capsule is exact.
  const auto& prims = rb.links[1].primitives;
  CHECK((prims[2].shape_L.a - Vec3(0, 0, 0.5)).norm() < 1e-15);
  CHECK(prims[0].shape_L.kind == CoreKind::kSegment);
  CHECK((prims[0].shape_L.b - prims[0].shape_L.a).norm() == Approx(0.4));
  // At its <origin> (0.01 m along x, -0.02 m along y, 0.25 m up), along z:
  // ends at z = 0.05 and 0.45 (found by mutation analysis: the capsule's
  // origin dropped survived, and so did its x left unread).
  CHECK(prims[0].shape_L.radius == 0.05);
  CHECK((prims[0].shape_L.a - Vec3(0.01, -0.02, 0.05)).norm() < 1e-15);
  CHECK((prims[0].shape_L.b - Vec3(0.01, -0.02, 0.45)).norm() < 1e-15);
  // The cylinder (length 0.1, radius 0.04, about the link's z axis) is the
  // capsule of its axis, radius and core length: ends at z = -0.05 and +0.05.
  CHECK(prims[1].shape_L.kind == CoreKind::kSegment);
  CHECK(prims[1].shape_L.radius == 0.04);
  CHECK((prims[1].shape_L.a - Vec3(0, 0, -0.05)).norm() < 1e-15);
  CHECK((prims[1].shape_L.b - Vec3(0, 0, 0.05)).norm() < 1e-15);
  bool mimic_noted = false;
  for (const std::string& n : r.value().notes) mimic_noted = mimic_noted || n.find("\"g2\" mimics \"g1\"") != std::string::npos;
  CHECK(mimic_noted);
  // The speed bound of a tree: the largest over the links of their ancestors' sum,
  // not the sum over every joint (both fingers do not add up).
  const std::vector<double> reach = JointReach(rb);
  CHECK(DerivedSpeedBound(rb) == Approx(2 * reach[0] + 0.1));
}


// Found by the full mutation run of the file formats on 4b4d0a8: the
// capsule's note dropped survived.
TEST_CASE("URDF: Drake's <capsule> and a cylinder are each noted once, however many the robot has", "[urdf]") {
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_test";
  fs::create_directories(dir);
  const auto notes_of = [&](const std::string& name, const std::string& collisions) {
    const std::string p = (dir / name).string();
    std::ofstream(p) << "<?xml version=\"1.0\"?>\n<robot name=\"r\" xmlns:drake=\"http://drake.mit.edu\">\n"
                        "<link name=\"a\">" + collisions + "</link>\n</robot>\n";
    auto r = ImportUrdf(p, {});
    INFO(name << (r ? "" : r.error().message));
    REQUIRE(r);
    return r.value().notes;
  };
  const auto count = [](const std::vector<std::string>& notes, const std::string& start) {
    return std::count_if(notes.begin(), notes.end(), [&](const std::string& n) { return n.rfind(start, 0) == 0; });
  };
  const std::string capsule = "<collision><geometry><capsule radius=\"0.05\" length=\"0.4\"/></geometry></collision>";
  const std::string cylinder = "<collision><geometry><cylinder radius=\"0.04\" length=\"0.1\"/></geometry></collision>";
  const std::string sphere = "<collision><geometry><sphere radius=\"0.03\"/></geometry></collision>";
  const std::string kCapsuleNote = "Drake's <capsule> collision geometry read as a capsule (exact)";
  const std::string kCylinderNote = "cylinders are imported as capsules of the same axis, radius and core length";
  const auto one = notes_of("one_each.urdf", capsule + cylinder);
  CHECK(count(one, kCapsuleNote) == 1);
  CHECK(count(one, kCylinderNote) == 1);
  const auto three = notes_of("three_each.urdf", capsule + cylinder + capsule + cylinder + capsule + cylinder);
  CHECK(count(three, kCapsuleNote) == 1);
  CHECK(count(three, kCylinderNote) == 1);
  const auto none = notes_of("none.urdf", sphere);
  CHECK(count(none, kCapsuleNote) == 0);
  CHECK(count(none, kCylinderNote) == 0);
}

// Found by the full mutation run of the file formats on 4b4d0a8: a
// collision's name left unread, and a box's half extents as a third of its
// size, survived (no test looked at a URDF box's size).
TEST_CASE("URDF REQ-URDF-1: a box is its size about its origin, and a link's primitives are named by their collisions", "[urdf]") {
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_test";
  fs::create_directories(dir);
  const std::string p = (dir / "named.urdf").string();
  std::ofstream(p) << R"(<?xml version="1.0"?>
<robot name="r">
  <link name="a">
    <collision name="plate"><origin xyz="0.1 0.2 0.3"/><geometry><box size="0.2 0.4 0.06"/></geometry></collision>
    <collision><geometry><sphere radius="0.03"/></geometry></collision>
    <collision name="knob"><geometry><sphere radius="0.01"/></geometry></collision>
  </link>
  <link name="b"><collision name="only"><geometry><box size="1 2 3"/></geometry></collision></link>
  <joint name="j" type="fixed"><parent link="a"/><child link="c"/></joint>
  <link name="c"/>
  <joint name="k" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
</robot>
)";
  auto r = ImportUrdf(p, {});
  INFO((r ? "" : r.error().message));
  REQUIRE(r);
  const RobotSpec& rb = r.value().robot;
  REQUIRE(rb.links.size() == 2);
  REQUIRE(rb.links[0].primitives.size() == 3);
  const auto& plate = rb.links[0].primitives[0];
  CHECK(plate.name == "r/a/plate");
  CHECK(rb.links[0].primitives[1].name == "r/a/a_1");  // no name: the link's, and the collision's index
  CHECK(rb.links[0].primitives[2].name == "r/a/knob");
  REQUIRE(plate.shape_L.kind == CoreKind::kBox);
  CHECK(plate.shape_L.half == Vec3(0.1, 0.2, 0.03));
  CHECK((plate.shape_L.a - Vec3(0.1, 0.2, 0.3)).norm() < 1e-15);
  CHECK(plate.shape_L.radius == 0);
  // A link's only primitive is named by the link alone.
  REQUIRE(rb.links[1].primitives.size() == 1);
  CHECK(rb.links[1].primitives[0].name == "r/b");
  CHECK(rb.links[1].primitives[0].shape_L.half == Vec3(0.5, 1, 1.5));
  // Collisions of one name are told apart by _2, _3, ... in order (the
  // first free suffix from 2 on: found by the same run, which started at 3
  // or forgot the names already given).
  const std::string q = (dir / "same_names.urdf").string();
  std::ofstream(q) << "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n<link name=\"a\">\n"
                      "<collision name=\"pin\"><geometry><sphere radius=\"0.01\"/></geometry></collision>\n"
                      "<collision name=\"pin\"><geometry><sphere radius=\"0.02\"/></geometry></collision>\n"
                      "<collision name=\"pin_2\"><geometry><sphere radius=\"0.03\"/></geometry></collision>\n"
                      "<collision name=\"pin\"><geometry><sphere radius=\"0.04\"/></geometry></collision>\n"
                      "</link>\n</robot>\n";
  auto same = ImportUrdf(q, {});
  INFO((same ? "" : same.error().message));
  REQUIRE(same);
  const auto& pins = same.value().robot.links.at(0).primitives;
  REQUIRE(pins.size() == 4);
  CHECK(pins[0].name == "r/a/pin");
  CHECK(pins[1].name == "r/a/pin_2");
  CHECK(pins[2].name == "r/a/pin_2_2");  // its own name was taken
  CHECK(pins[3].name == "r/a/pin_3");
}

TEST_CASE("URDF REQ-URDF-1: the derived speed bound of every imported robot holds under finite differences", "[urdf]") {
  std::mt19937_64 rng(11);
  for (const RobotCase& rc : AllRobots()) {
    INFO(rc.label);
    const RobotSpec robot = Import(rc).robot;
    const double bound = DerivedSpeedBound(robot);
    const std::size_t n = robot.joints.size();
    std::vector<Pose> X0(robot.links.size()), X1(robot.links.size());
    double worst = 0;
    for (int trial = 0; trial < 300; ++trial) {
      std::vector<double> q(n), q1(n);
      const double h = 1e-7;
      for (std::size_t j = 0; j < n; ++j) {
        const JointSpec& js = robot.joints[j];
        const double lo = std::isfinite(js.lower) ? js.lower : -M_PI, hi = std::isfinite(js.upper) ? js.upper : M_PI;
        q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
        q1[j] = q[j] + h * (rng() % 2 ? 1.0 : -1.0) * js.velocity;  // every joint at its velocity limit
      }
      Forward(robot, q, X0);
      Forward(robot, q1, X1);
      for (std::size_t l = 1; l < robot.links.size(); ++l)
        for (const LinkPrimitive& lp : robot.links[l].primitives) {
          const Primitive& p = lp.shape_L;
          std::vector<Vec3> pts = {p.a, p.b};
          if (p.kind == CoreKind::kBox)
            for (int k = 0; k < 8; ++k)
              pts.push_back(p.a + p.R * Vec3((k & 1 ? 1 : -1) * p.half.x(), (k & 2 ? 1 : -1) * p.half.y(),
                                             (k & 4 ? 1 : -1) * p.half.z()));
          for (const Vec3& x : pts) worst = std::max(worst, (X1[l] * x - X0[l] * x).norm() / h / bound);
        }
    }
    INFO("bound " << bound << " m/s, worst finite-difference share " << worst);
    CHECK(worst <= 1.0 + 1e-6);
    CHECK(worst > 0.2);  // not vacuous
  }
}

TEST_CASE("URDF REQ-URDF-3: two robots from one URDF in one scene, told apart by name and prefix", "[urdf]") {
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_test";
  fs::create_directories(dir);
  const std::string scene_json = (dir / "two_pandas.json").string();
  const std::string robot = R"("urdf": ")" + kPandaMoveit + R"(panda_description/urdf/panda.urdf", "srdf": ")" + kPandaSrdf +
                            R"(", "packages": {"moveit_resources_panda_description": ")" + kPandaMoveit + R"(panda_description"})";
  std::ofstream(scene_json) << R"({"workspace": {"origin_m": [-4, -4, -4], "edge_m": 8}, "timing": {"cycle_s": 0.01},
    "robots": [{"name": "left", "prefix": "l_", "base": {"xyz_m": [0, 0.4, 0]}, )" << robot << R"(},
               {"name": "right", "prefix": "r_", "base": {"xyz_m": [0, -0.4, 0]}, "max_speed_mps": 1.5, )" << robot << R"(}]})";
  auto s = LoadScene(scene_json);
  INFO((s ? "" : s.error().message));
  REQUIRE(s);
  REQUIRE(s.value().robots.size() == 2);
  const RobotSpec& l = s.value().robots[0];
  CHECK(l.links[1].name == "l_panda_link1");
  CHECK(l.joints[0].name == "l_panda_joint1");
  CHECK(s.value().robots[1].max_speed_mps == 1.5);
  CHECK((s.value().robots[1].X_WB.translation() - Vec3(0, -0.4, 0)).norm() == 0);
  // The SRDF's names were matched with the prefix: 34 pairs per robot.
  CHECK(s.value().compatible.size() == 68);
  auto m = Monitor::Create(s.value());
  INFO((m ? "" : m.error().message));
  REQUIRE(m);
  CHECK(m.value().JointNames()[0] == "left/l_panda_joint1");
  CHECK(m.value().PrimitiveNames().size() == 22);
  // The same robot name twice is refused.
  std::string twice = scene_json + ".twice.json";
  std::ofstream(twice) << R"({"workspace": {"origin_m": [-4, -4, -4], "edge_m": 8}, "timing": {"cycle_s": 0.01},
    "robots": [{"name": "a", )" << robot << R"(}, {"name": "a", )" << robot << R"(}]})";
  auto t = LoadScene(twice);
  REQUIRE_FALSE(t);
  CHECK(t.error().message.find("duplicate robot name \"a\"") != std::string::npos);
}

// A capsule whose cross-section's smallest enclosing circle is held by two
// points, a diameter, and not by three: every other point lies inside that
// circle, and a cluster on one side moves the points' centroid off the axis
// (the circle is found in coordinates about the centroid). The fit is the
// capsule of that circle. Found by mutation analysis (mesh.cpp: the
// two-point circle's centre and radius mutated survived, as every test's
// circles were held by three points or centred on the centroid).
TEST_CASE("URDF REQ-URDF-2: a capsule whose cross-section is held by a diameter fits to that circle", "[urdf]") {
  const Vec3 c(0.3, -0.2, 0.1);
  std::vector<Vec3> v;
  for (int i = 0; i <= 4; ++i)
    for (int k = 0; k < 24; ++k) {
      const double phi = 2 * M_PI * (k + 0.5) / 24;
      v.push_back(c + Vec3(0.099 * std::cos(phi), 0.099 * std::sin(phi), 0.25 * i));
    }
  const double a = 20 * M_PI / 180;
  v.push_back(c + Vec3(0.1 * std::cos(a), 0.1 * std::sin(a), 0.5));
  v.push_back(c - Vec3(0.1 * std::cos(a), 0.1 * std::sin(a), -0.5));
  for (int i = 0; i < 40; ++i) v.push_back(c + Vec3(0.06 + 0.001 * (i % 5), 0.02 - 0.001 * (i % 3), 0.025 * i));
  const urdf_detail::Fit f = urdf_detail::FitPrimitive(v);
  INFO(f.kind << " radius " << f.shape.radius << " core " << f.shape.a.transpose() << " to " << f.shape.b.transpose());
  REQUIRE(std::string(f.kind) == "capsule");
  CHECK(f.shape.radius == Approx(0.1).epsilon(1e-6));
  for (const Vec3& end : {f.shape.a, f.shape.b}) CHECK((end - c).head<2>().norm() < 1e-7);
  CHECK((f.shape.b - f.shape.a).normalized().cross(Vec3::UnitZ()).norm() < 1e-7);
}

// A capsule whose cross-section's smallest circle is held by three points,
// each of them needed: without any one, the circle of the others is smaller.
// The fit shuffles the points before Welzl's loop, so the same points are
// given in 100 orders, and in some the needed point comes first. Every order
// must give the capsule of that circle. Found by mutation analysis (mesh.cpp:
// the loops that check the points before the newest one, started at the
// second point, survived: the first point was left out of the circle, and
// the fit grew its radius to hold it).
TEST_CASE("URDF REQ-URDF-2: a capsule held by three points of its cross-section fits to their circle in any order", "[urdf]") {
  const Vec3 c(-0.2, 0.1, 0.3);
  std::vector<Vec3> v;
  for (int i = 0; i <= 4; ++i)
    for (int k = 0; k < 16; ++k) {
      const double phi = 2 * M_PI * (k + 0.5) / 16;
      v.push_back(c + Vec3(0.09 * std::cos(phi), 0.09 * std::sin(phi), 0.25 * i));
    }
  // An acute triangle on the circle of radius 0.1 (angles 10, 130 and 250
  // degrees), at mid-length only.
  for (const double deg : {10.0, 130.0, 250.0})
    v.push_back(c + Vec3(0.1 * std::cos(deg * M_PI / 180), 0.1 * std::sin(deg * M_PI / 180), 0.5));
  std::mt19937_64 rng(7);
  for (int order = 0; order < 100; ++order) {
    std::shuffle(v.begin(), v.end(), rng);
    const urdf_detail::Fit f = urdf_detail::FitPrimitive(v);
    INFO("order " << order << ": " << f.kind << " radius " << f.shape.radius);
    REQUIRE(std::string(f.kind) == "capsule");
    CHECK(f.shape.radius == Approx(0.1).epsilon(1e-6));
    for (const Vec3& end : {f.shape.a, f.shape.b}) CHECK((end - c).head<2>().norm() < 1e-7);
  }
}

// Points on a ball of radius 25/32 m about the origin: eight on its equator
// (a lattice circle, so the enclosing circle is found without rounding) and
// its two poles. The fit is the ball: the sphere about the origin, or the
// capsule of no length whose caps are that sphere, and its kind names its
// shape. With the poles at 25/32 m every capsule is shorter than its caps;
// with the poles at the capsule's radius, 25/32 (1 + 1e-9) m (the circle's
// radius widened as the fit widens it), the capsule on the poles' axis has
// caps that meet exactly, and it is the least ball. Found by mutation
// analysis (mesh.cpp: a short capsule returned as a capsule left its
// primitive unset, a default sphere about the origin that won as a
// "capsule"; and caps that meet exactly taken as too short dropped the
// least ball, which survived).
TEST_CASE("URDF REQ-URDF-2: points on a ball fit that ball and a fit's kind names its shape", "[urdf]") {
  const auto cloud = [](double pole, bool inner) {
    std::vector<Vec3> v;
    for (const auto& [x, y] : {std::pair{24.0, 7.0}, std::pair{15.0, 20.0}})
      for (const double sx : {-1.0, 1.0})
        for (const double sy : {-1.0, 1.0}) v.push_back(Vec3(sx * x, sy * y, 0) / 32);
    v.push_back(Vec3(0, 0, pole));
    v.push_back(Vec3(0, 0, -pole));
    // Six points inside, below the equator: the centroid, where the sphere
    // candidate's search starts, moves to z = -1/64 (16 points, every
    // coordinate a short binary fraction: no rounding), off the ball's centre.
    if (inner)
      for (const Vec3& x : {Vec3(0.125, 0, -0.0625), Vec3(-0.125, 0, -0.0625), Vec3(0, 0.125, -0.0625),
                            Vec3(0, -0.125, -0.0625), Vec3(0.0625, 0, 0), Vec3(-0.0625, 0, 0)})
        v.push_back(x);
    return v;
  };
  const auto named = [](const urdf_detail::Fit& f) {
    const std::string k = f.kind;
    return (k == "sphere" && f.shape.kind == CoreKind::kPoint) || (k == "capsule" && f.shape.kind == CoreKind::kSegment) ||
           (k == "box" && f.shape.kind == CoreKind::kBox);
  };
  const double R = 25.0 / 32;
  const urdf_detail::Fit fs = urdf_detail::FitPrimitive(cloud(R, false));
  INFO(fs.kind << " radius " << fs.shape.radius << " at " << fs.shape.a.transpose());
  CHECK(named(fs));
  CHECK(std::string(fs.kind) == "sphere");
  CHECK(fs.shape.radius >= R);
  CHECK(fs.shape.radius <= 1.02 * R);
  const double r = R * (1 + 1e-9);
  const urdf_detail::Fit fp = urdf_detail::FitPrimitive(cloud(r, true));
  INFO(fp.kind << " radius " << fp.shape.radius << " core " << fp.shape.a.transpose() << " to " << fp.shape.b.transpose());
  CHECK(named(fp));
  CHECK(fp.shape.radius >= r);
  CHECK(fp.volume_m3 <= 4.0 / 3.0 * M_PI * r * r * r * (1 + 1e-9));
  // Balls stretched and squashed along the poles, with one point off the
  // axes: whatever wins names its shape.
  for (const double s : {0.5, 1.0, 2.0}) {
    std::vector<Vec3> v = cloud(s * R, true);
    v.push_back(Vec3(0.1, 0.2, 0.3));
    CHECK(named(urdf_detail::FitPrimitive(v)));
  }
}

TEST_CASE("URDF REQ-URDF-2: the mesh fit is tight on shapes whose best primitive is known", "[urdf]") {
  // Points on a tilted cylinder (radius 0.1 m, length 0.6 m): the fit is the
  // capsule of that radius (its caps past the ends) or a box no larger.
  const Vec3 axis = Vec3(1, 2, 2).normalized(), e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  const Vec3 c(0.3, -0.2, 0.5);
  std::vector<Vec3> cyl;
  for (int i = 0; i <= 12; ++i)
    for (int k = 0; k < 48; ++k) {
      const double phi = 2 * M_PI * k / 48, t = -0.3 + 0.6 * i / 12;
      cyl.push_back(c + t * axis + 0.1 * (std::cos(phi) * e1 + std::sin(phi) * e2));
    }
  const urdf_detail::Fit fc = urdf_detail::FitPrimitive(cyl);
  INFO(fc.kind << " volume " << fc.volume_m3);
  CHECK(std::string(fc.kind) == "capsule");
  CHECK(fc.shape.radius == Approx(0.1).epsilon(1e-6));
  // The core is the axis, shortened by the caps: |b - a| = 0.6 - 2 * 0.1... at most 0.6.
  CHECK((fc.shape.b - fc.shape.a).normalized().cross(axis).norm() < 1e-6);
  CHECK((fc.shape.b - fc.shape.a).norm() <= 0.6 + 1e-9);
  CHECK(fc.volume_m3 < M_PI * 0.01 * 0.6 + 4.0 / 3.0 * M_PI * 1e-3 + 1e-6);
  // A prism on a regular polygon of 47 sides, with 8 more points on one arc
  // of its circumcircle: no two of its vertices are opposite, so the
  // smallest enclosing circle (the circumcircle, 0.1 m) is the circle
  // through three of them, not one on a diameter as the 48-gon above gives;
  // and the arc moves the centroid, where the fit's plane has its origin,
  // off the axis, so that circle's centre is not at that origin. Found by
  // mutation analysis (mesh.cpp: From3's 2 * (...) made 2 / (...) survived).
  std::vector<Vec3> odd;
  for (int i = 0; i <= 12; ++i)
    for (int k = 0; k < 47 + 8; ++k) {
      const double phi = 2 * M_PI * (k < 47 ? k : k - 47 + 0.37) / 47, t = -0.3 + 0.6 * i / 12;
      odd.push_back(c + t * axis + 0.1 * (std::cos(phi) * e1 + std::sin(phi) * e2));
    }
  const urdf_detail::Fit fo = urdf_detail::FitPrimitive(odd);
  INFO(fo.kind << " radius " << fo.shape.radius);
  CHECK(std::string(fo.kind) == "capsule");
  CHECK(fo.shape.radius == Approx(0.1).epsilon(1e-6));
  CHECK((fo.shape.b - fo.shape.a).normalized().cross(axis).norm() < 1e-6);
  // The corners of a rotated box: the fit is that box (volume 0.2 * 0.4 * 0.6).
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(0, 1, 1).normalized()).toRotationMatrix();
  std::vector<Vec3> box;
  for (int k = 0; k < 8; ++k) box.push_back(c + R * Vec3(k & 1 ? 0.1 : -0.1, k & 2 ? 0.2 : -0.2, k & 4 ? 0.3 : -0.3));
  const urdf_detail::Fit fb = urdf_detail::FitPrimitive(box);
  INFO(fb.kind << " volume " << fb.volume_m3);
  CHECK(std::string(fb.kind) == "box");
  CHECK(fb.volume_m3 == Approx(0.048).epsilon(1e-6));
  // Points on a sphere: a sphere of that radius.
  std::vector<Vec3> ball;
  for (int i = 0; i < 400; ++i) {
    const double z = 1 - 2 * (i + 0.5) / 400, rr = std::sqrt(1 - z * z), phi = 2.399963 * i;
    ball.push_back(c + 0.25 * Vec3(rr * std::cos(phi), rr * std::sin(phi), z));
  }
  const urdf_detail::Fit fs = urdf_detail::FitPrimitive(ball);
  INFO(fs.kind << " radius " << fs.shape.radius);
  CHECK(fs.shape.radius <= 0.25 * 1.01);
  CHECK(fs.volume_m3 <= 4.0 / 3.0 * M_PI * std::pow(0.25 * 1.01, 3));
  // The slack of a fit to a mesh's own box is about zero; of a sphere around a cube, its gap.
  const std::vector<std::array<int, 3>> tri = {{0, 1, 3}, {0, 3, 2}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                                               {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 3, 7}, {1, 7, 5}};
  CHECK(urdf_detail::Slack(fb.shape, box, tri) < 1e-6);
  const Primitive around = Primitive::Sphere(c, Vec3(0.1, 0.2, 0.3).norm()).value();
  CHECK(urdf_detail::Slack(around, box, tri) > 0.1);
  // The slack of a sphere around points on its own surface is the gap
  // between those points, a few centimetres here; the sphere's surface
  // samples (a Fibonacci lattice) must lie on it. Found by mutation analysis
  // (mesh.cpp: the lattice's rr * cos made rr / cos survived).
  const Primitive own = Primitive::Sphere(c, 0.25).value();
  const double gap = urdf_detail::Slack(own, ball, {});
  CHECK(gap > 0);
  CHECK(gap < 0.05);
  // The samples are the documented lattice (docs/formats.md, "Fits"): a
  // sphere whose vertices are its own 600 samples has no slack. Found by
  // the full mutation run on 4b4d0a8: the samples as c - r d (the lattice's
  // mirror image) survived.
  std::vector<Vec3> lattice;
  for (int i = 0; i < 600; ++i) {
    const double z = 1 - 2 * (i + 0.5) / 600, rr = std::sqrt(1 - z * z), phi = M_PI * (3 - std::sqrt(5.0)) * i;
    lattice.push_back(c + 0.25 * Vec3(rr * std::cos(phi), rr * std::sin(phi), z));
  }
  CHECK(urdf_detail::Slack(own, lattice, {}) < 1e-15);
  CHECK(urdf_detail::Slack(own, std::vector<Vec3>(lattice.begin(), lattice.begin() + 599), {}) > 0.01);  // one left out: its gap
}

// A mesh no one primitive fits closely: an L of two bars (0.6 x 0.1 x 0.1 m
// and 0.1 x 0.5 x 0.1 m), as a closed box mesh each. Its best single
// primitive reaches half a metre past it; a cover of a few parts reaches
// under 2 cm past it (the triangles are cut to 2 cm, twice the target, and a
// part's box holds whole pieces across its cut), each part holding every
// corner of its triangles, the long triangles cut first (the bars' faces
// are 0.6 m long).
namespace {
void AddBox(const Vec3& lo, const Vec3& hi, std::vector<Vec3>* v, std::vector<std::array<int, 3>>* t) {
  const int b = static_cast<int>(v->size());
  for (int k = 0; k < 8; ++k) v->push_back(Vec3(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z()));
  for (const auto& f : std::vector<std::array<int, 3>>{{0, 1, 3}, {0, 3, 2}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                                                        {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 3, 7}, {1, 7, 5}})
    t->push_back({b + f[0], b + f[1], b + f[2]});
}
double PlainDistanceTo(const Primitive& p, const Vec3& x) {
  Primitive pt;
  pt.a = pt.b = x;
  Primitive core = p;
  core.radius = 0;
  return CoreDistance(pt, core).upper;
}
}  // namespace

// The distance the slack measures, checked on its own: a primitive of one
// point (radius 0) has that point as every surface sample, so its slack is
// the point's distance to the mesh. That distance must be the least
// distance to any triangle (to any vertex when there are none), whatever
// region of a triangle is nearest (a vertex, an edge, the face) and however
// the bounding-box tree splits the triangles. The reference here is a
// different formula: the nearest of the three edges, and the foot on the
// plane when it lies inside the triangle. Found when this test was written:
// a triangle with a repeated corner gave 0/0 there, a NaN that the minimum
// skipped, so the slack missed it; and three corners on a line were
// measured to their corners only.
namespace {
double SegmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}
double ReferenceTriangleDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  double d = std::min({SegmentDistance(p, a, b), SegmentDistance(p, b, c), SegmentDistance(p, c, a)});
  const Vec3 n = (b - a).cross(c - a);
  if (n.squaredNorm() > 1e-24) {
    const Vec3 u = n.normalized();
    const Vec3 q = p - u.dot(p - a) * u;
    if ((b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 && (a - c).cross(q - c).dot(n) >= 0)
      d = std::min(d, std::abs(u.dot(p - a)));
  }
  return d;
}
// The same distance in long double (a 64-bit significand): the plane's
// distance when the foot is inside and the sine at a is over 1e-10, else the
// nearest edge's; either is within about 1e-10 of the triangle's size.
long double LongTriangleDistance(const Vec3& p64, const Vec3& a64, const Vec3& b64, const Vec3& c64) {
  using V = Eigen::Matrix<long double, 3, 1>;
  const V p = p64.cast<long double>(), a = a64.cast<long double>(), b = b64.cast<long double>(), c = c64.cast<long double>();
  const auto segment = [&](const V& s, const V& e) {
    const V se = e - s;
    const long double l2 = se.squaredNorm();
    const long double t = l2 > 0 ? std::clamp((p - s).dot(se) / l2, 0.0L, 1.0L) : 0.0L;
    return (p - (s + t * se)).norm();
  };
  long double d = std::min({segment(a, b), segment(b, c), segment(c, a)});
  const V n = (b - a).cross(c - a);
  if (n.norm() > 1e-10L * (b - a).norm() * (c - a).norm()) {
    const V u = n / n.norm();
    const V q = p - u.dot(p - a) * u;
    if ((b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 && (a - c).cross(q - c).dot(n) >= 0)
      d = std::min(d, std::abs(u.dot(p - a)));
  }
  return d;
}
double PointSlack(const Vec3& x, const std::vector<Vec3>& v, const std::vector<std::array<int, 3>>& t) {
  Primitive pt;
  pt.a = pt.b = x;
  pt.radius = 0;
  return urdf_detail::Slack(pt, v, t);
}
}  // namespace

TEST_CASE("URDF REQ-URDF-2: the slack's distance to a mesh is the least distance to its triangles", "[urdf]") {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> unit(0.0, 1.0), wide(-1.0, 2.0), tiny(-0.05, 0.05);
  const auto point = [&](std::uniform_real_distribution<double>& u) { return Vec3(u(rng), u(rng), u(rng)); };
  // One triangle, a point in each of its seven regions (three vertices,
  // three edges, the face), on both sides of its plane.
  const std::vector<Vec3> one = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  const std::vector<std::array<int, 3>> face = {{0, 1, 2}};
  const std::vector<std::pair<Vec3, double>> regions = {
      {Vec3(-0.3, -0.4, 0.0), 0.5},                     // beyond vertex a
      {Vec3(1.3, -0.4, 0.0), 0.5},                      // beyond vertex b
      {Vec3(-0.4, 1.3, 0.0), 0.5},                      // beyond vertex c
      {Vec3(0.5, -0.2, 0.0), 0.2},                      // beyond edge ab
      {Vec3(-0.2, 0.5, 0.0), 0.2},                      // beyond edge ca
      {Vec3(0.7, 0.7, 0.0), std::sqrt(0.08)},           // beyond edge bc
      {Vec3(0.2, 0.3, 0.4), 0.4},                       // above the face
      {Vec3(0.2, 0.3, -0.4), 0.4},                      // below it
      {Vec3(1.3, -0.4, 1.2), 1.3},                      // beyond b, off the plane
      {Vec3(0.7, 0.7, -0.3), std::sqrt(0.08 + 0.09)}};  // beyond bc, off the plane
  for (const auto& [x, d] : regions) {
    INFO("point " << x.transpose());
    CHECK(std::abs(PointSlack(x, one, face) - d) < 1e-12);
    CHECK(std::abs(ReferenceTriangleDistance(x, one[0], one[1], one[2]) - d) < 1e-12);
  }
  // The same triangle with its corners in each order: the same distances.
  for (const std::array<int, 3>& order : std::vector<std::array<int, 3>>{{1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}})
    for (const auto& [x, d] : regions) CHECK(std::abs(PointSlack(x, one, {order}) - d) < 1e-12);
  // Needles: one edge 1e-7 of the other's length, at a right angle to it
  // (the short edge first, then the other), so each needle's sine is 1, far
  // above the 1e-12 at which a triangle is measured as its edges. Points on
  // and just off its face, halfway along it: the face is 2.5e-8 m from its
  // edges there, and the distance is to the face. Found by mutation analysis
  // (mesh.cpp: the degeneracy test's |ab|^2 |ac|^2 with either factor
  // divided instead measured the needles as their edges, and survived).
  for (const bool short_first : {true, false}) {
    const Vec3 a(0, 0, 0), s(1e-7, 0, 0), l(0, 1, 0);
    const std::vector<Vec3> needle = short_first ? std::vector<Vec3>{a, s, l} : std::vector<Vec3>{a, l, s};
    for (const double z : {0.0, 1e-8, -1e-8}) {
      const Vec3 x(0.25e-7, 0.5, z);
      INFO((short_first ? "ab" : "ac") << " short, point " << x.transpose());
      CHECK(std::abs(PointSlack(x, needle, face) - std::abs(z)) < 1e-12);
      CHECK(std::abs(ReferenceTriangleDistance(x, needle[0], needle[1], needle[2]) - std::abs(z)) < 1e-12);
    }
  }
  // A thin triangle just above the sliver limit (a sine of 1.2e-8), in the
  // plane z = 0 with an edge on the x axis, so its normal and the distance to
  // its plane are exact: a point on its face is at 0 m, one 1e-9 m off it at
  // 1e-9 m, while its nearest edge is 5e-9 m away. Found by mutation analysis
  // (mesh.cpp: the sliver limit's 1e-16 doubled measured it as its edges).
  const std::vector<Vec3> thin = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1.2e-8, 0)};
  for (const double z : {0.0, 1e-9, -1e-9}) {
    INFO("thin triangle, point 1e-9 m off: " << z);
    CHECK(std::abs(PointSlack(Vec3(0.9, 5e-9, z), thin, face) - std::abs(z)) < 1e-15);
  }
  // Slivers: triangles of about 0.1 m whose angle at a has a sine from 0.1
  // down to 1e-14, and 0; points with their foot in the triangle or around
  // it, on its plane and up to 1 mm off it. The distance is within 2e-9 m of
  // the long double one. Found when this check was written: Ericson's
  // barycentric regions, which the slack used, were off by 1e-4 m at a sine
  // of 1e-7 and by metres at 1e-9 (their rounding grows as 1 / sin^2).
  std::normal_distribution<double> gauss(0.0, 1.0);
  int slivers = 0;
  for (const double sine : {1e-1, 1e-3, 1e-5, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9, 1e-11, 1e-14, 0.0})
    for (int k = 0; k < 100; ++k) {
      const Vec3 a = 0.1 * point(wide);
      const Vec3 u = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
      const Vec3 w = Vec3(gauss(rng), gauss(rng), gauss(rng)).cross(u).normalized();
      const Vec3 b = a + 0.1 * (0.5 + 0.5 * unit(rng)) * u;
      const Vec3 c = a + 0.1 * (0.2 + 0.8 * unit(rng)) * u + 0.1 * sine * w;
      double s = unit(rng), t = unit(rng);
      if (s + t > 1) s = 1 - s, t = 1 - t;
      if (k % 2) s = 3 * s - 1, t = 3 * t - 1;  // around the triangle, not only in it
      const double off = std::array<double, 4>{0.0, 1e-9, 1e-6, 1e-3}[k % 4];
      const Vec3 x = a + s * (b - a) + t * (c - a) + off * u.cross(w);
      const std::vector<Vec3> tri = {a, b, c};
      const double want = static_cast<double>(LongTriangleDistance(x, a, b, c));
      INFO("sine " << sine << ", point " << k << ": want " << want);
      CHECK(std::abs(PointSlack(x, tri, face) - want) < 2e-9);
      ++slivers;
    }
  CHECK(slivers == 1100);
  // Soups of up to 60 random triangles (the tree splits above 8), with
  // degenerate ones (a repeated corner, three collinear corners), and points
  // anywhere around them or just off a vertex, an edge or a face.
  int checked = 0;
  for (int round = 0; round < 40; ++round) {
    std::vector<Vec3> v;
    std::vector<std::array<int, 3>> t;
    const int n = std::uniform_int_distribution<int>(1, 60)(rng);
    for (int k = 0; k < n; ++k) {
      const Vec3 a = point(unit), b = k % 7 == 3 ? a : point(unit), c = k % 11 == 5 ? Vec3((a + b) / 2) : point(unit);
      const int i = static_cast<int>(v.size());
      v.insert(v.end(), {a, b, c});
      t.push_back({i, i + 1, i + 2});
    }
    for (int q = 0; q < 30; ++q) {
      const std::array<int, 3>& tq = t[std::uniform_int_distribution<std::size_t>(0, t.size() - 1)(rng)];
      Vec3 x;
      switch (q % 4) {
        case 0: x = point(wide); break;
        case 1: x = v[tq[0]] + point(tiny); break;
        case 2: x = (v[tq[0]] + v[tq[1]]) / 2 + point(tiny); break;
        default: x = (v[tq[0]] + v[tq[1]] + v[tq[2]]) / 3 + point(tiny); break;
      }
      double want = INFINITY;
      for (const auto& tr : t) want = std::min(want, ReferenceTriangleDistance(x, v[tr[0]], v[tr[1]], v[tr[2]]));
      INFO("round " << round << ", " << n << " triangles, point " << x.transpose() << ", want " << want);
      CHECK(std::abs(PointSlack(x, v, t) - want) < 1e-12);
      // Without triangles, the distance to the nearest vertex.
      double vertex = INFINITY;
      for (const Vec3& y : v) vertex = std::min(vertex, (x - y).norm());
      CHECK(std::abs(PointSlack(x, v, {}) - vertex) < 1e-12);
      ++checked;
    }
  }
  CHECK(checked == 1200);
}

TEST_CASE("URDF REQ-URDF-2: a mesh no one primitive fits is covered by several within the slack target", "[urdf]") {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  AddBox(Vec3(0, 0, 0), Vec3(0.6, 0.1, 0.1), &v, &t);
  AddBox(Vec3(0, 0.1, 0), Vec3(0.1, 0.6, 0.1), &v, &t);
  const double single = urdf_detail::Slack(urdf_detail::FitPrimitive(v).shape, v, t);
  INFO("single primitive slack " << single);
  CHECK(single > 0.1);
  // One part allowed: the single fit, nothing cut.
  const urdf_detail::Cover one = urdf_detail::FitCover(v, t, 0.01, 1);
  REQUIRE(one.parts.size() == 1);
  CHECK(one.points.size() == v.size());
  CHECK(one.slack_m == Approx(single));
  CHECK(one.parts[0].fit.shape.radius == urdf_detail::FitPrimitive(v).shape.radius);
  // Up to 8: under 2 cm, and every triangle's corners (cut pieces included) in its part.
  const urdf_detail::Cover cover = urdf_detail::FitCover(v, t, 0.01, 8);
  INFO("cover of " << cover.parts.size() << " parts, slack " << cover.slack_m);
  CHECK(cover.parts.size() >= 2);
  CHECK(cover.parts.size() <= 8);
  CHECK(cover.slack_m < 0.02);
  CHECK(cover.slack_m < single / 20);
  CHECK(cover.points.size() > v.size());  // the 0.6 m faces were cut
  std::vector<char> held(cover.points.size(), 0);
  for (const urdf_detail::Part& part : cover.parts)
    for (int i : part.vertices) {
      CHECK(PlainDistanceTo(part.fit.shape, cover.points[i]) <= part.fit.shape.radius);
      held[i] = 1;
    }
  for (std::size_t i = 0; i < v.size(); ++i) CHECK(held[i]);  // every mesh vertex is some part's
  // Negative control: a target of 0 within 3 parts is not met, and the
  // cover says so by its slack (the best it found, above the target).
  const urdf_detail::Cover tight = urdf_detail::FitCover(v, t, 0.0, 3);
  CHECK(tight.parts.size() <= 3);
  CHECK(tight.slack_m > 0.0);
  CHECK(tight.slack_m < single);
}

// A link's primitive budget (fit_max_primitives) is shared evenly among its
// meshes, and a shape that is not a mesh takes none of it: a link with two
// L-shaped meshes and a sphere, at 4, 5 and 1 primitives, allows each mesh 2,
// 2 and 1 parts. Found by mutation analysis: counting the shapes that are not
// meshes instead gave each mesh the whole budget, and survived (no shared
// robot has a link of two meshes).
TEST_CASE("URDF REQ-URDF-2: a link's meshes share its primitive budget evenly", "[urdf]") {
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_test_budget";
  const auto write = FileWriter(dir);
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  AddBox(Vec3(0, 0, 0), Vec3(0.6, 0.1, 0.1), &v, &t);
  AddBox(Vec3(0, 0.1, 0), Vec3(0.1, 0.6, 0.1), &v, &t);
  std::ostringstream stl;
  stl.precision(17);
  stl << "solid l\n";
  for (const auto& tr : t) {
    stl << "facet normal 0 0 0\nouter loop\n";
    for (int k = 0; k < 3; ++k) stl << "vertex " << v[tr[k]].x() << " " << v[tr[k]].y() << " " << v[tr[k]].z() << "\n";
    stl << "endloop\nendfacet\n";
  }
  stl << "endsolid l\n";
  write("l.stl", stl.str());
  const std::string urdf = write("two_meshes.urdf",
                                 "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n<link name=\"a\">"
                                 "<collision><geometry><mesh filename=\"l.stl\"/></geometry></collision>"
                                 "<collision><origin xyz=\"0 0 0.5\"/><geometry><mesh filename=\"l.stl\"/></geometry></collision>"
                                 "<collision><geometry><sphere radius=\"0.05\"/></geometry></collision></link>\n</robot>\n");
  for (const auto& [budget, each] : {std::pair{4, 2}, std::pair{5, 2}, std::pair{1, 1}}) {
    UrdfOptions o;
    o.fit_max_primitives = budget;
    auto r = ImportUrdf(urdf, o);
    INFO(budget << " primitives: " << (r ? "" : r.error().message));
    REQUIRE(r);
    REQUIRE(r.value().fits.size() == 2);
    for (const MeshFit& f : r.value().fits) {
      CHECK(f.max_parts == each);
      CHECK(static_cast<int>(f.parts.size()) <= each);
    }
  }
}

TEST_CASE("URDF REQ-URDF-2: a cover ends when no part it may split can be split", "[urdf]") {
  // Found by the mutation run: no test asked for a slack no part can meet,
  // so the two places that mark a part as final (one element; elements that
  // no plane separates) were never run, and dropping either survived (the
  // split would pick the same part for ever).
  SECTION("parts of one triangle each") {
    // Two small triangles 1 m apart: too short to be cut (the edge limit is
    // 1/64 of the extent), neither fitted exactly, so a target of 0 is not
    // met, and each ends as a part of its own.
    std::vector<Vec3> v = {Vec3(0, 0, 0), Vec3(0.01, 0, 0), Vec3(0, 0.01, 0),
                           Vec3(1, 0, 0), Vec3(1.01, 0, 0), Vec3(1, 0.01, 0)};
    std::vector<std::array<int, 3>> t = {{0, 1, 2}, {3, 4, 5}};
    const urdf_detail::Cover cover = urdf_detail::FitCover(v, t, 0.0, 4);
    REQUIRE(cover.parts.size() == 2);
    CHECK(cover.points.size() == v.size());  // nothing cut
    CHECK(cover.slack_m > 0.0);
    for (const urdf_detail::Part& part : cover.parts) CHECK(part.vertices.size() == 3);
  }
  SECTION("two triangles of one centroid") {
    // Two triangles whose centroids are both exactly the origin (a
    // hexagram), and a vertex no triangle uses 4 m away: the first split
    // parts the vertex from the triangles, and no plane parts the triangles.
    const double s = 1.0 / 64, h = 1.0 / 128;
    std::vector<Vec3> v = {Vec3(s, 0, 0), Vec3(-h, s, 0), Vec3(-h, -s, 0), Vec3(-s, 0, 0), Vec3(h, -s, 0), Vec3(h, s, 0),
                           Vec3(4, 0, 0)};
    std::vector<std::array<int, 3>> t = {{0, 1, 2}, {3, 4, 5}};
    const urdf_detail::Cover cover = urdf_detail::FitCover(v, t, 0.0, 4);
    REQUIRE(cover.parts.size() == 2);
    CHECK(cover.points.size() == v.size());
    CHECK(cover.slack_m > 0.0);
    std::vector<std::size_t> sizes;
    for (const urdf_detail::Part& part : cover.parts) sizes.push_back(part.vertices.size());
    std::sort(sizes.begin(), sizes.end());
    CHECK(sizes == std::vector<std::size_t>{1, 6});
  }
}

namespace {

// Everything an import yields, as text: the scene `octoguard import` writes
// (every number at 17 digits), the compatible pairs, the link frames, the
// notes, and each mesh fit with its parts, slack, volume and the vertices
// (cut points included) each part holds. The kernel and the file formats
// are built without FMA contraction (CMakeLists.txt), so this text is the
// same in every build of the tests.
std::string ImportText(const UrdfRobot& r) {
  std::ostringstream out;
  out.precision(17);
  out << WriteScene(SceneOfUrdf(r, 0.01));
  for (const auto& [a, b] : r.compatible) out << "compatible " << a << " " << b << "\n";
  for (const UrdfLinkFrame& f : r.frames) out << "frame " << f.urdf_link << " " << f.link << " " << f.X_LU.matrix() << "\n";
  for (const std::string& n : r.notes) out << "note " << n << "\n";
  for (const MeshFit& f : r.fits) {
    out << "fit " << f.link << " " << f.collision << " " << fs::path(f.file).filename().string() << " " << f.vertices << " "
        << f.volume_m3 << " " << f.slack_m << " " << f.target_m << " " << f.max_parts << " " << f.met << "\n";
    for (const MeshPart& p : f.parts) {
      out << " part " << p.primitive << " " << p.shape << " " << p.volume_m3 << " " << p.vertices.size();
      for (int i : p.vertices) out << " " << i;
      out << "\n";
    }
    for (const Vec3& v : f.vertices_L) out << " v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  }
  // The checkout's path (in notes that name a file) is not part of the import.
  std::string text = out.str();
  const std::string root = OCTOGUARD_SOURCE_DIR;
  for (std::size_t at = text.find(root); at != std::string::npos; at = text.find(root, at)) text.replace(at, root.size(), "$SOURCE");
  return text;
}

std::string Fnv1a(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

}  // namespace

// The imports of the shared robots, single fits and covers, are pinned to
// the ones recorded here. The properties above hold for many covers; this
// says the import is the one that was reviewed (its figures are in
// docs/formats.md and the false-alarm benchmark), so a change to the fit,
// the cover's splits or the reader shows here first. A deliberate change
// records the new lines this test prints with OCTOGUARD_RECORD_IMPORTS=1.
TEST_CASE("URDF REQ-URDF-2: the shared robots import to the recorded scenes, fits and covers", "[urdf]") {
  const std::map<std::string, std::string> recorded = {
      {"iiwa14 primitive / 1", "2 fits, 2 parts, 3178308 bytes, fnv1a 6afc30c0d5108bb6"},
      {"iiwa14 primitive / 16", "2 fits, 20 parts, 3436586 bytes, fnv1a 8072a266d6ae4cee"},
      {"iiwa14 spheres / 1", "0 fits, 0 parts, 7534 bytes, fnv1a 0aeac88c12ae11a0"},
      {"dual iiwa14 / 1", "2 fits, 2 parts, 59652 bytes, fnv1a 51910e5cbdda01dc"},
      {"dual iiwa14 / 16", "2 fits, 32 parts, 113661 bytes, fnv1a e5718db3e01d8db9"},
      {"panda moveit / 1", "11 fits, 11 parts, 513899 bytes, fnv1a a3f8e695b331ba80"},
      {"panda moveit / 16", "11 fits, 139 parts, 3436379 bytes, fnv1a 438b847279add166"},
      {"panda drake / 1", "0 fits, 0 parts, 188896 bytes, fnv1a 0506369d1c341f5c"},
      {"ur10e / 1", "7 fits, 7 parts, 1864204 bytes, fnv1a 50e6afab5806a9d3"},
      {"ur10e / 16", "7 fits, 110 parts, 8305545 bytes, fnv1a 55fe25fcb46147c2"},
  };
  std::map<std::string, std::string> got;
  std::string lines;  // what to record after a deliberate change
  // The single fits first (an import of seconds), then the covers (of up to
  // a minute in the mutation analysis' build): the first import that differs
  // ends the test, so a changed fit is seen in seconds. After a deliberate
  // change, set OCTOGUARD_RECORD_IMPORTS=1 to go on past a difference and
  // print every line.
  const bool record = std::getenv("OCTOGUARD_RECORD_IMPORTS") != nullptr;
  for (int parts : {1, 16})
    for (const RobotCase& rc : AllRobots()) {
      if (parts > 1 && rc.meshes == 0) continue;
      const UrdfRobot r = Import(rc, true, parts);
      const std::string text = ImportText(r);
      const std::string key = rc.label + " / " + std::to_string(parts);
      std::size_t n_parts = 0;
      for (const MeshFit& f : r.fits) n_parts += f.parts.size();
      got[key] = std::to_string(r.fits.size()) + " fits, " + std::to_string(n_parts) + " parts, " +
                 std::to_string(text.size()) + " bytes, fnv1a " + Fnv1a(text);
      lines += "      {\"" + key + "\", \"" + got[key] + "\"},\n";
      if (record) continue;
      INFO("this build's imports so far:\n" << lines);
      const auto want = recorded.find(key);
      REQUIRE(want != recorded.end());
      REQUIRE(got[key] == want->second);
    }
  INFO("this build's imports:\n" << lines);
  CHECK(got.size() == 10);
  CHECK(got == recorded);
  // Negative control: one digit of one part's volume changes the hash.
  UrdfRobot r = Import(AllRobots()[0], true, 1);
  const std::string before = Fnv1a(ImportText(r));
  REQUIRE_FALSE(r.fits.empty());
  r.fits[0].parts[0].volume_m3 = std::nextafter(r.fits[0].parts[0].volume_m3, 1.0);
  CHECK(Fnv1a(ImportText(r)) != before);
}

// The URDF import's public structs start from the values its header
// documents (the full mutation run: each default could be changed unseen).
TEST_CASE("API defaults: the URDF import's options and results start from their documented values", "[urdf][api]") {
  const UrdfOptions o;
  CHECK(o.robot_name.empty());
  CHECK(o.prefix.empty());
  CHECK(o.packages.empty());
  CHECK(o.srdf.empty());
  CHECK(o.X_WB.matrix() == Pose::Identity().matrix());
  CHECK(o.max_speed_mps == 0.0);
  CHECK(o.joint_velocity.empty());
  CHECK_FALSE(o.keep_mesh_vertices);
  CHECK(o.fit_slack_m == 0.01);
  CHECK(o.fit_max_primitives == 1);
  const MeshFit f;
  CHECK(f.link.empty());
  CHECK(f.file.empty());
  CHECK(f.collision == 0);
  CHECK(f.parts.empty());
  CHECK(f.vertices == 0u);
  CHECK(f.volume_m3 == 0.0);
  CHECK(f.slack_m == 0.0);
  CHECK(f.target_m == 0.0);
  CHECK(f.max_parts == 1);
  CHECK(f.met);
  CHECK(f.vertices_L.empty());
  const MeshPart mp;
  CHECK(mp.primitive.empty());
  CHECK(std::string(mp.shape).empty());
  CHECK(mp.volume_m3 == 0.0);
  CHECK(mp.vertices.empty());
  const UrdfLinkFrame lf;
  CHECK(lf.urdf_link.empty());
  CHECK(lf.link == 0);
  CHECK(lf.X_LU.matrix() == Pose::Identity().matrix());
  // The mesh fitter's own results (src/io/urdf/mesh.h).
  const urdf_detail::Fit fit;
  CHECK(std::string(fit.kind).empty());
  CHECK(fit.volume_m3 == 0.0);
  const urdf_detail::Cover cover;
  CHECK(cover.parts.empty());
  CHECK(cover.points.empty());
  CHECK(cover.slack_m == 0.0);
}

// A mesh file that is missing, or that assimp cannot read, is a clear error
// naming the file, never a crash. Found by the quick mutation sample of
// 6a4b1ae: LoadMesh's `!scene || !scene->mRootNode` made `&&` (which reads
// through a null scene) survived, as no test had given it an unreadable file.
TEST_CASE("URDF REQ-URDF-4: a URDF is read whole up to its last byte and up to exactly 16 MiB", "[urdf]") {
  // Found by the full mutation run of the file formats on 91f96b5: no URDF
  // of a test ended one byte into a 64 KiB read chunk (the last partial
  // chunk's `gcount() > 0` as `> 1` survived) or was exactly at the limit
  // (`text.size() > kLimit` as `>=`). A comment pads a one-link robot to the
  // size wanted; the file ends in the `>` of `</robot>`, so a byte lost there
  // leaves malformed XML.
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_sizes";
  const auto write = FileWriter(dir);
  const auto padded = [](std::size_t size) {
    const std::string head = "<?xml version=\"1.0\"?>\n<robot name=\"r\"><link name=\"a\"/><!--", tail = "--></robot>";
    REQUIRE(size > head.size() + tail.size());
    return head + std::string(size - head.size() - tail.size(), 'x') + tail;
  };
  for (const std::size_t size : {std::size_t{65536} + 1, std::size_t{16} << 20}) {
    INFO(size);
    const std::string text = padded(size);
    REQUIRE(text.size() == size);
    const std::string path = write("size" + std::to_string(size) + ".urdf", text);
    REQUIRE(fs::file_size(path) == size);
    auto r = ImportUrdf(path, {});
    INFO((r ? "" : r.error().message));
    REQUIRE(r);
    CHECK(r.value().robot.links.size() == 1);
  }
  // One byte past the limit is refused.
  auto big = ImportUrdf(write("too_big.urdf", padded((std::size_t{16} << 20) + 1)), {});
  REQUIRE_FALSE(big);
  CHECK_THAT(big.error().message, Catch::Contains("the file is larger than 16 MiB"));
}

TEST_CASE("URDF meshes: a missing or unreadable mesh file is an error naming it", "[urdf]") {
  const std::string missing = "/nonexistent/octoguard/mesh.stl";
  const auto m = urdf_detail::LoadMesh(missing);
  REQUIRE_FALSE(m);
  CHECK_THAT(m.error().message, Catch::Contains(missing + ": cannot read the mesh"));
  const std::string garbage = std::string(OCTOGUARD_BINARY_DIR) + "/not-a-mesh.obj";
  std::ofstream(garbage) << "this is not a mesh\n\x01\x02\x03";
  const auto g = urdf_detail::LoadMesh(garbage);
  REQUIRE_FALSE(g);
  CHECK_THAT(g.error().message, Catch::StartsWith(garbage + ": "));
}

TEST_CASE("URDF meshes: a node's transform in the mesh file moves its points by every entry of the matrix", "[urdf]") {
  // Found by the full mutation run of the file formats on b229243: no mesh
  // of a test had a node transform with off-diagonal entries, so a sign
  // changed in the transform's first row survived. A Collada node with a
  // general affine <matrix> (row-major; each entry distinct) moves the
  // four corners of a tetrahedron to M p.
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_node_matrix";
  const auto write = FileWriter(dir);
  const std::string mesh = write(
      "tetra.dae",
      "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
      "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
      "<asset><unit name=\"meter\" meter=\"1\"/><up_axis>Z_UP</up_axis></asset>\n"
      "<library_geometries><geometry id=\"g\"><mesh>\n"
      "<source id=\"p\"><float_array id=\"pa\" count=\"12\">0 0 0 1 0 0 0 1 0 0 0 1</float_array>\n"
      "<technique_common><accessor source=\"#pa\" count=\"4\" stride=\"3\"><param name=\"X\" type=\"float\"/>"
      "<param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
      "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>\n"
      "<triangles count=\"4\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>0 2 1 0 1 3 0 3 2 1 2 3</p>"
      "</triangles>\n</mesh></geometry></library_geometries>\n"
      "<library_visual_scenes><visual_scene id=\"s\"><node id=\"n\">"
      "<matrix>0.5 -1 0.75 0.125 1.5 0.25 -0.5 0.375 -0.25 2 1.25 0.625 0 0 0 1</matrix>"
      "<instance_geometry url=\"#g\"/></node></visual_scene></library_visual_scenes>\n"
      "<scene><instance_visual_scene url=\"#s\"/></scene>\n</COLLADA>\n");
  const auto m = urdf_detail::LoadMesh(mesh);
  INFO((m ? "" : m.error().message));
  REQUIRE(m);
  Eigen::Matrix4d M;
  M << 0.5, -1, 0.75, 0.125, 1.5, 0.25, -0.5, 0.375, -0.25, 2, 1.25, 0.625, 0, 0, 0, 1;
  std::vector<Vec3> want;
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)})
    want.push_back((M * p.homogeneous()).head<3>());
  const auto near = [](const Vec3& a, const Vec3& b) { return (a - b).norm() < 1e-9; };
  REQUIRE_FALSE(m.value().vertices.empty());
  CHECK(m.value().triangles.size() == 4);
  for (const Vec3& v : m.value().vertices) {
    INFO(v.transpose());
    CHECK(std::any_of(want.begin(), want.end(), [&](const Vec3& w) { return near(v, w); }));
  }
  for (const Vec3& w : want) {
    INFO(w.transpose());
    CHECK(std::any_of(m.value().vertices.begin(), m.value().vertices.end(), [&](const Vec3& v) { return near(v, w); }));
  }
}

TEST_CASE("URDF REQ-URDF-4: the fit's slack target is a finite number of at least 0", "[urdf]") {
  // Found by the full mutation run of the file formats on 91f96b5: no test
  // gave the import a slack target of 0, a negative one or an infinite one
  // (the check's `>= 0` as `> 0` and its `||` as `&&` survived).
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_slack";
  const std::string path = FileWriter(dir)(
      "r.urdf", "<?xml version=\"1.0\"?>\n<robot name=\"r\"><link name=\"a\"/></robot>\n");
  UrdfOptions o;
  o.fit_slack_m = 0.0;
  auto zero = ImportUrdf(path, o);
  INFO((zero ? "" : zero.error().message));
  CHECK(zero);
  for (const double bad : {-0.01, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    INFO(bad);
    o.fit_slack_m = bad;
    auto r = ImportUrdf(path, o);
    REQUIRE_FALSE(r);
    CHECK_THAT(r.error().message, Catch::Contains("m is not a finite number >= 0"));
  }
}

TEST_CASE("URDF meshes: a file:// URI names an absolute path, read as a plain path is", "[urdf]") {
  // Found by the mutation run: no test named a mesh by a file:// URI, so
  // dropping the URI's `file://` (or one byte more of it) survived.
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_file_uri";
  const auto write = FileWriter(dir);
  const std::string mesh = write("tetra.obj", "v 0 0 0\nv 0.2 0 0\nv 0 0.1 0\nv 0 0 0.05\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n");
  const auto robot = [&](const std::string& filename) {
    return "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\">\n<collision><geometry><mesh "
           "filename=\"" + filename + "\"/></geometry></collision></link>\n<joint name=\"j\" type=\"revolute\"><parent "
           "link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" "
           "effort=\"1\"/></joint>\n</robot>\n";
  };
  REQUIRE(fs::path(mesh).is_absolute());
  auto by_uri = ImportUrdf(write("uri.urdf", robot("file://" + mesh)), {});
  INFO((by_uri ? "" : by_uri.error().message));
  REQUIRE(by_uri);
  auto by_path = ImportUrdf(write("path.urdf", robot(mesh)), {});
  REQUIRE(by_path);
  REQUIRE(by_uri.value().robot.links.size() == by_path.value().robot.links.size());
  CHECK(ImportText(by_uri.value()) == ImportText(by_path.value()));
  // The mesh fitted is the file the URI names: its 4 faces read, each with
  // its own 3 corners (as the OBJ reader gives them).
  REQUIRE(by_uri.value().fits.size() == 1);
  CHECK(by_uri.value().fits[0].file == mesh);
  CHECK(by_uri.value().fits[0].vertices == 12);
  // A file:// URI of a file that is not there: an error naming the path.
  auto missing = ImportUrdf(write("missing_uri.urdf", robot("file://" + (dir / "gone.obj").string())), {});
  REQUIRE_FALSE(missing);
  CHECK_THAT(missing.error().message, Catch::Contains((dir / "gone.obj").string()));
}

// Found by the full mutation run of the file formats on 4b4d0a8: the
// reach's start at 1 m, the root link's primitives left out, a capsule's or
// a box's extent less its radius or its half-diagonal, a box measured as a
// capsule and a path subtracted, all survived (the robots' workspaces are
// powers of two well above their reach).
TEST_CASE("URDF REQ-URDF-3: the imported scene's workspace is the smallest power of two of at least twice the reach plus 1 m", "[urdf]") {
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_workspace";
  const auto write = FileWriter(dir);
  // A root link and a child 0.3 m along x, each with one shape.
  const auto edge_of = [&](const std::string& name, const std::string& root, const std::string& child, double rounding = 0) {
    auto r = ImportUrdf(write(name + ".urdf", "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n<link name=\"a\">" + root +
                                                  "</link>\n<link name=\"b\">" + child + "</link>\n<joint name=\"j\" type=\"revolute\">"
                                                  "<origin xyz=\"0.3 0 0\"/><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/>"
                                                  "<limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>\n</robot>\n"),
                      {});
    INFO(name << (r ? "" : r.error().message));
    REQUIRE(r);
    // A mesh's fitted box may be rounded; a URDF <box> is not.
    for (LinkPrimitive& lp : r.value().robot.links.back().primitives) lp.shape_L.radius += rounding;
    const Scene s = SceneOfUrdf(r.value(), 0.01);
    CHECK(s.origin_m == Vec3::Constant(-s.edge_m / 2));
    return s.edge_m;
  };
  const auto sphere = [](double x, double radius) {
    return "<collision><origin xyz=\"" + std::to_string(x) + " 0 0\"/><geometry><sphere radius=\"" + std::to_string(radius) +
           "\"/></geometry></collision>";
  };
  const std::string small = sphere(0, 0.01);
  // reach = the farthest extent (the child's path 0.3 m, then its shape);
  // the edge is the first power of two from 1 m that is >= 2 (reach + 0.5).
  CHECK(edge_of("tiny", small, small) == 2);  // reach 0.31: 1.62 -> 2
  CHECK(edge_of("at_2", small, sphere(0.15, 0.05)) == 2);  // reach exactly 0.5: 2 -> 2
  CHECK(edge_of("past_2", small, sphere(0.15, 0.0501)) == 4);  // just past: 4
  // The root link's own shapes count, and a shape's radius.
  CHECK(edge_of("root_far", sphere(1.2, 0.1), small) == 4);  // reach 1.3: 3.6 -> 4
  CHECK(edge_of("root_radius", sphere(1.2, 0.35), small) == 8);  // reach 1.55: 4.1 -> 8
  // A capsule (cylinder) reaches its farther end plus its radius.
  CHECK(edge_of("cylinder", small, "<collision><origin xyz=\"0.5 0 0\" rpy=\"0 1.5707963267948966 0\"/><geometry><cylinder "
                                   "radius=\"0.3\" length=\"1\"/></geometry></collision>") == 8);  // 0.3 + 1 + 0.3 = 1.6: 4.2 -> 8
  // A box reaches its centre's distance plus its half-diagonal.
  CHECK(edge_of("box", small, "<collision><origin xyz=\"0.5 0 0\"/><geometry><box size=\"1.2 1.6 0\"/></geometry></collision>") ==
        8);  // 0.3 + 0.5 + 1.0 = 1.8: 4.6 -> 8
  // A rounded box reaches its radius further.
  CHECK(edge_of("rounded_box", small, "<collision><origin xyz=\"0.1 0 0\"/><geometry><box size=\"0.6 0.8 0\"/></geometry></collision>",
                0.7) == 8);  // 0.3 + 0.1 + 0.5 + 0.7 = 1.6: 4.2 -> 8 (less the radius, 0.2: 1.4 -> 2)
}

// Found by the full mutation run of the file formats on 4b4d0a8: a shape's
// 100 m and a radius's 10 m each refused when met exactly (`<` for `<=`)
// survived.
TEST_CASE("URDF REQ-URDF-4: a shape exactly 100 m from its link and a radius of exactly 10 m import, the next double past either is refused", "[urdf]") {
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_edges";
  const auto write = FileWriter(dir);
  const auto robot = [&](const std::string& name, const std::string& x, const std::string& radius) {
    return ImportUrdf(write(name + ".urdf", "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n<link name=\"a\">\n<collision><origin xyz=\"" +
                                                x + " 0 0\"/><geometry><sphere radius=\"" + radius +
                                                "\"/></geometry></collision></link>\n</robot>\n"),
                      {});
  };
  auto at = robot("at_100", "100", "0.1");
  INFO((at ? "" : at.error().message));
  REQUIRE(at);
  CHECK(at.value().robot.links[0].primitives.at(0).shape_L.a == Vec3(100, 0, 0));
  auto past = robot("past_100", "100.00000000000001", "0.1");
  REQUIRE_FALSE(past);
  CHECK_THAT(past.error().message, Catch::Contains("the shape reaches more than 100 m from its link's frame"));
  auto ten = robot("radius_10", "0", "10");
  INFO((ten ? "" : ten.error().message));
  REQUIRE(ten);
  CHECK(ten.value().robot.links[0].primitives.at(0).shape_L.radius == 10);
  auto over = robot("radius_past_10", "0", "10.000000000000002");
  REQUIRE_FALSE(over);
  CHECK_THAT(over.error().message, Catch::Contains("m, over 10 m (lengths are in metres)"));
}

// Found by the full mutation run on 4b4d0a8: a lattice point at right
// angles to a capsule's core given to the cap at a (`>` for `>=`) survived.
// The cap at b takes the points d with d.u >= 0 (docs/formats.md, "Fits"):
// for a core along y the lattice's first point (phi = 0) has d.u = 0.
TEST_CASE("URDF meshes: a capsule's cap at b samples the lattice's points at right angles to its core", "[urdf]") {
  const double r = 0.1, L = 0.2, K = 10;
  const Primitive cap = Primitive::Capsule(Vec3(0, 0, 0), Vec3(0, L, 0), r).value();
  const double z0 = 1 - 1.0 / 600;
  const Vec3 d0(std::sqrt(1 - z0 * z0), 0, z0);
  // One vertex far along -d0: of every sample, b + r d0 is the farthest
  // from it (the side's rings and the other lattice points are nearer).
  const std::vector<Vec3> q = {-K * d0};
  const double want = (cap.b + r * d0 - q[0]).norm();
  CHECK(urdf_detail::Slack(cap, q, {}) == Approx(want).epsilon(1e-14));
}

// Found by the full mutation run on 4b4d0a8: the side's rings stopping one
// short of b (`<` for `<=`) survived. The side is sampled by 17 rings, at
// a + (i/16)(b - a) for i = 0..16, of 32 points r (cos phi e1 + sin phi e2)
// with e1 = u.unitOrthogonal() (docs/formats.md, "Fits").
TEST_CASE("URDF meshes: a capsule's side is sampled up to the ring at b", "[urdf]") {
  const double r = 0.1, L = 0.2, K = 10;
  const Vec3 a(0, 0, 0), b(0, 0, L), u = Vec3::UnitZ(), e1 = u.unitOrthogonal();
  const Primitive cap = Primitive::Capsule(a, b, r).value();
  // One vertex level with a, far along -e1: the ring at b's point b + r e1
  // is the farthest sample (the lower rings are nearer along the core, the
  // cap's lattice points lie off e1).
  const std::vector<Vec3> q = {a - K * e1};
  const double want = (b + r * e1 - q[0]).norm();
  CHECK(urdf_detail::Slack(cap, q, {}) == Approx(want).epsilon(1e-14));
  // And from the ring at a (the first ring skipped survived too): level
  // with b, the ring at a's point a + r e1 is the farthest.
  const std::vector<Vec3> p = {b - K * e1};
  CHECK(urdf_detail::Slack(cap, p, {}) == Approx((a + r * e1 - p[0]).norm()).epsilon(1e-14));
}

namespace {
// The slack's samples of a primitive's surface as docs/formats.md ("Fits")
// states them, written out again.
std::vector<Vec3> DocumentedSamples(const Primitive& p) {
  std::vector<Vec3> lattice, out;
  for (int i = 0; i < 600; ++i) {
    const double z = 1 - 2 * (i + 0.5) / 600, rr = std::sqrt(1 - z * z), phi = M_PI * (3 - std::sqrt(5.0)) * i;
    lattice.emplace_back(rr * std::cos(phi), rr * std::sin(phi), z);
  }
  if (p.kind == CoreKind::kPoint) {
    for (const Vec3& d : lattice) out.push_back(p.a + p.radius * d);
  } else if (p.kind == CoreKind::kSegment) {
    const Vec3 ax = p.b - p.a, u = ax.normalized(), e1 = u.unitOrthogonal(), e2 = u.cross(e1);
    for (const Vec3& d : lattice) out.push_back((d.dot(u) >= 0 ? p.b : p.a) + p.radius * d);
    for (int i = 0; i <= 16; ++i)
      for (int k = 0; k < 32; ++k)
        out.push_back(p.a + ax * (i / 16.0) + p.radius * (std::cos(2 * M_PI * k / 32) * e1 + std::sin(2 * M_PI * k / 32) * e2));
  } else {
    for (int f = 0; f < 3; ++f)
      for (const int sign : {-1, 1})
        for (int i = 0; i <= 10; ++i)
          for (int j = 0; j <= 10; ++j) {
            Vec3 l;
            l[f] = sign * (p.half[f] + p.radius);
            l[(f + 1) % 3] = p.half[(f + 1) % 3] * (2 * i / 10.0 - 1);
            l[(f + 2) % 3] = p.half[(f + 2) % 3] * (2 * j / 10.0 - 1);
            out.push_back(p.a + p.R * l);
          }
  }
  return out;
}

// The largest over the samples of the least distance to a point of v: the
// slack of a mesh with no triangles, by its definition.
double LargestLeastDistance(const std::vector<Vec3>& samples, const std::vector<Vec3>& v) {
  double worst = 0;
  for (const Vec3& x : samples) {
    double d = INFINITY;
    for (const Vec3& y : v) d = std::min(d, (x - y).norm());
    worst = std::max(worst, d);
  }
  return worst;
}
}  // namespace

// The slack is the largest distance from the documented samples, for a
// sphere, a capsule and a rounded box: from one vertex all around each (the
// farthest sample is then on a cap, a rim or a corner), and from a few
// vertices inside each (then any sample may be the farthest from them all).
TEST_CASE("URDF meshes: the slack is the largest distance from the documented samples of each shape", "[urdf]") {
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const std::vector<Primitive> shapes = {Primitive::Sphere(Vec3(0.1, -0.2, 0.3), 0.15).value(),
                                         Primitive::Capsule(Vec3(0.1, 0, 0), Vec3(-0.2, 0.3, 0.25), 0.07).value(),
                                         Primitive::Box(Vec3(0.05, 0.1, -0.1), R, Vec3(0.2, 0.1, 0.05), 0.02).value()};
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const Primitive& p : shapes) {
    const std::vector<Vec3> samples = DocumentedSamples(p);
    const Vec3 mid = (p.a + p.b) / 2;
    for (int n = 0; n < 240; ++n) {
      std::vector<Vec3> v;
      if (n < 60) {
        v.push_back(p.a + (0.3 + 2.0 * (n % 3)) * Vec3(g(rng), g(rng), g(rng)).normalized());
      } else {  // 2 to 7 vertices, each a sample pulled a random part of the way to the core's middle
        for (int k = 0; k < 2 + n % 6; ++k) {
          const Vec3& s = samples[static_cast<std::size_t>(unit(rng) * static_cast<double>(samples.size())) % samples.size()];
          v.push_back(mid + (0.2 + 0.7 * unit(rng)) * (s - mid));
        }
      }
      const double want = LargestLeastDistance(samples, v);
      INFO("kind " << static_cast<int>(p.kind) << " trial " << n);
      // Bit for bit: the same samples, computed by the same operations, and
      // the distance to a lone vertex is |x - y| (a mirror image of a ring or
      // of a box's grid, equal as a set, differs in the last bits).
      CHECK(urdf_detail::Slack(p, v, {}) == want);
    }
  }
}

// Found by the full mutation run of the file formats on 4b4d0a8: a cover
// met only below its target (`<` for `<=`) survived, and so did a zero
// capsule core's axis taken as its normalized zero vector.
TEST_CASE("URDF meshes: a cover whose slack equals its target meets it, and a capsule of no length is sampled as a sphere", "[urdf]") {
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_met";
  const auto write = FileWriter(dir);
  const std::string mesh = write("tetra.obj", "v 0 0 0\nv 0.2 0 0\nv 0 0.1 0\nv 0 0 0.05\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n");
  const std::string urdf = write("met.urdf", "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n<link name=\"a\">\n<collision><geometry>"
                                             "<mesh filename=\"" + mesh + "\"/></geometry></collision></link>\n</robot>\n");
  auto first = ImportUrdf(urdf, {});
  INFO((first ? "" : first.error().message));
  REQUIRE(first);
  REQUIRE(first.value().fits.size() == 1);
  const double slack = first.value().fits[0].slack_m;
  REQUIRE(slack > 0);
  for (const double target : {slack, std::nextafter(slack, 0.0)}) {
    UrdfOptions o;
    o.fit_slack_m = target;
    auto r = ImportUrdf(urdf, o);
    REQUIRE(r);
    REQUIRE(r.value().fits.size() == 1);
    const MeshFit& f = r.value().fits[0];
    CHECK(f.slack_m == slack);  // one primitive either way: the same fit
    CHECK(f.target_m == target);
    CHECK(f.met == (target == slack));
  }
  // A capsule whose core has no length has the sphere's surface: its
  // slack is finite and within the samples' spacing of the sphere's.
  const Vec3 c(0.05, 0.02, 0.01);
  const std::vector<Vec3> v = {Vec3(0, 0, 0), Vec3(0.2, 0, 0), Vec3(0, 0.1, 0), Vec3(0, 0, 0.05)};
  const std::vector<std::array<int, 3>> t = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  const Primitive ball = Primitive::Sphere(c, 0.2).value();
  const Primitive stub = Primitive::Capsule(c, c, 0.2).value();
  REQUIRE(stub.kind == CoreKind::kSegment);
  const double s_ball = urdf_detail::Slack(ball, v, t), s_stub = urdf_detail::Slack(stub, v, t);
  INFO(s_ball << " " << s_stub);
  CHECK(std::isfinite(s_stub));
  CHECK(s_stub >= s_ball);
  CHECK(s_stub <= s_ball + 0.2 * 0.15);
}

// Found by the full mutation run of the file formats on 4b4d0a8: the mesh
// vertices' limit as `>=` survived (no test had a mesh at or past 100 m).
TEST_CASE("URDF meshes: a vertex 100 m from its link imports, one just past it is refused with a hint at millimetres", "[urdf]") {
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_far_mesh";
  const auto write = FileWriter(dir);
  const auto robot = [&](const std::string& x, const std::string& scale) {
    const std::string mesh = write("far_" + x + ".obj", "v 0 0 0\nv " + x + " 0 0\nv 0 0.1 0\nv 0 0 0.05\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n");
    return write("far_" + x + "_" + scale + ".urdf",
                 "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n<link name=\"a\">\n<collision><geometry><mesh filename=\"" +
                     mesh + "\" scale=\"" + scale + " " + scale + " " + scale + "\"/></geometry></collision></link>\n</robot>\n");
  };
  // 100 and the next float above it (assimp reads OBJ vertices as floats).
  auto at = ImportUrdf(robot("100", "1"), {});
  INFO((at ? "" : at.error().message));
  REQUIRE(at);
  REQUIRE(at.value().fits.size() == 1);
  auto past = ImportUrdf(robot("100.00001", "1"), {});
  REQUIRE_FALSE(past);
  CHECK_THAT(past.error().message, Catch::Contains("reaches more than 100 m from the link (is it in millimetres? use scale)"));
  // The same vertex in millimetres, scaled.
  auto mm = ImportUrdf(robot("100.00001", "0.001"), {});
  INFO((mm ? "" : mm.error().message));
  CHECK(mm);
}

// Found by the full mutation run of the file formats on 4b4d0a8: a fit's
// collision index left at 0 survived (every mesh of the shared robots is
// its link's first collision).
TEST_CASE("URDF meshes: a fit names its link and the index of its <collision> there", "[urdf]") {
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_fit_index";
  const auto write = FileWriter(dir);
  const std::string mesh = write("tetra.obj", "v 0 0 0\nv 0.2 0 0\nv 0 0.1 0\nv 0 0 0.05\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n");
  const std::string m = "<collision><geometry><mesh filename=\"" + mesh + "\"/></geometry></collision>";
  const std::string ball = "<collision><geometry><sphere radius=\"0.03\"/></geometry></collision>";
  auto r = ImportUrdf(write("index.urdf", "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n<link name=\"a\">" + m +
                                              "</link>\n<link name=\"b\">" + ball + ball + m + ball + m +
                                              "</link>\n<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/>"
                                              "<child link=\"b\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" "
                                              "velocity=\"1\" effort=\"1\"/></joint>\n</robot>\n"),
                      {});
  INFO((r ? "" : r.error().message));
  REQUIRE(r);
  const auto& fits = r.value().fits;
  REQUIRE(fits.size() == 3);
  CHECK(fits[0].link == "a");
  CHECK(fits[0].collision == 0);
  CHECK(fits[1].link == "b");
  CHECK(fits[1].collision == 2);
  CHECK(fits[2].link == "b");
  CHECK(fits[2].collision == 4);
}

// What published files hold (docs/formats.md, "Velocity limits" and
// "Names"): each class that was refused now imports, as its rule says.
TEST_CASE("URDF REQ-URDF-6: published velocity limits, missing limits, '/' in names and empty package names", "[urdf]") {
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "urdf_real_files";
  const auto write = FileWriter(dir);
  write("tri.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.1 0 0\nvertex 0 0.1 0\nendloop\nendfacet\nendsolid t\n");
  const auto urdf = [](const std::string& link_b, const std::string& joint_inner, const std::string& type = "revolute",
                       const std::string& geometry = "<sphere radius=\"0.1\"/>") {
    return "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"" + link_b +
           "\"><collision><geometry>" + geometry + "</geometry></collision></link>\n<joint name=\"j\" type=\"" + type +
           "\"><parent link=\"a\"/><child link=\"" + link_b + "\"/><axis xyz=\"0 0 1\"/>" + joint_inner + "</joint>\n</robot>\n";
  };
  const auto limit = [](const std::string& velocity) {
    return "<limit lower=\"-1\" upper=\"1\" velocity=\"" + velocity + "\" effort=\"1\"/>";
  };
  const auto has_note = [](const UrdfRobot& r, const std::string& text) {
    return std::any_of(r.notes.begin(), r.notes.end(), [&](const std::string& n) { return n.find(text) != std::string::npos; });
  };
  const auto budget = [](const RobotSpec& robot) {
    Scene s;
    s.source = "test.json";
    s.robots.push_back(robot);
    return DeriveSafetyBudget(s);
  };
  SECTION("velocity 0, absent, or a placeholder: no limit, a note naming the joint, and the scene refused until a bound is given") {
    struct Case {
      std::string file, inner, type, note;
    };
    const std::vector<Case> cases = {
        {"zero.urdf", limit("0"), "revolute", "velocity limit 0 rad/s is not used for the speed bound (not a limit)"},
        {"placeholder.urdf", limit("10000"), "revolute", "velocity limit 10000 rad/s is not used for the speed bound (a placeholder"},
        {"placeholder100.urdf", limit("100"), "revolute", "velocity limit 100 rad/s is not used"},
        {"prismatic_placeholder.urdf", "<limit lower=\"0\" upper=\"0.1\" velocity=\"30\" effort=\"1\"/>", "prismatic",
         "velocity limit 30 m/s is not used"},
        // Exactly 10 m/s, the prismatic placeholder's threshold (listed among
        // the mutants the full run of the file formats had still to judge).
        {"prismatic_placeholder10.urdf", "<limit lower=\"0\" upper=\"0.1\" velocity=\"10\" effort=\"1\"/>", "prismatic",
         "velocity limit 10 m/s is not used"},
        {"continuous_no_limit.urdf", "", "continuous", "velocity limit absent is not used for the speed bound (not a limit)"},
        {"revolute_no_limit.urdf", "", "revolute", "has no <limit>: imported without position limits"},
    };
    for (const Case& c : cases) {
      INFO(c.file);
      auto r = ImportUrdf(write(c.file, urdf("b", c.inner, c.type)), {});
      INFO((r ? "" : r.error().message));
      REQUIRE(r);
      CHECK(std::isnan(r.value().robot.joints[0].velocity));
      if (c.inner.empty()) CHECK((std::isinf(r.value().robot.joints[0].lower) && std::isinf(r.value().robot.joints[0].upper)));
      CHECK(has_note(r.value(), "joint \"j\""));
      CHECK(has_note(r.value(), c.note));
      auto refused = budget(r.value().robot);
      REQUIRE_FALSE(refused);
      CHECK(refused.error().message.find("joints \"j\" have no usable velocity limit") != std::string::npos);
      CHECK(refused.error().message.find("max_speed_mps") != std::string::npos);
      // A bound from the user: the robot's own, or the joint's on import.
      RobotSpec bounded = r.value().robot;
      bounded.max_speed_mps = 1.5;
      REQUIRE(budget(bounded));
      CHECK(budget(bounded).value().robots[0].speed_mps == 1.5);
      UrdfOptions o;
      o.joint_velocity = {{"j", 2.0}};
      auto given = ImportUrdf(write(c.file, urdf("b", c.inner, c.type)), o);
      REQUIRE(given);
      CHECK(given.value().robot.joints[0].velocity == 2.0);
      CHECK_FALSE(has_note(given.value(), "is not used for the speed bound"));
      CHECK(budget(given.value().robot));
    }
  }
  SECTION("a genuine limit above the old 50 rad/s ceiling is used as it is") {
    auto r = ImportUrdf(write("laikago.urdf", urdf("b", limit("52.4"))), {});
    REQUIRE(r);
    CHECK(r.value().robot.joints[0].velocity == 52.4);
    CHECK(r.value().notes.empty());
    CHECK(budget(r.value().robot));
  }
  SECTION("a velocity given for a joint the URDF lacks is refused, naming it") {
    UrdfOptions o;
    o.joint_velocity = {{"head_pan", 1.0}};
    auto r = ImportUrdf(write("good.urdf", urdf("b", limit("1"))), o);
    REQUIRE_FALSE(r);
    CHECK(r.error().message.find("a velocity was given for \"head_pan\", which is not a moving joint") != std::string::npos);
  }
  SECTION("a velocity given by the prefixed name, by the URDF's name, or twice names the joint, and the last holds") {
    UrdfOptions o;
    o.prefix = "p_";
    o.joint_velocity = {{"p_j", 1.0}, {"j", 3.0}};
    auto r = ImportUrdf(write("named.urdf", urdf("b", limit("0"))), o);
    INFO((r ? "" : r.error().message));
    REQUIRE(r);
    CHECK(r.value().robot.joints[0].velocity == 3.0);
    CHECK_FALSE(has_note(r.value(), "is not used for the speed bound"));
    o.joint_velocity = {{"j", 3.0}, {"zz", 1.0}, {"p_j", 2.0}, {"yy", 1.0}};
    auto bad = ImportUrdf(write("named2.urdf", urdf("b", limit("0"))), o);
    REQUIRE_FALSE(bad);
    CHECK(bad.error().message.find("a velocity was given for \"zz\", \"yy\", which is not a moving joint") != std::string::npos);
  }
  SECTION("a scene's URDF entry gives joints their velocity, each in [1e-9, 1e9], both ends included") {
    // Found by the mutation run: no test gave a velocity in a scene, so the
    // scene reader's loop over "joint_velocity" and its range never ran.
    const std::string robot = write("scene_velocity.urdf", urdf("b", limit("0")));
    const auto scene = [&](const std::string& velocity) {
      return LoadScene(write("scene_velocity.json", R"({"workspace": {"origin_m": [-4, -4, -4], "edge_m": 8}, "timing": {"cycle_s": 0.01},
 "robots": [{"urdf": ")" + robot + R"(", "joint_velocity": )" + velocity + "}]}"));
    };
    for (const char* v : {"2.5", "1e-9", "1e9"}) {
      INFO(v);
      auto sc = scene(std::string("{\"j\": ") + v + "}");
      INFO((sc ? "" : sc.error().message));
      REQUIRE(sc);
      CHECK(sc.value().robots.at(0).joints.at(0).velocity == std::stod(v));
    }
    for (const char* v : {"0", "9e-10", "1.5e9"}) {
      INFO(v);
      auto sc = scene(std::string("{\"j\": ") + v + "}");
      REQUIRE_FALSE(sc);
      CHECK_THAT(sc.error().message, Catch::Contains("robots[0].joint_velocity.j (line 2)") && Catch::Contains("is outside [1e-09, 1000000000]"));
    }
    auto list = scene("[2.5]");
    REQUIRE_FALSE(list);
    CHECK_THAT(list.error().message, Catch::Contains("robots[0].joint_velocity (line 2): expected an object {\"joint\": velocity"));
    // The cover's options have their ranges too: at most 1000 parts per
    // mesh, a slack of at most 10 m (on this robot of one sphere, a range
    // moved is seen at once, not after a long import).
    const auto fit = [&](const std::string& extra) {
      return LoadScene(write("scene_fit.json", R"({"workspace": {"origin_m": [-4, -4, -4], "edge_m": 8}, "timing": {"cycle_s": 0.01},
 "robots": [{"urdf": ")" + robot + R"(", "joint_velocity": {"j": 1})" + extra + "}]}"));
    };
    CHECK(fit(R"(, "fit_max_primitives": 1000, "fit_slack_m": 10)"));
    auto many = fit(R"(, "fit_max_primitives": 1001)");
    REQUIRE_FALSE(many);
    CHECK_THAT(many.error().message, Catch::Contains("robots[0].fit_max_primitives (line 2): 1001 is outside [1, 1000]"));
    auto wide = fit(R"(, "fit_slack_m": 10.5)");
    REQUIRE_FALSE(wide);
    CHECK_THAT(wide.error().message, Catch::Contains("robots[0].fit_slack_m (line 2): 10.5 is outside [0, 10]"));
  }
  SECTION("a joint without a type is urdfdom's to refuse (the revolute-without-limit repair does not touch it)") {
    std::string text = urdf("b", limit("1"));
    text.replace(text.find(" type=\"revolute\""), std::string(" type=\"revolute\"").size(), "");
    auto r = ImportUrdf(write("no_type.urdf", text), {});
    REQUIRE_FALSE(r);
    INFO(r.error().message);
    CHECK(r.error().message.find("no_type.urdf: urdfdom refused") != std::string::npos);
  }
  SECTION("a prismatic joint without <limit> has no bounded travel: refused (by urdfdom, or after it)") {
    auto r = ImportUrdf(write("prismatic_no_limit.urdf", urdf("b", "", "prismatic")), {});
    REQUIRE_FALSE(r);
    const std::string& m = r.error().message;
    CHECK((m.find("has no bounded travel") != std::string::npos || m.find("urdfdom refused") != std::string::npos));
  }
  SECTION("'/' in a link name is percent-escaped, reversibly, and noted") {
    auto r = ImportUrdf(write("slash.urdf", urdf("iris__/imu_link", limit("1"))), {});
    INFO((r ? "" : r.error().message));
    REQUIRE(r);
    const RobotSpec& robot = r.value().robot;
    REQUIRE(robot.links.size() == 2);
    CHECK(robot.links[1].name == "iris__%2Fimu_link");
    REQUIRE_FALSE(robot.links[1].primitives.empty());
    CHECK(robot.links[1].primitives[0].name.find("iris__%2Fimu_link") != std::string::npos);
    CHECK(UnescapeName(robot.links[1].name) == "iris__/imu_link");
    CHECK(has_note(r.value(), "link \"iris__/imu_link\" holds '/'"));
    CHECK(EscapeName("50%/x") == "50%25%2Fx");
    CHECK(UnescapeName(EscapeName("50%/x%2F")) == "50%/x%2F");
    CHECK(EscapeName("plain_name") == "plain_name");
    CHECK(UnescapeName("%2") == "%2");
  }
  SECTION("package:///NAME/... (an empty package name) is read as package://NAME/...") {
    const std::string mesh = "<mesh filename=\"package:///erd/tri.stl\"/>";
    UrdfOptions o;
    o.packages = {{"erd", dir.string()}};
    auto r = ImportUrdf(write("empty_package.urdf", urdf("b", limit("1"), "revolute", mesh)), o);
    INFO((r ? "" : r.error().message));
    REQUIRE(r);
    REQUIRE(r.value().fits.size() == 1);
    CHECK(r.value().fits[0].file == (dir / "tri.stl").string());
    auto missing = ImportUrdf(write("empty_package_unknown.urdf", urdf("b", limit("1"), "revolute", mesh)), {});
    REQUIRE_FALSE(missing);
    CHECK(missing.error().message.find("empty package name is read as package://erd/...") != std::string::npos);
    CHECK(missing.error().message.find("--package erd=DIR") != std::string::npos);
    auto bare = ResolveUrdfUri("package:///", "x.urdf", {});
    REQUIRE_FALSE(bare);
    CHECK(bare.error().message.find("package://NAME/") != std::string::npos);
  }
  SECTION("a scene file's velocity: null round-trips, and any finite positive value is read") {
    auto r = ImportUrdf(write("zero2.urdf", urdf("b", limit("0"))), {});
    REQUIRE(r);
    Scene s;
    s.source = "round.json";
    RobotSpec robot = r.value().robot;
    robot.max_speed_mps = 1.0;
    s.robots.push_back(robot);
    const std::string text = WriteScene(s);
    CHECK(text.find("\"velocity\": null") != std::string::npos);
    auto back = ParseScene(text, "round.json");
    INFO((back ? "" : back.error().message));
    REQUIRE(back);
    CHECK(std::isnan(back.value().robots[0].joints[0].velocity));
    std::string fast = text;
    fast.replace(fast.find("\"velocity\": null"), 16, "\"velocity\": 60");
    auto read = ParseScene(fast, "fast.json");
    INFO((read ? "" : read.error().message));
    REQUIRE(read);
    CHECK(read.value().robots[0].joints[0].velocity == 60.0);
  }
}

// Found by the full mutation run of the file formats on 2340634: the sphere
// candidate's steps (199 of them, a step of 1/(k + 2), the last farthest
// vertex at a tie) survived. docs/formats.md states the steps, so the
// sphere's centre is checked bit for bit against them.
TEST_CASE("URDF meshes: the sphere candidate's centre is the documented 200 steps from the centroid, ties to the first vertex",
          "[urdf]") {
  // Three points of the equator and the poles: the centroid is exactly the
  // origin, and the first step's farthest vertex is a tie of (1, 0, 0) and
  // the poles (every squared distance exactly 1).
  const double h = std::sqrt(3.0) / 2;
  const std::vector<Vec3> v = {Vec3(1, 0, 0), Vec3(-0.5, h, 0), Vec3(-0.5, -h, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)};
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : v) c += x;
  c /= static_cast<double>(v.size());
  REQUIRE(c == Vec3::Zero());
  Vec3 s = c;
  for (int k = 1; k <= 200; ++k) {
    std::size_t far = 0;
    for (std::size_t i = 1; i < v.size(); ++i)
      if ((v[i] - s).squaredNorm() > (v[far] - s).squaredNorm()) far = i;
    if (k == 1) CHECK(far == 0);  // the first of the tied vertices
    s += (v[far] - s) / (k + 1.0);
  }
  const urdf_detail::Fit f = urdf_detail::FitPrimitive(v);
  INFO(f.kind << " radius " << f.shape.radius << " at " << f.shape.a.transpose() << " expected " << s.transpose());
  REQUIRE(std::string(f.kind) == "sphere");
  CHECK(f.shape.a == s);
  CHECK(f.shape.b == s);
  for (const Vec3& x : v) CHECK((x - s).norm() <= f.shape.radius);
}

// Found by the same run: capsules on the first principal axis and the
// frame's x axis left out survived (every test's capsule lay on another).
TEST_CASE("URDF meshes: a capsule is fitted on the frame's x axis when the principal axes lean off it", "[urdf]") {
  // A cylinder of radius 0.05 m along x from -0.3 to 0.3, and two more
  // points on its surface near opposite ends, on opposite sides: the
  // principal axis leans off x, the capsule on x holds them all at 0.05.
  std::vector<Vec3> v;
  for (int i = 0; i <= 12; ++i)
    for (int k = 0; k < 16; ++k) {
      const double phi = 2 * M_PI * k / 16;
      v.push_back(Vec3(-0.3 + 0.05 * i, 0.05 * std::cos(phi), 0.05 * std::sin(phi)));
    }
  for (int j = 0; j < 6; ++j) {
    v.push_back(Vec3(0.3, 0.05, 0));
    v.push_back(Vec3(-0.3, -0.05, 0));
  }
  const urdf_detail::Fit f = urdf_detail::FitPrimitive(v);
  const Vec3 d = (f.shape.b - f.shape.a).normalized();
  INFO(f.kind << " radius " << f.shape.radius << " core " << f.shape.a.transpose() << " to " << f.shape.b.transpose());
  REQUIRE(std::string(f.kind) == "capsule");
  CHECK(std::abs(d.x()) == 1.0);
  CHECK(f.shape.radius == Approx(0.05).epsilon(1e-6));
}

// Found by the full mutation run of the file formats on 2340634: the
// slack's tree split with std::nth_element's middle before the range
// (`begin() - mid`) survived. On most orders that call only reorders the
// range, and the tree stays valid; on an order that exhausts the
// introselect's depth limit, libstdc++ falls back to a heap selection that
// starts at the middle, outside the range. An adversary in the manner of
// McIlroy's ("A killer adversary for quicksort", 1999) finds such an order:
// it answers each comparison so that every pivot is among the largest
// elements left, so a selection that keeps the left part (as one with the
// middle at or before the range's start does) shrinks by few elements per
// partition. The tree built on that order must still give the least
// distance to the points.
TEST_CASE("URDF meshes: the slack's tree gives the least distance on an order that defeats the median-of-three pivot",
          "[urdf]") {
  constexpr int n = 64;
  std::vector<int> val(n, -1);  // -1: not yet fixed, below every fixed value
  int next = n - 1, candidate = -1;
  const auto cmp = [&](int x, int y) {
    if (val[x] < 0 && val[y] < 0) val[x == candidate ? x : y] = next--;
    if (val[x] < 0) candidate = x;
    else if (val[y] < 0) candidate = y;
    return val[x] < val[y];
  };
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::nth_element(order.begin(), order.begin(), order.end(), cmp);
  for (int& x : val)
    if (x < 0) x = next--;
  REQUIRE(next == -1);  // each of 0 .. n - 1 once
  // Points along x (the widest axis, where the tree splits) in that order,
  // a little off the axis so that no two are the same point.
  std::vector<Vec3> v;
  for (int i = 0; i < n; ++i) v.push_back(Vec3(0.01 * val[i], 0.001 * (i % 3), 0.001 * (i % 5)));
  const Primitive ball = Primitive::Sphere(Vec3(0.3, 0.05, -0.02), 0.1).value();
  const Primitive cap = Primitive::Capsule(Vec3(-0.1, 0, 0), Vec3(0.7, 0.02, 0), 0.03).value();
  for (const Primitive& p : {ball, cap}) {
    // The slack by its definition: the largest over the documented samples
    // of the least distance to a point, here with every point tried.
    CHECK(urdf_detail::Slack(p, v, {}) == LargestLeastDistance(DocumentedSamples(p), v));
  }
}

// Found by the full mutation run of the file formats on 18583c0: the
// candidates' comparison as `<=` survived (no test had candidates of equal
// volume). docs/formats.md: of candidates of equal volume the first in the
// stated order wins, so a fit is the same on every machine and every run.
TEST_CASE("URDF meshes: of candidates of equal volume the first wins, so a mesh of one point fits a box", "[urdf]") {
  // Every candidate of a single point is that point with the same certified
  // radius: the first, the box on the principal axes, wins.
  const std::vector<Vec3> v(3, Vec3(0.1, -0.2, 0.3));
  const urdf_detail::Fit f = urdf_detail::FitPrimitive(v);
  INFO(f.kind << " radius " << f.shape.radius);
  CHECK(std::string(f.kind) == "box");
  CHECK(f.shape.kind == CoreKind::kBox);
  CHECK(f.shape.a == v[0]);
  CHECK(f.shape.half == Vec3::Zero());
  CHECK(f.shape.radius >= 0);
  CHECK(f.shape.radius < 1e-12);
}

// Found by the same run: the winding number's start (1 for 0), its solid
// angles weighed 3 for 2, and its threshold 2 / pi for 2 pi survived. Only
// an open mesh tells them apart: a closed one's winding number is 0 or 1.
TEST_CASE("URDF meshes: a cover's point over an open plate is outside it, however much of the sky the plate fills", "[urdf]") {
  // A flat plate 1 m square (two triangles, their normals up) and a vertex
  // no triangle uses, 5 cm under its middle, on the side the faces look
  // away from. The cover splits the vertex off the plate; the vertex is 5 cm
  // from the plate, which fills 5.72 of the 4 pi steradians around it (its
  // signed solid angle, positive on that side): less than half, so it is
  // outside, and its part's slack is 5 cm. Each mutant above counts it
  // inside and reports a slack near 0.
  const double h = 0.05;
  const std::vector<Vec3> v = {Vec3(-0.5, -0.5, 0), Vec3(0.5, -0.5, 0), Vec3(0.5, 0.5, 0), Vec3(-0.5, 0.5, 0), Vec3(0, 0, -h)};
  const std::vector<std::array<int, 3>> t = {{0, 1, 2}, {0, 2, 3}};
  // The solid angle, as in docs/formats.md's winding number: 4 asin(a^2 / (a^2 + h^2)) for a square of half-side a.
  const double omega = 4 * std::asin(0.25 / (0.25 + h * h));
  REQUIRE(omega > 5.7);
  REQUIRE(omega < 2 * M_PI);
  const urdf_detail::Cover c = urdf_detail::FitCover(v, t, 1e-4, 3);
  INFO(c.parts.size() << " parts, slack " << c.slack_m);
  CHECK(c.parts.size() >= 2);
  CHECK(c.slack_m == Approx(h).epsilon(1e-6));
}

namespace {
// A box of half-extents h about c as a mesh appended to v and t: each face
// two triangles, counter-clockwise seen from outside (normals out); `lid`
// false leaves out the face at z = c.z + h.z.
void AppendBoxMesh(const Vec3& c, const Vec3& h, bool lid, std::vector<Vec3>* v, std::vector<std::array<int, 3>>* t) {
  const int o = static_cast<int>(v->size());
  for (int k = 0; k < 8; ++k) v->push_back(c + Vec3(k & 1 ? h.x() : -h.x(), k & 2 ? h.y() : -h.y(), k & 4 ? h.z() : -h.z()));
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int f = 0; f < 6; ++f) {
    if (!lid && f == 1) continue;
    t->push_back({o + faces[f][0], o + faces[f][1], o + faces[f][2]});
    t->push_back({o + faces[f][0], o + faces[f][2], o + faces[f][3]});
  }
}

// The cover's slack by its definition in docs/formats.md, from the parts a
// cover returns: the largest distance to the mesh's triangles from a
// documented sample of a part's surface that no other part holds (its
// point strictly within that part's radius less 1e-9 m, by the kernel's
// certified upper bound) and, when there are two parts or more, that is
// outside the mesh: its generalized winding number (the triangles' signed
// solid angles, van Oosterom and Strackee's formula, added) below 1/2.
// The triangles' signed solid angles added, written operation for operation
// as InsideMesh writes them, so that a point whose winding number is 1/2 up
// to rounding (a box's open face) rounds the same way here and there.
double ReferenceSolidAngle(const Vec3& x, const std::vector<Vec3>& v, const std::vector<std::array<int, 3>>& t) {
  double omega = 0;
  for (const auto& tr : t) {
    const Vec3 a = v[tr[0]] - x, b = v[tr[1]] - x, cc = v[tr[2]] - x;
    const double la = a.norm(), lb = b.norm(), lc = cc.norm();
    const double num = a.dot(b.cross(cc));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(cc) * la + cc.dot(a) * lb;
    omega += 2 * std::atan2(num, den);
  }
  return omega;
}

// The same slack of a list of parts' primitives. A mesh without triangles
// (vertices alone) is measured to its nearest vertex, as the fit measures it.
double ReferenceSlackOf(const std::vector<Primitive>& parts, const std::vector<Vec3>& v,
                        const std::vector<std::array<int, 3>>& t) {
  const auto winding_at_least_half = [&](const Vec3& x) { return ReferenceSolidAngle(x, v, t) >= 2 * M_PI; };
  double worst = 0;
  for (std::size_t i = 0; i < parts.size(); ++i)
    for (const Vec3& x : DocumentedSamples(parts[i])) {
      bool held = false;
      for (std::size_t j = 0; j < parts.size(); ++j) {
        if (j == i) continue;
        Primitive core = parts[j];
        core.radius = 0;
        if (CoreDistance(Primitive::Sphere(x, 0).value(), core).upper < parts[j].radius - 1e-9) held = true;
      }
      if (held || (parts.size() > 1 && winding_at_least_half(x))) continue;
      double d = INFINITY;
      for (const auto& tr : t) d = std::min(d, ReferenceTriangleDistance(x, v[tr[0]], v[tr[1]], v[tr[2]]));
      if (t.empty())
        for (const Vec3& p : v) d = std::min(d, (x - p).norm());
      worst = std::max(worst, d);
    }
  return worst;
}

double ReferenceCoverSlack(const urdf_detail::Cover& c, const std::vector<Vec3>& v, const std::vector<std::array<int, 3>>& t) {
  std::vector<Primitive> shapes;
  for (const auto& p : c.parts) shapes.push_back(p.fit.shape);
  return ReferenceSlackOf(shapes, v, t);
}
}  // namespace

// Found by the full mutation run of the file formats on 18583c0: the cover
// slack's condition with `&&` for `||` (every slack 0) and the winding
// number's threshold 3 pi for 2 pi survived: no test recomputed a cover's
// slack. Here it is recomputed from the parts for one part and for several,
// on a closed box and on a box without its lid (where points inside, near
// the opening, see between 2 pi and 3 pi of the sky filled by the mesh).
TEST_CASE("URDF meshes: a cover's slack is the documented largest distance from its parts' samples, open mesh or closed",
          "[urdf]") {
  // A box 0.4 x 0.3 x 0.2 m about the origin; `lid` false leaves out the
  // face at z = +0.1.
  const auto box = [](bool lid, std::vector<Vec3>* v, std::vector<std::array<int, 3>>* t) {
    AppendBoxMesh(Vec3::Zero(), Vec3(0.2, 0.15, 0.1), lid, v, t);
  };
  for (const bool lid : {true, false})
    for (const int max_parts : {1, 2, 4}) {
      std::vector<Vec3> v;
      std::vector<std::array<int, 3>> t;
      box(lid, &v, &t);
      const urdf_detail::Cover c = urdf_detail::FitCover(v, t, 1e-3, max_parts);
      const double want = ReferenceCoverSlack(c, v, t);
      INFO("lid " << lid << ", up to " << max_parts << " parts: " << c.parts.size() << " parts, slack " << c.slack_m
                  << ", recomputed " << want);
      CHECK(c.slack_m == Approx(want).epsilon(1e-9).margin(1e-12));
      if (max_parts == 1) {
        REQUIRE(c.parts.size() == 1);
        CHECK(c.slack_m == urdf_detail::Slack(c.parts[0].fit.shape, v, t));
        if (!lid) CHECK(c.slack_m > 0.1);  // the open face's middle, 0.15 m from the nearest wall
      }
    }
  // A triangle soup may hold a face twice (meshes do): its winding number
  // then reaches past 1/2 where one copy's does not. A square 1 m across
  // whose middle is dented 5 cm down, each of its four triangles twice,
  // their normals down (so that the sky above is filled with a positive
  // sign), and a vertex no triangle uses 5 cm over the middle.
  const auto soup = [](double dent, double over) {
    std::vector<Vec3> v = {Vec3(-0.5, -0.5, 0), Vec3(0.5, -0.5, 0), Vec3(0.5, 0.5, 0), Vec3(-0.5, 0.5, 0), Vec3(0, 0, -dent),
                           Vec3(0, 0, over)};
    std::vector<std::array<int, 3>> t;
    for (int copy = 0; copy < 2; ++copy)
      for (int k = 0; k < 4; ++k) t.push_back({k, 4, (k + 1) % 4});
    return std::pair{v, t};
  };
  {
    // One part, a box from the dent to the vertex: its top's middle is 10 cm
    // from the mesh and its corners 5 cm. That middle sees the soup fill
    // more than half the sky, but a cover of one part counts every sample:
    // its slack is the middle's.
    const auto [v, t] = soup(0.05, 0.05);
    REQUIRE(ReferenceSolidAngle(Vec3(0, 0, 0.05), v, t) > 2 * M_PI);
    const urdf_detail::Cover c = urdf_detail::FitCover(v, t, 1e-3, 1);
    INFO("one part: slack " << c.slack_m);
    REQUIRE(c.parts.size() == 1);
    CHECK(c.slack_m == Approx(ReferenceCoverSlack(c, v, t)).epsilon(1e-9));
    CHECK(c.slack_m > 0.09);
  }
  {
    // Flat, and the vertex 20 cm over it: the soup fills 8.3 of the 4 pi
    // steradians around it (between 2 pi and 3 pi), so the vertex is inside
    // by the winding number, and a cover that splits it off leaves it out.
    const auto [v, t] = soup(0.0, 0.2);
    const double omega = ReferenceSolidAngle(Vec3(0, 0, 0.2), v, t);
    REQUIRE(omega > 2 * M_PI);
    REQUIRE(omega < 3 * M_PI);
    const urdf_detail::Cover c = urdf_detail::FitCover(v, t, 1e-3, 3);
    INFO(c.parts.size() << " parts: slack " << c.slack_m);
    CHECK(c.parts.size() >= 2);
    CHECK(c.slack_m == Approx(ReferenceCoverSlack(c, v, t)).epsilon(1e-9).margin(1e-12));
    CHECK(c.slack_m < 0.01);
  }
}

namespace {
// The points of p from index `first` on, in lexicographic order.
std::vector<Vec3> SortedFrom(const std::vector<Vec3>& p, std::size_t first) {
  std::vector<Vec3> out(p.begin() + static_cast<std::ptrdiff_t>(first), p.end());
  std::sort(out.begin(), out.end(), [](const Vec3& a, const Vec3& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  return out;
}

// The cut points of a cover as docs/formats.md states the cutting, done
// again: with more than one part allowed, every triangle whose longest edge
// (the first of the longest, in the order ab, bc, ca) is longer than
// max(2 target, extent / 64) has that edge halved at its midpoint and both
// halves cut again, while the pieces made so far are at most 200 000.
// Returns the cut points (sorted), from the triangles taken last first.
std::vector<Vec3> DocumentedCuts(const std::vector<Vec3>& v0, const std::vector<std::array<int, 3>>& t, double target) {
  std::vector<Vec3> v = v0;
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (const Vec3& x : v0) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  const double edge = std::max(2 * target, (hi - lo).norm() / 64);
  std::vector<std::array<int, 3>> todo(t.begin(), t.end());
  std::size_t kept = 0;
  while (!todo.empty()) {
    const std::array<int, 3> tr = todo.back();
    todo.pop_back();
    int k = 0;
    double longest = 0;
    for (int e = 0; e < 3; ++e) {
      const double len = (v[tr[(e + 1) % 3]] - v[tr[e]]).norm();
      if (len > longest) longest = len, k = e;
    }
    if (longest <= edge || kept + todo.size() > 200000) {
      ++kept;
      continue;
    }
    const int a = tr[k], b = tr[(k + 1) % 3], c = tr[(k + 2) % 3];
    v.push_back((v[a] + v[b]) / 2);
    const int m = static_cast<int>(v.size()) - 1;
    todo.push_back({a, m, c});
    todo.push_back({m, b, c});
  }
  return SortedFrom(v, v0.size());
}

std::vector<Vec3> CoverCuts(const urdf_detail::Cover& c, std::size_t vertices) { return SortedFrom(c.points, vertices); }
}  // namespace

// Found by the full mutation run of the file formats on 18583c0: the
// extent as hi + lo, 1/64 as 1/65, and a triangle at exactly the cut length
// cut again (`<` for `<=`) survived: no test looked at the cut points.
TEST_CASE("URDF meshes: a cover's triangles are cut as documented, and one exactly at the cut length is not cut", "[urdf]") {
  // A triangle whose longest edge is 1 m: with a target of 0.5 m (cut length
  // 1 m) it is not cut; with a target just under, it is.
  const std::vector<Vec3> one = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 0.25, 0)};
  const std::vector<std::array<int, 3>> t1 = {{0, 1, 2}};
  const urdf_detail::Cover at = urdf_detail::FitCover(one, t1, 0.5, 2);
  CHECK(at.points.size() == one.size());
  const urdf_detail::Cover under = urdf_detail::FitCover(one, t1, std::nextafter(0.5, 0.0), 2);
  CHECK(under.points.size() == one.size() + 1);  // its 1 m edge halved once: the halves' edges are at most 0.56 m
  // The cut points of a mesh off the origin (so the extent is hi - lo, not
  // hi + lo), with the extent's 1/64 setting the cut length, and with the
  // target setting it; one part allowed cuts nothing.
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  AppendBoxMesh(Vec3(3.2, 2.15, 1.1), Vec3(0.2, 0.15, 0.1), true, &v, &t);
  for (const double target : {1e-4, 0.02, 0.05}) {
    const urdf_detail::Cover c = urdf_detail::FitCover(v, t, target, 2);
    const std::vector<Vec3> want = DocumentedCuts(v, t, target);
    INFO("target " << target << ": " << c.points.size() - v.size() << " cut points, documented " << want.size());
    CHECK(!want.empty());
    CHECK(CoverCuts(c, v.size()) == want);
  }
  CHECK(urdf_detail::FitCover(v, t, 1e-4, 1).points.size() == v.size());
  // A small triangle whose longest edge, 9.95 mm, is just under 1/64 of the
  // extent a vertex no triangle uses sets (0.64 m): it is not cut.
  const std::vector<Vec3> small = {Vec3(0, 0, 0), Vec3(0.0099, 0, 0), Vec3(0, 0.001, 0), Vec3(0.64, 0, 0)};
  const std::vector<std::array<int, 3>> ts = {{0, 1, 2}};
  REQUIRE((small[1] - small[2]).norm() < 0.64 / 64);
  REQUIRE((small[1] - small[2]).norm() > 0.6400008 / 65);
  CHECK(urdf_detail::FitCover(small, ts, 1e-4, 2).points.size() == small.size());
  CHECK(DocumentedCuts(small, ts, 1e-4).empty());
}

// Found by the same run: the cap on the pieces at 200 001, or reached at
// 200 000 (`>=` for `>`), survived. 100 triangles, each about 2 m long, cut
// to 1/64 of the extent would make about 250 000 pieces: the cap ends the
// cutting after exactly 200 002 - 100 cuts.
TEST_CASE("URDF meshes: a cover cuts its triangles into at most 200 002 pieces", "[urdf]") {
  std::vector<Vec3> v = {Vec3(0, 0, 1)};
  std::vector<std::array<int, 3>> t;
  for (int k = 0; k < 100; ++k) {
    const double phi = M_PI * k / 100;
    v.push_back(Vec3(std::cos(phi), std::sin(phi), 0));
    v.push_back(Vec3(-std::cos(phi), -std::sin(phi), 0));
    t.push_back({0, 2 * k + 1, 2 * k + 2});
  }
  const urdf_detail::Cover c = urdf_detail::FitCover(v, t, 1e-4, 2);
  CHECK(c.points.size() - v.size() == 200002 - t.size());
  CHECK(CoverCuts(c, v.size()) == DocumentedCuts(v, t, 1e-4));
}

// Found by the same run: the vertices no triangle uses counted from the
// second (the first left out) survived. A cover holds every vertex.
TEST_CASE("URDF meshes: a cover's parts hold every vertex, the first one too when no triangle uses it", "[urdf]") {
  const std::vector<Vec3> v = {Vec3(0.2, 0.9, 0.4), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0.1)};
  const std::vector<std::array<int, 3>> t = {{1, 2, 3}, {2, 4, 3}};
  for (const int max_parts : {1, 2, 4}) {
    const urdf_detail::Cover c = urdf_detail::FitCover(v, t, 1e-3, max_parts);
    std::set<int> held;
    for (const auto& p : c.parts) held.insert(p.vertices.begin(), p.vertices.end());
    INFO("up to " << max_parts << " parts");
    for (int i = 0; i < static_cast<int>(v.size()); ++i) CHECK(held.count(i) == 1);
  }
}

// Found by the full mutation run of the file formats on 18583c0: a cover
// kept on a tie of slack (`<=` for `<`, the most parts among equals) and one
// within its target only below it (`<` for `<=`) survived.
TEST_CASE("URDF meshes: a cover stops at a slack equal to its target, and keeps the fewest parts among equal slacks",
          "[urdf]") {
  // A box 0.4 x 0.3 x 0.2 m (closed, or without its lid at z = +0.1) and a
  // vertex no triangle uses, at x = `far`.
  const auto mesh = [](bool lid, double far, std::vector<Vec3>* v, std::vector<std::array<int, 3>>* t) {
    AppendBoxMesh(Vec3::Zero(), Vec3(0.2, 0.15, 0.1), lid, v, t);
    v->push_back(Vec3(far, 0, 0));
  };
  {
    // Two such boxes 1.5 m apart. A target as large as the one-primitive
    // fit's slack (the gap between them) is longer than every edge, so
    // nothing is cut and the first cover is that fit, bit for bit: with its
    // slack as the target, the cover stops there, although a box for each
    // would leave under 1 cm.
    std::vector<Vec3> v;
    std::vector<std::array<int, 3>> t;
    AppendBoxMesh(Vec3::Zero(), Vec3(0.2, 0.15, 0.1), true, &v, &t);
    AppendBoxMesh(Vec3(1.5, 0, 0), Vec3(0.2, 0.15, 0.1), true, &v, &t);
    const double one = urdf_detail::FitCover(v, t, 0.0, 1).slack_m;
    const urdf_detail::Cover at = urdf_detail::FitCover(v, t, one, 4);
    INFO("one part: slack " << one << "; " << at.parts.size() << " parts at that target");
    REQUIRE(one > 0.5);
    CHECK(at.parts.size() == 1);
    CHECK(at.slack_m == one);
    CHECK(urdf_detail::FitCover(v, t, std::nextafter(one, 0.0), 4).slack_m < 0.01);
  }
  {
    // The vertex 1.5 m away, the box open: split off, the vertex's part
    // holds the cover's slack at its distance from the box, 1.3 m, however
    // the box's part (of more slack than the target) is split after it. Of
    // the covers of equal slack the one of fewest parts is kept.
    std::vector<Vec3> v;
    std::vector<std::array<int, 3>> t;
    mesh(false, 1.5, &v, &t);
    const urdf_detail::Cover c = urdf_detail::FitCover(v, t, 1e-6, 6);
    INFO(c.parts.size() << " parts, slack " << c.slack_m);
    CHECK(c.slack_m == Approx(1.3).epsilon(1e-6));
    CHECK(c.parts.size() == 2);
  }
}

// Found by the full mutation run of the file formats on 18583c0: a split
// with one side empty taken (`&&` for `||`) survived. A side is empty only
// when a plane rounds onto the far end: two vertices one unit in the last
// place apart (1.5 and the next double), whose plane at two thirds rounds
// to the second. The cover must skip that plane, not fit a part of nothing.
TEST_CASE("URDF meshes: a cover of two vertices a rounding apart skips a plane that leaves one side empty", "[urdf]") {
  const double x1 = std::nextafter(1.5, 2.0);
  const std::vector<Vec3> v = {Vec3(1.5, 0, 0), Vec3(x1, 0, 0)};
  REQUIRE(1.5 + 2.0 / 3 * (x1 - 1.5) == x1);  // the plane at two thirds is the far end
  const urdf_detail::Cover c = urdf_detail::FitCover(v, {}, 0.0, 2);
  INFO(c.parts.size() << " parts, slack " << c.slack_m);
  REQUIRE(!c.parts.empty());
  std::set<int> held;
  for (const auto& p : c.parts) {
    CHECK(!p.vertices.empty());
    held.insert(p.vertices.begin(), p.vertices.end());
  }
  CHECK(held == std::set<int>{0, 1});
  CHECK(c.slack_m < 1e-9);
}

// Found by the full mutation run of the file formats on 18583c0: an element
// exactly on a split plane sent to the far side (`<` for `<=`) survived.
TEST_CASE("URDF meshes: an element exactly on a split plane goes with the elements below it", "[urdf]") {
  // Vertices no triangle uses, on the x axis: a dense run L from 0 to 0.98,
  // M = 1 (the middle of 0 to 2, the plane at a half), two at 1.3 and 1.33,
  // and a dense run R from 1.4 to 2. The principal axis is x, so the plane
  // at a half is x = 1 exactly, and M goes with the elements below it, L:
  // that split is the best, each part's gaps at most 7 cm. M sent above it
  // leaves a 30 cm gap in the upper part.
  std::vector<Vec3> v;
  for (int i = 0; i <= 49; ++i) v.push_back(Vec3(0.02 * i, 0, 0));
  const int m = static_cast<int>(v.size());
  v.push_back(Vec3(1, 0, 0));
  const int r1 = static_cast<int>(v.size());
  v.push_back(Vec3(1.3, 0, 0));
  v.push_back(Vec3(1.33, 0, 0));
  for (int i = 0; i <= 30; ++i) v.push_back(Vec3(1.4 + 0.02 * i, 0, 0));
  v.back() = Vec3(2, 0, 0);
  const urdf_detail::Cover c = urdf_detail::FitCover(v, {}, 1e-3, 2);
  REQUIRE(c.parts.size() == 2);
  const auto holds = [&](const urdf_detail::Part& p, int i) {
    return std::find(p.vertices.begin(), p.vertices.end(), i) != p.vertices.end();
  };
  const int near = holds(c.parts[0], 0) ? 0 : 1;
  INFO("slack " << c.slack_m);
  CHECK(holds(c.parts[near], m));
  CHECK(holds(c.parts[1 - near], r1));
  CHECK(c.slack_m < 0.04);
}

namespace {
// A cover's first split of a cloud of vertices (no triangles), as
// docs/formats.md states it, done again: each vertex is an element whose
// centroid is (x + x + x) / 3; the planes cross the principal axes of the
// centroids (the eigenvectors of their scatter matrix about their mean, as
// Eigen's SelfAdjointEigenSolver returns them, the least eigenvalue first) at
// a third, a half and two thirds of the centroids' extent along the axis; a
// side is the elements at or below the plane, the other those above; each
// side is fitted to its points; a split costs its two parts' slack plus
// `weight` times the cube root of their volumes added; the first split of
// least cost is taken, its side below the plane as the first part.
struct DocumentedSplit {
  std::vector<int> below, above;  // sorted vertex indices
  double slack = INFINITY;        // the two parts' slack
};

// `last_of_equals` takes the last split of least cost instead (a negative
// control: the tests count the clouds where that choice differs).
DocumentedSplit DocumentedFirstSplit(const std::vector<Vec3>& v, double weight, bool last_of_equals = false) {
  const std::size_t n = v.size();
  std::vector<Vec3> centroid(n);
  for (std::size_t i = 0; i < n; ++i) centroid[i] = (v[i] + v[i] + v[i]) / 3;
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : centroid) c += x;
  c /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& x : centroid) cov += (x - c) * (x - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const auto fit = [&](const std::vector<int>& idx) {
    std::vector<Vec3> pts;
    for (int i : idx) pts.push_back(v[i]);
    return urdf_detail::FitPrimitive(SortedFrom(pts, 0));
  };
  DocumentedSplit best;
  double best_cost = INFINITY;
  for (int k = 0; k < 3; ++k) {
    const Vec3 axis = eig.eigenvectors().col(k);
    double lo = INFINITY, hi = -INFINITY;
    for (const Vec3& x : centroid) lo = std::min(lo, axis.dot(x)), hi = std::max(hi, axis.dot(x));
    if (!(hi > lo)) continue;
    for (const double q : {1.0 / 3, 0.5, 2.0 / 3}) {
      const double plane = lo + q * (hi - lo);
      DocumentedSplit s;
      for (std::size_t i = 0; i < n; ++i) (axis.dot(centroid[i]) <= plane ? s.below : s.above).push_back(static_cast<int>(i));
      if (s.below.empty() || s.above.empty()) continue;
      const urdf_detail::Fit a = fit(s.below), b = fit(s.above);
      s.slack = ReferenceSlackOf({a.shape, b.shape}, v, {});
      const double cost = s.slack + weight * std::cbrt(a.volume_m3 + b.volume_m3);
      if (cost < best_cost || (last_of_equals && cost == best_cost)) best_cost = cost, best = s;
    }
  }
  return best;
}
}  // namespace

// Found by the full mutation run of the file formats on 18583c0: the split's
// volume weight 2e-3 for 1e-3, and a tie between two splits taken by the
// later (`<=` for `<`), survived: no test recomputed a split. Here the first
// split of random clouds of 2 to 15 vertices (flat, thin or round) is
// recomputed as documented and compared with the cover of at most two parts
// (kept when its slack is less than the single fit's). The counts check that
// the clouds tell the documented rule from those two: some clouds split
// otherwise with the weight 2e-3, and some tie two splits that are the same
// parts in the other order.
TEST_CASE("URDF meshes: a cloud's first split is the documented one: least slack plus 1e-3 of the parts' volume's cube root, "
          "the first of equals",
          "[urdf]") {
  std::mt19937 gen(20261225);
  const auto unit = [&] { return 2.0 * static_cast<double>(gen()) / 4294967296.0 - 1; };  // [-1, 1)
  int compared = 0, weight_decides = 0, order_decides = 0;
  // The first 400 clouds of the sequence, and two later ones (found by a
  // search) where the weight 2e-3 splits otherwise: that takes a slack
  // nearly equal between two splits, which is rare.
  for (int cloud = 0; cloud <= 2889; ++cloud) {
    const int n = 2 + static_cast<int>(gen() % 14);
    const double flat = std::array<double, 3>{0.0, 0.2, 1.0}[gen() % 3];
    std::vector<Vec3> v;
    for (int i = 0; i < n; ++i) {
      const double x = unit(), y = unit(), z = unit();
      v.emplace_back(x, y, flat * z);
    }
    if (cloud >= 400 && cloud != 644 && cloud != 2889) continue;
    const DocumentedSplit want = DocumentedFirstSplit(v, 1e-3);
    const double single = ReferenceSlackOf({urdf_detail::FitPrimitive(v).shape}, v, {});
    if (want.below.empty() || std::abs(want.slack - single) < 1e-9) continue;  // no split, or a near tie of 1 and 2 parts
    const urdf_detail::Cover c = urdf_detail::FitCover(v, {}, 0.0, 2);
    INFO("cloud " << cloud << " of " << n << " vertices: the documented split's slack " << want.slack << ", the single fit's "
                  << single << "; the cover's " << c.slack_m << " in " << c.parts.size() << " parts");
    ++compared;
    if (want.slack > single) {
      CHECK(c.parts.size() == 1);
      continue;
    }
    REQUIRE(c.parts.size() == 2);
    CHECK(c.parts[0].vertices == want.below);
    CHECK(c.parts[1].vertices == want.above);
    CHECK(c.slack_m == Approx(want.slack).epsilon(1e-9).margin(1e-12));
    const DocumentedSplit heavier = DocumentedFirstSplit(v, 2e-3);
    if (heavier.below != want.below && heavier.below != want.above) ++weight_decides;
    if (DocumentedFirstSplit(v, 1e-3, true).below != want.below) ++order_decides;
  }
  INFO(compared << " clouds compared");
  CHECK(compared > 390);
  CHECK(weight_decides == 2);
  CHECK(order_decides > 10);
}

// Found by the full mutation run of the file formats on 18583c0: the slack's
// search for a part that holds a sample started at the second part (`j = 1`),
// so that the first part held nothing of the others, and survived: in the
// covers tested the point a part holds of another was never the farthest.
// Here it is: two clouds of vertices on unit spheres 1.2 m apart, each
// without its points inside the other sphere. Each sphere's lens inside the
// other is empty of vertices, its middle about 0.9 m from the nearest; the
// two parts are fitted to the spheres' vertices, and each holds the other's
// lens.
TEST_CASE("URDF meshes: a part's samples that the first part holds are not counted in the cover's slack", "[urdf]") {
  const int n = 2000;
  const Vec3 centre[2] = {Vec3::Zero(), Vec3(1.2, 0, 0)};
  std::vector<Vec3> v;
  std::vector<int> sphere;
  for (int s = 0; s < 2; ++s)
    for (int i = 0; i < n; ++i) {
      const double z = 1 - 2 * (i + 0.5) / n, rr = std::sqrt(1 - z * z), phi = M_PI * (3 - std::sqrt(5.0)) * i;
      const Vec3 p = centre[s] + Vec3(z, rr * std::cos(phi), rr * std::sin(phi));
      if ((p - centre[1 - s]).norm() < 1) continue;
      v.push_back(p);
      sphere.push_back(s);
    }
  const double single = ReferenceSlackOf({urdf_detail::FitPrimitive(v).shape}, v, {});
  const urdf_detail::Cover c = urdf_detail::FitCover(v, {}, 0.1, 2);
  INFO(v.size() << " vertices; one part's slack " << single << "; the cover's " << c.slack_m << " in " << c.parts.size()
                 << " parts");
  REQUIRE(c.parts.size() == 2);
  CHECK(c.slack_m == Approx(ReferenceCoverSlack(c, v, {})).epsilon(1e-9));
  CHECK(c.slack_m < 0.1);
  CHECK(c.slack_m < single);
  for (const auto& p : c.parts) {
    std::set<int> of;
    for (int i : p.vertices) of.insert(sphere[i]);
    CHECK(of.size() == 1);  // each part one sphere's vertices
  }
  // The negative control: the lens counted, as it is when no part holds it.
  std::vector<Primitive> shapes = {c.parts[0].fit.shape, c.parts[1].fit.shape};
  double lens = 0;
  for (const Vec3& x : DocumentedSamples(shapes[1])) {
    Primitive core = shapes[0];
    core.radius = 0;
    if (CoreDistance(Primitive::Sphere(x, 0).value(), core).upper >= shapes[0].radius - 1e-9) continue;
    double d = INFINITY;
    for (const Vec3& p : v) d = std::min(d, (x - p).norm());
    lens = std::max(lens, d);
  }
  CHECK(lens > 0.5);
}

// Listed among the mutants the full run of the file formats had still to
// judge: the cut cover's radius margin (1e-9 m, docs/formats.md) was read
// by no test.
TEST_CASE("URDF meshes: a cut cover's parts are their points' fits with 1e-9 m more radius, an uncut one's exactly the fits",
          "[urdf]") {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  AppendBoxMesh(Vec3(0.1, -0.2, 0.3), Vec3(0.2, 0.15, 0.1), true, &v, &t);
  AppendBoxMesh(Vec3(0.6, 0.1, 0.3), Vec3(0.1, 0.1, 0.25), true, &v, &t);
  const std::size_t n = v.size();
  // A part's fit as docs/formats.md states it: to the unique points of its
  // triangles' corners (the first part, the whole mesh, to the vertices as
  // given), plus 1e-9 m of radius when a triangle was cut.
  const auto fit_of = [n](const urdf_detail::Cover& c, const urdf_detail::Part& p, bool first) {
    if (first) return urdf_detail::FitPrimitive(std::vector<Vec3>(c.points.begin(), c.points.begin() + n));
    std::vector<Vec3> pts;
    for (int i : p.vertices) pts.push_back(c.points[i]);
    pts = SortedFrom(pts, 0);
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    return urdf_detail::FitPrimitive(pts);
  };
  for (const int max_parts : {1, 3}) {
    const urdf_detail::Cover c = urdf_detail::FitCover(v, t, 1e-3, max_parts);  // two boxes: two parts
    const bool cut = c.points.size() > v.size();
    INFO("up to " << max_parts << " parts: " << c.parts.size() << " parts, " << c.points.size() << " points");
    CHECK(cut == (max_parts > 1));
    CHECK(c.parts.size() == (max_parts > 1 ? 2u : 1u));
    for (std::size_t i = 0; i < c.parts.size(); ++i) {
      const urdf_detail::Fit want = fit_of(c, c.parts[i], c.parts.size() == 1);
      const Primitive& got = c.parts[i].fit.shape;
      CHECK(got.a == want.shape.a);
      CHECK(got.b == want.shape.b);
      CHECK(got.radius == want.shape.radius + (cut ? 1e-9 : 0.0));
      CHECK(std::string(c.parts[i].fit.kind) == want.kind);
    }
  }
}
