// URDF and SRDF import: see include/octoguard/io/urdf.h and docs/formats.md,
// "Robots from URDF".
//
// tinyxml2 reads the file first: it gives the line of every element, checks
// what urdfdom does not (NaN, negative sizes, kinematic loops, a missing
// parent), and takes out Drake's <capsule> collisions, which urdfdom would
// refuse. urdfdom then builds the model from the same text. Fixed joints are
// merged into their parent link; every other joint becomes a kernel joint.
#include "octoguard/io/urdf.h"

#include "../names.h"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "mesh.h"

namespace octoguard {
namespace {

namespace fs = std::filesystem;

constexpr double kMaxLength = 100.0;  // m, as the scene file's
// A URDF velocity limit at or above these is a placeholder for "unlimited"
// (published files use 100, 1 000 or 10 000), not a limit to build the speed
// bound on (docs/formats.md, "Velocity limits").
constexpr double kPlaceholderRadS = 100.0;
constexpr double kPlaceholderMS = 10.0;

std::string Line(int line) { return line > 0 ? ":" + std::to_string(line) : ""; }

// The whole file, at most 16 MiB (a larger file, or an endless one such as
// /dev/zero, is refused after reading one byte past the limit).
std::string ReadText(const std::string& path, std::optional<Error>* err) {
  constexpr std::size_t kLimit = std::size_t{16} << 20;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *err = Error{path + ": cannot open the file"};
    return {};
  }
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kLimit) {
      *err = Error{path + ": the file is larger than 16 MiB, the limit for a robot description"};
      return {};
    }
  }
  if (in.bad()) *err = Error{path + ": read error"};
  return text;
}

// Captures urdfdom's messages (console_bridge) instead of printing them.
struct Capture : console_bridge::OutputHandler {
  std::string text;
  void log(const std::string& t, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) text += (text.empty() ? "" : "; ") + t;
  }
};

// The scene file's name rules (docs/formats.md, "Names"; octoguard::io's
// names.h: the same rules and decoder the scene reader uses), so that what
// is imported can be written as a scene and read back.
std::string NameIssue(const std::string& name, const char* forbidden) { return names::NameProblem(name, forbidden); }

bool Finite(const Pose& X) { return X.matrix().allFinite(); }

Pose ToPose(const urdf::Pose& p) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  X.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  return X;
}

// An <origin xyz rpy> read by tinyxml2 (Drake capsules, which urdfdom never sees).
bool ParseTriple(const char* s, Vec3* out) {
  if (!s) return true;
  std::istringstream in(s);
  in.imbue(std::locale::classic());
  std::string a, b, c, extra;
  if (!(in >> a >> b >> c) || (in >> extra)) return false;
  try {
    std::size_t n = 0;
    for (int k = 0; k < 3; ++k) {
      const std::string& w = k == 0 ? a : k == 1 ? b : c;
      (*out)[k] = std::stod(w, &n);
      if (n != w.size()) return false;
    }
  } catch (...) {
    return false;
  }
  return true;
}

// What tinyxml2 saw of one <collision>.
struct CollisionXml {
  int line = 0;
  bool drake_capsule = false;
  double radius = 0, length = 0;
  Pose X_UC = Pose::Identity();
};

struct LinkXml {
  int line = 0;
  std::vector<CollisionXml> collisions;
};

struct JointXml {
  int line = 0, order = 0;  // its line, and its place among the file's joints (a line may hold several)
  std::string parent, child;
  bool no_limit = false;  // a revolute joint without <limit>: given one for urdfdom, imported without limits
};

struct FilterGroup {
  int line = 0;
  std::vector<std::pair<std::string, int>> members;  // link, line
  std::vector<std::string> ignored;
};

struct UrdfXml {
  std::map<std::string, LinkXml> links;
  std::map<std::string, JointXml> joints;
  std::vector<FilterGroup> groups;
  std::map<std::string, int> group_index;
  int ignored_self_collision = 0, ignored_frames = 0;
};

class Importer {
 public:
  Importer(std::string path, const UrdfOptions& o) : path_(std::move(path)), o_(o) {}

  Result<UrdfRobot> Run() {
    std::error_code ec;
    if (!fs::is_regular_file(path_, ec)) return Error{path_ + ": no such file (a URDF)"};
    std::optional<Error> err;
    const std::string text = ReadText(path_, &err);
    if (err) return *err;
    return Run(text);
  }

  Result<UrdfRobot> Run(const std::string& text) {
    std::error_code ec;
    if (!o_.srdf.empty() && !fs::is_regular_file(o_.srdf, ec)) return Error{o_.srdf + ": no such file (an SRDF)"};
    if (text.find('\0') != std::string::npos) return Error{path_ + ": the file holds a NUL byte (is it a URDF?)"};
    tinyxml2::XMLDocument doc;
    if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
      return Error{path_ + Line(doc.ErrorLineNum()) + ": malformed XML: " + std::string(doc.ErrorStr() ? doc.ErrorStr() : "")};
    tinyxml2::XMLElement* root = doc.RootElement();
    if (!root || std::strcmp(root->Name(), "robot") != 0)
      return Error{path_ + ": expected a <robot> element at the top (is this a URDF?)"};
    if (auto e = Scan(root)) return *e;
    // urdfdom builds the model from the same document without the Drake capsules.
    tinyxml2::XMLPrinter printer;
    doc.Print(&printer);
    Capture cap;
    console_bridge::useOutputHandler(&cap);
    const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(printer.CStr());
    console_bridge::restorePreviousOutputHandler();
    if (!model) return Error{path_ + ": urdfdom refused the URDF: " + (cap.text.empty() ? "no reason given" : cap.text)};
    UrdfRobot out;
    RobotSpec& robot = out.robot;
    robot.name = o_.robot_name.empty() ? model->getName() : o_.robot_name;
    if (const std::string why = NameIssue(robot.name, "/,"); !why.empty())
      return Error{path_ + ": robot name \"" + robot.name + "\": " + why + " (give another with the robot's \"name\")"};
    robot.X_WB = o_.X_WB;
    robot.max_speed_mps = o_.max_speed_mps;
    if (!(o_.fit_slack_m >= 0) || !std::isfinite(o_.fit_slack_m))
      return Error{path_ + ": the fit's slack target " + Num(o_.fit_slack_m) + " m is not a finite number >= 0"};
    if (o_.fit_max_primitives < 1)
      return Error{path_ + ": at most " + std::to_string(o_.fit_max_primitives) +
                   " primitives per link: a link's meshes need at least one"};
    const urdf::LinkConstSharedPtr base = model->getRoot();
    if (!base) return Error{path_ + ": the URDF has no root link"};
    robot.links.push_back(LinkSpec{LinkName(base->name), {}});
    used_velocity_.assign(o_.joint_velocity.size(), 0);
    if (auto e = Visit(*model, base, 0, Pose::Identity(), &out)) return *e;
    std::string unknown;
    for (std::size_t g = 0; g < o_.joint_velocity.size(); ++g)
      if (!used_velocity_[g]) unknown += (unknown.empty() ? "\"" : ", \"") + o_.joint_velocity[g].first + "\"";
    if (!unknown.empty())
      return Error{path_ + ": a velocity was given for " + unknown + ", which is not a moving joint of the URDF"};
    if (auto e = NamePrimitives(&out)) return *e;
    if (auto e = FilterGroups(&out)) return *e;
    if (!o_.srdf.empty())
      if (auto e = Srdf(&out)) return *e;
    if (xml_.ignored_self_collision > 0)
      out.notes.push_back(std::to_string(xml_.ignored_self_collision) +
                          " <self_collision_checking> element(s) ignored: Drake's self-collision hint, not collision geometry");
    if (xml_.ignored_frames > 0)
      out.notes.push_back(std::to_string(xml_.ignored_frames) + " <frame> element(s) ignored: named frames carry no geometry");
    std::sort(out.compatible.begin(), out.compatible.end());
    out.compatible.erase(std::unique(out.compatible.begin(), out.compatible.end()), out.compatible.end());
    return out;
  }

 private:
  std::string At(int line) const { return path_ + Line(line); }
  // A URDF link's name in the scene: the prefix and the name, with '%' and
  // '/' (octoguard's separator) percent-escaped: reversible, and the
  // identity on every name that holds neither.
  std::string LinkName(const std::string& urdf_name) const { return EscapeName(o_.prefix + urdf_name); }

  // Lines, the checks urdfdom lacks, and Drake's capsules.
  std::optional<Error> Scan(tinyxml2::XMLElement* root) {
    for (tinyxml2::XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string tag = e->Name();
      const char* name = e->Attribute("name");
      if (tag == "link") {
        if (!name) return Error{At(e->GetLineNum()) + ": <link> without a name"};
        if (xml_.links.count(name)) return Error{At(e->GetLineNum()) + ": link \"" + std::string(name) + "\" is defined twice"};
        LinkXml& lx = xml_.links[name];
        lx.line = e->GetLineNum();
        if (e->FirstChildElement("self_collision_checking")) ++xml_.ignored_self_collision;
        std::vector<tinyxml2::XMLElement*> drop;
        for (tinyxml2::XMLElement* c = e->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision")) {
          CollisionXml cx;
          cx.line = c->GetLineNum();
          tinyxml2::XMLElement* g = c->FirstChildElement("geometry");
          tinyxml2::XMLElement* shape = g ? g->FirstChildElement() : nullptr;
          const std::string where = At(cx.line) + ": link \"" + name + "\", <collision>";
          if (!shape) return Error{where + ": no <geometry> shape"};
          const std::string st = shape->Name();
          if (st == "capsule") {
            cx.drake_capsule = true;
            cx.radius = shape->DoubleAttribute("radius", NAN);
            cx.length = shape->DoubleAttribute("length", NAN);
            Vec3 xyz = Vec3::Zero(), rpy = Vec3::Zero();
            if (tinyxml2::XMLElement* og = c->FirstChildElement("origin"))
              if (!ParseTriple(og->Attribute("xyz"), &xyz) || !ParseTriple(og->Attribute("rpy"), &rpy))
                return Error{where + ": <origin> needs three numbers in xyz and rpy"};
            cx.X_UC = PoseFromXyzRpy(xyz, rpy);
            drop.push_back(c);
          } else if (st != "sphere" && st != "box" && st != "cylinder" && st != "mesh") {
            return Error{where + ": unknown geometry <" + st + "> (expected sphere, box, cylinder, mesh or Drake's capsule)"};
          }
          // Sizes urdfdom does not check.
          for (const char* attr : {"radius", "length"}) {
            if (!shape->Attribute(attr)) continue;
            const double x = shape->DoubleAttribute(attr, NAN);
            if (!std::isfinite(x) || x <= 0 || x > kMaxLength)
              return Error{where + ": <" + st + "> " + attr + " must be a positive number of metres up to 100, got \"" +
                           shape->Attribute(attr) + "\""};
          }
          if (const char* size = shape->Attribute("size")) {
            Vec3 s;
            if (!ParseTriple(size, &s) || !s.allFinite() || s.minCoeff() < 0 || s.maxCoeff() > kMaxLength)
              return Error{where + ": <box> size must be three numbers of metres in [0, 100], got \"" + std::string(size) + "\""};
          }
          if (st == "capsule" && !(cx.radius > 0 && cx.length >= 0))
            return Error{where + ": <capsule> needs a positive radius and a length"};
          if (tinyxml2::XMLElement* og = c->FirstChildElement("origin")) {
            Vec3 xyz = Vec3::Zero(), rpy = Vec3::Zero();
            if (!ParseTriple(og->Attribute("xyz"), &xyz) || !ParseTriple(og->Attribute("rpy"), &rpy) || !xyz.allFinite() ||
                !rpy.allFinite())
              return Error{where + ": <origin> xyz and rpy must be three finite numbers each"};
          }
          lx.collisions.push_back(cx);
        }
        for (tinyxml2::XMLElement* c : drop) e->DeleteChild(c);
      } else if (tag == "joint") {
        if (!name) return Error{At(e->GetLineNum()) + ": <joint> without a name"};
        if (xml_.joints.count(name)) return Error{At(e->GetLineNum()) + ": joint \"" + std::string(name) + "\" is defined twice"};
        JointXml& jx = xml_.joints[name];
        jx.line = e->GetLineNum(); jx.order = static_cast<int>(xml_.joints.size());  // the file order
        const tinyxml2::XMLElement* p = e->FirstChildElement("parent");
        const tinyxml2::XMLElement* c = e->FirstChildElement("child");
        if (!p || !p->Attribute("link") || !c || !c->Attribute("link"))
          return Error{At(jx.line) + ": joint \"" + std::string(name) + "\" needs <parent link=...> and <child link=...>"};
        jx.parent = p->Attribute("link");
        jx.child = c->Attribute("link");
        // urdfdom refuses a revolute joint without <limit>, which published
        // files hold: it gets a neutral one here and is imported as having no
        // limits (Visit).
        const char* type = e->Attribute("type");
        if (type && std::strcmp(type, "revolute") == 0 && !e->FirstChildElement("limit")) {
          jx.no_limit = true;
          tinyxml2::XMLElement* lim = e->GetDocument()->NewElement("limit");
          lim->SetAttribute("lower", "0");
          lim->SetAttribute("upper", "0");
          lim->SetAttribute("velocity", "0");
          lim->SetAttribute("effort", "0");
          e->InsertEndChild(lim);
        }
        if (const tinyxml2::XMLElement* og = e->FirstChildElement("origin")) {
          Vec3 xyz = Vec3::Zero(), rpy = Vec3::Zero();
          if (!ParseTriple(og->Attribute("xyz"), &xyz) || !ParseTriple(og->Attribute("rpy"), &rpy) || !xyz.allFinite() ||
              !rpy.allFinite())
            return Error{At(og->GetLineNum()) + ": joint \"" + std::string(name) +
                         "\", <origin>: xyz and rpy must be three finite numbers each"};
        }
      } else if (tag == "drake:collision_filter_group") {
        FilterGroup g;
        g.line = e->GetLineNum();
        if (!name) return Error{At(g.line) + ": <drake:collision_filter_group> without a name"};
        for (const tinyxml2::XMLElement* m = e->FirstChildElement(); m; m = m->NextSiblingElement()) {
          const std::string mt = m->Name();
          const char* a = m->Attribute(mt == "drake:member" ? "link" : "name");
          if (mt != "drake:member" && mt != "drake:ignored_collision_filter_group") continue;
          if (!a) return Error{At(m->GetLineNum()) + ": <" + mt + "> without its attribute"};
          if (mt == "drake:member") g.members.emplace_back(a, m->GetLineNum());
          else g.ignored.emplace_back(a);
        }
        xml_.group_index[name] = static_cast<int>(xml_.groups.size());
        xml_.groups.push_back(std::move(g));
      } else if (tag == "frame") {
        ++xml_.ignored_frames;
      }
    }
    // The tree: every joint's links exist, no link has two parents, and one
    // root (a loop leaves none).
    std::map<std::string, std::string> parent_joint;
    for (const auto& [jn, jx] : xml_.joints) {
      for (const auto& [role, ln] : {std::pair{"parent", jx.parent}, std::pair{"child", jx.child}})
        if (!xml_.links.count(ln))
          return Error{At(jx.line) + ": joint \"" + jn + "\": its " + role + " link \"" + ln + "\" is not defined"};
      if (parent_joint.count(jx.child))
        return Error{At(jx.line) + ": joint \"" + jn + "\": link \"" + jx.child + "\" already has a parent (joint \"" +
                     parent_joint[jx.child] + "\"): a URDF is a tree"};
      parent_joint[jx.child] = jn;
    }
    std::vector<std::string> roots;
    for (const auto& [ln, lx] : xml_.links)
      if (!parent_joint.count(ln)) roots.push_back(ln);
    if (roots.empty() && !xml_.links.empty()) return Error{path_ + Loop(xml_.links.begin()->first, parent_joint)};
    if (roots.size() > 1)
      return Error{path_ + ": " + std::to_string(roots.size()) + " links have no parent (\"" + roots[0] + "\", \"" + roots[1] +
                   "\"...): a URDF has one root"};
    for (const auto& [ln, unused] : xml_.links) {
      // A loop not through the root: walk up; more steps than links is a cycle.
      std::string c = ln;
      for (std::size_t steps = 0; parent_joint.count(c); ++steps) {
        if (steps > xml_.links.size()) return Error{path_ + Loop(c, parent_joint)};
        c = xml_.joints[parent_joint[c]].parent;
      }
    }
    return std::nullopt;
  }

  // The joints of the kinematic loop that `start` leads into, with their lines.
  std::string Loop(const std::string& start, const std::map<std::string, std::string>& parent_joint) {
    std::vector<std::string> seen;
    std::string c = start;
    while (std::find(seen.begin(), seen.end(), c) == seen.end() && parent_joint.count(c)) {
      seen.push_back(c);
      c = xml_.joints[parent_joint.at(c)].parent;
    }
    std::string list;
    for (auto it = std::find(seen.begin(), seen.end(), c); it != seen.end(); ++it) {
      const std::string& j = parent_joint.at(*it);
      list += (list.empty() ? "" : ", ") + ("joint \"" + j + "\" (line " + std::to_string(xml_.joints[j].line) + ")");
    }
    return ": the joints form a kinematic loop (" + list + "): a URDF is a tree";
  }

  // Link u of the URDF goes into kernel link `kept`, at X_KU.
  std::optional<Error> Visit(const urdf::ModelInterface& model, const urdf::LinkConstSharedPtr& u, int kept, const Pose& X_KU,
                             UrdfRobot* out) {
    const std::string uname = LinkName(u->name);
    if (uname != o_.prefix + u->name)
      out->notes.push_back("link \"" + o_.prefix + u->name + "\" holds '/' (octoguard's separator) or '%': named \"" + uname +
                           "\" (percent-escaped, docs/formats.md)");
    if (const std::string why = NameIssue(uname, "/"); !why.empty())
      return Error{At(xml_.links[u->name].line) + ": link \"" + uname + "\": " + why};
    out->frames.push_back({uname, kept, X_KU});
    if (auto e = Collisions(u, kept, X_KU, out)) return *e;
    // Children in the file's order.
    std::vector<urdf::JointSharedPtr> kids = u->child_joints;
    std::sort(kids.begin(), kids.end(), [&](const auto& a, const auto& b) { return xml_.joints[a->name].order < xml_.joints[b->name].order; });
    for (const urdf::JointSharedPtr& j : kids) {
      const int line = xml_.joints[j->name].line;
      const std::string jname = o_.prefix + j->name;
      const std::string where = At(line) + ": joint \"" + jname + "\"";
      const Pose X_UJ = ToPose(j->parent_to_joint_origin_transform);
      if (!Finite(X_UJ)) return Error{where + ": its <origin> is not finite"};
      if (X_UJ.translation().cwiseAbs().maxCoeff() > kMaxLength)
        return Error{where + ": its <origin> is more than 100 m away (lengths are in metres)"};
      const urdf::LinkConstSharedPtr child = model.getLink(j->child_link_name);
      if (!child) return Error{where + ": child link \"" + j->child_link_name + "\" is not defined"};
      if (j->type == urdf::Joint::FIXED) {
        if (auto e = Visit(model, child, kept, X_KU * X_UJ, out)) return *e;
        continue;
      }
      if (const std::string why = NameIssue(jname, ","); !why.empty()) return Error{where + ": " + why};
      JointSpec js;
      js.name = jname;
      js.X_PJ = X_KU * X_UJ;
      if (!(js.X_PJ.translation().cwiseAbs().maxCoeff() <= kMaxLength))
        return Error{where + ": with the fixed joints above it, its origin is more than 100 m from its parent link"};
      const double inf = std::numeric_limits<double>::infinity();
      switch (j->type) {
        case urdf::Joint::REVOLUTE: js.type = JointType::kRevolute; break;
        case urdf::Joint::CONTINUOUS: js.type = JointType::kRevolute; break;
        case urdf::Joint::PRISMATIC: js.type = JointType::kPrismatic; break;
        case urdf::Joint::FLOATING:
          return Error{where + ": floating joints are not supported: a robot's base is fixed (give the base pose in the scene)"};
        case urdf::Joint::PLANAR:
          return Error{where + ": planar joints are not supported (a mobile base is not an arm; model it as a movable object)"};
        default: return Error{where + ": unknown joint type"};
      }
      // Scaled before normalizing: the norm of (1e308, 1e308, 0) overflows (a fuzz finding).
      const Vec3 axis(j->axis.x, j->axis.y, j->axis.z);
      const double big = axis.cwiseAbs().maxCoeff();
      if (!axis.allFinite() || !(big > 0)) return Error{where + ": its <axis> must be a non-zero vector"};
      js.axis_J = (axis / big).normalized();
      const bool rev = js.type == JointType::kRevolute;
      const bool no_limit = !j->limits || xml_.joints[j->name].no_limit;
      if (no_limit && !rev)
        return Error{where + ": a prismatic joint without <limit> has no bounded travel: give it lower and upper limits"};
      if (no_limit) {
        out->notes.push_back("joint \"" + jname + "\" has no <limit>: imported without position limits (as a "
                             "continuous joint) and without a velocity limit");
        js.lower = -inf;
        js.upper = inf;
      } else if (j->type == urdf::Joint::CONTINUOUS) {
        js.lower = -inf;
        js.upper = inf;
      } else {
        js.lower = j->limits->lower;
        js.upper = j->limits->upper;
        const double lim = rev ? 4 * M_PI : kMaxLength;
        if (!std::isfinite(js.lower) || !std::isfinite(js.upper) || std::abs(js.lower) > lim || std::abs(js.upper) > lim ||
            js.lower > js.upper)
          return Error{where + ": <limit> lower " + Num(js.lower) + " and upper " + Num(js.upper) + " must be finite, ordered and within " +
                       (rev ? "4 pi rad" : "100 m")};
      }
      // The velocity limit (docs/formats.md, "Velocity limits"): one given on
      // import wins; a file's absent, zero or placeholder value is no limit.
      const double file_velocity = no_limit ? std::numeric_limits<double>::quiet_NaN() : j->limits->velocity;
      js.velocity = file_velocity;
      bool given = false;  // every entry naming this joint is used; the last one's value holds
      for (std::size_t g = 0; g < o_.joint_velocity.size(); ++g) {
        if (o_.joint_velocity[g].first != jname && o_.joint_velocity[g].first != j->name) continue;
        js.velocity = o_.joint_velocity[g].second;
        given = true;
        used_velocity_[g] = 1;
      }
      if (!given &&
          (!(file_velocity > 0) || !std::isfinite(file_velocity) || file_velocity >= (rev ? kPlaceholderRadS : kPlaceholderMS))) {
        js.velocity = std::numeric_limits<double>::quiet_NaN();
        out->notes.push_back("joint \"" + jname + "\": velocity limit " +
                             (!no_limit ? Num(file_velocity) + (rev ? " rad/s" : " m/s") : std::string("absent")) +
                             " is not used for the speed bound (" +
                             (!no_limit && file_velocity > 0 ? "a placeholder for \"unlimited\"" : "not a limit") +
                             "): give the robot max_speed_mps, or import with --joint-velocity " + jname + "=V");
      }
      if (j->mimic)
        out->notes.push_back("joint \"" + jname + "\" mimics \"" + o_.prefix + j->mimic->joint_name + "\" (multiplier " +
                             Num(j->mimic->multiplier) + ", offset " + Num(j->mimic->offset) +
                             "): imported as an independent joint; its position is a trace column of its own");
      const int child_index = static_cast<int>(out->robot.links.size());
      js.parent_link = kept == child_index - 1 ? -1 : kept;
      out->robot.joints.push_back(js);
      const std::string cname = LinkName(child->name);
      out->robot.links.push_back(LinkSpec{cname, {}});
      if (auto e = Visit(model, child, child_index, Pose::Identity(), out)) return *e;
    }
    return std::nullopt;
  }

  std::optional<Error> Collisions(const urdf::LinkConstSharedPtr& u, int kept, const Pose& X_KU, UrdfRobot* out) {
    const LinkXml& lx = xml_.links[u->name];
    const std::string uname = LinkName(u->name);
    std::size_t next_urdfdom = 0;
    // The link's primitive budget, shared evenly among its meshes.
    int meshes = 0;
    for (const auto& c : u->collision_array) meshes += c && c->geometry && c->geometry->type == urdf::Geometry::MESH;
    const int mesh_budget = std::max(1, o_.fit_max_primitives / std::max(1, meshes));
    for (std::size_t k = 0; k < lx.collisions.size(); ++k) {
      const CollisionXml& cx = lx.collisions[k];
      const std::string where = At(cx.line) + ": link \"" + uname + "\", <collision> " + std::to_string(k);
      Pending pend;
      pend.urdf_link = uname;
      pend.collision = static_cast<int>(k);
      pend.kept = kept;
      pend.count_in_link = lx.collisions.size();
      Result<Primitive> prim = Error{""};
      std::vector<Primitive> cover;  // a mesh's parts
      if (cx.drake_capsule) {
        const Pose X = X_KU * cx.X_UC;
        prim = Primitive::Capsule(X * Vec3(0, 0, -cx.length / 2), X * Vec3(0, 0, cx.length / 2), cx.radius);
        if (!notes_capsule_++)
          out->notes.push_back("Drake's <capsule> collision geometry read as a capsule (exact)");
      } else {
        if (next_urdfdom >= u->collision_array.size()) return Error{where + ": urdfdom lost this collision"};
        const urdf::Collision& c = *u->collision_array[next_urdfdom++];
        pend.label = c.name;
        const Pose X = X_KU * ToPose(c.origin);
        if (!Finite(X)) return Error{where + ": its <origin> is not finite"};
        const urdf::Geometry& g = *c.geometry;
        switch (g.type) {
          case urdf::Geometry::SPHERE: {
            const auto& s = static_cast<const urdf::Sphere&>(g);
            prim = Primitive::Sphere(X.translation(), s.radius);
            break;
          }
          case urdf::Geometry::BOX: {
            const auto& b = static_cast<const urdf::Box&>(g);
            prim = Primitive::Box(X.translation(), X.linear(), Vec3(b.dim.x, b.dim.y, b.dim.z) / 2);
            break;
          }
          case urdf::Geometry::CYLINDER: {
            const auto& cy = static_cast<const urdf::Cylinder&>(g);
            prim = Primitive::Capsule(X * Vec3(0, 0, -cy.length / 2), X * Vec3(0, 0, cy.length / 2), cy.radius);
            if (!notes_cylinder_++)
              out->notes.push_back("cylinders are imported as capsules of the same axis, radius and core length (each end "
                                   "gains a cap of its radius: conservative)");
            break;
          }
          case urdf::Geometry::MESH: {
            const auto& m = static_cast<const urdf::Mesh&>(g);
            auto file = ResolveUrdfUri(m.filename, path_, o_.packages);
            if (!file) return Error{where + ": " + file.error().message};
            const Vec3 scale(m.scale.x, m.scale.y, m.scale.z);
            if (!scale.allFinite() || scale.cwiseAbs().minCoeff() <= 0)
              return Error{where + ": mesh scale must be three non-zero finite numbers"};
            auto mesh = LoadMeshCached(file.value());
            if (!mesh) return Error{where + ": " + mesh.error().message};
            MeshFit fit;
            fit.link = uname;
            fit.collision = static_cast<int>(k);
            fit.file = file.value();
            std::vector<Vec3> v_K;
            v_K.reserve(mesh.value()->vertices.size());
            for (const Vec3& v : mesh.value()->vertices) v_K.push_back(X * v.cwiseProduct(scale));
            for (const Vec3& v : v_K)
              if (v.cwiseAbs().maxCoeff() > kMaxLength)
                return Error{where + ": mesh " + file.value() + " reaches more than 100 m from the link (is it in millimetres? use scale)"};
            const urdf_detail::Cover fc =
                urdf_detail::FitCover(v_K, mesh.value()->triangles, o_.fit_slack_m, mesh_budget);
            fit.vertices = v_K.size();
            for (const urdf_detail::Part& part : fc.parts) {
              MeshPart mp;
              mp.shape = part.fit.kind;
              mp.volume_m3 = part.fit.volume_m3;
              if (o_.keep_mesh_vertices) mp.vertices = part.vertices;
              fit.volume_m3 += part.fit.volume_m3;
              fit.parts.push_back(std::move(mp));
              cover.push_back(part.fit.shape);
            }
            fit.slack_m = fc.slack_m;
            fit.target_m = o_.fit_slack_m;
            fit.max_parts = mesh_budget;
            fit.met = fc.slack_m <= o_.fit_slack_m;
            if (o_.keep_mesh_vertices) fit.vertices_L = fc.points;
            pend.fit = static_cast<int>(out->fits.size());
            out->fits.push_back(std::move(fit));
            prim = cover.front();
            break;
          }
        }
      }
      if (!prim) return Error{where + ": " + prim.error().message};
      if (cover.empty()) cover.push_back(prim.value());
      pend.parts = static_cast<int>(cover.size());
      for (std::size_t j = 0; j < cover.size(); ++j) {
        // Within the scene file's ranges, so that the robot can be written as
        // a scene and read back (a fuzz finding: fixed joints' offsets add up).
        const Primitive& p = cover[j];
        const auto far = [](const Vec3& v) { return !(v.cwiseAbs().maxCoeff() <= kMaxLength); };
        if (far(p.a) || far(p.b) || far(p.half))
          return Error{where + ": the shape reaches more than 100 m from its link's frame (lengths are in metres)"};
        if (!(p.radius <= 10.0)) return Error{where + ": a radius of " + Num(p.radius) + " m, over 10 m (lengths are in metres)"};
        pend.shape = p;
        pend.part = static_cast<int>(j);
        pending_.push_back(pend);
      }
    }
    return std::nullopt;
  }

  Result<const urdf_detail::Mesh*> LoadMeshCached(const std::string& file) {
    auto it = meshes_.find(file);
    if (it == meshes_.end()) {
      auto m = urdf_detail::LoadMesh(file);
      if (!m) return m.error();
      it = meshes_.emplace(file, std::move(m).value()).first;
    }
    return &it->second;
  }

  // Primitive names: "robot/link" for a link's only primitive, from that
  // link itself; else "robot/link/label", the label the <collision>'s name,
  // or the URDF link's name (with "_k" when it has several collisions).
  std::optional<Error> NamePrimitives(UrdfRobot* out) {
    std::vector<std::vector<int>> by_link(out->robot.links.size());
    for (std::size_t i = 0; i < pending_.size(); ++i) by_link[pending_[i].kept].push_back(static_cast<int>(i));
    for (std::size_t l = 0; l < by_link.size(); ++l) {
      LinkSpec& link = out->robot.links[l];
      std::set<std::string> used;
      for (int i : by_link[l]) {
        const Pending& p = pending_[i];
        std::string full = out->robot.name + "/" + link.name;
        const bool alone = by_link[l].size() == 1 && p.urdf_link == link.name;
        if (!alone) {
          std::string label = !p.label.empty() ? p.label
                              : p.count_in_link == 1 ? p.urdf_link
                                                     : p.urdf_link + "_" + std::to_string(p.collision);
          if (!NameIssue(label, "").empty()) label = p.urdf_link + "_" + std::to_string(p.collision);
          if (p.parts > 1) label += "_p" + std::to_string(p.part + 1);  // a mesh cover's parts, 1-based
          const std::string base = label;
          for (int n = 2; used.count(label); ++n) label = base + "_" + std::to_string(n);
          used.insert(label);
          full += "/" + label;
        }
        link.primitives.push_back({full, p.shape});
        prim_names_[p.urdf_link].push_back(full);
        if (p.fit >= 0) out->fits[p.fit].parts[p.part].primitive = full;
      }
    }
    return std::nullopt;
  }

  void Compatible(const std::string& a, const std::string& b, UrdfRobot* out) {
    for (const std::string& pa : prim_names_[a])
      for (const std::string& pb : prim_names_[b])
        if (pa != pb) out->compatible.emplace_back(std::min(pa, pb), std::max(pa, pb));
  }

  bool KnownLink(const std::string& prefixed) const {
    return std::any_of(pending_links().begin(), pending_links().end(), [&](const std::string& s) { return s == prefixed; });
  }
  const std::vector<std::string>& pending_links() const { return all_links_; }

  // Drake: members of a group are not checked against the members of the
  // groups it ignores (itself included).
  std::optional<Error> FilterGroups(UrdfRobot* out) {
    for (const auto& f : out->frames) all_links_.push_back(f.urdf_link);
    if (xml_.groups.empty()) return std::nullopt;
    for (const FilterGroup& g : xml_.groups) {
      for (const auto& [m, line] : g.members)
        if (!KnownLink(LinkName(m))) return Error{At(line) + ": <drake:member link=\"" + m + "\">: no such link"};
      for (const std::string& h : g.ignored) {
        const auto it = xml_.group_index.find(h);
        if (it == xml_.group_index.end())
          return Error{At(g.line) + ": <drake:ignored_collision_filter_group name=\"" + h + "\">: no such group"};
        for (const auto& [a, la] : g.members)
          for (const auto& [b, lb] : xml_.groups[it->second].members) Compatible(LinkName(a), LinkName(b), out);
      }
    }
    out->notes.push_back(std::to_string(xml_.groups.size()) +
                         " Drake collision filter group(s) read: their members are compatible with the groups they ignore");
    return std::nullopt;
  }

  std::optional<Error> Srdf(UrdfRobot* out) {
    if (all_links_.empty())
      for (const auto& f : out->frames) all_links_.push_back(f.urdf_link);
    std::optional<Error> err;
    const std::string text = ReadText(o_.srdf, &err);
    if (err) return *err;
    tinyxml2::XMLDocument doc;
    if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
      return Error{o_.srdf + Line(doc.ErrorLineNum()) + ": malformed XML: " + std::string(doc.ErrorStr() ? doc.ErrorStr() : "")};
    const tinyxml2::XMLElement* root = doc.RootElement();
    if (!root || std::strcmp(root->Name(), "robot") != 0) return Error{o_.srdf + ": expected a <robot> element at the top (is this an SRDF?)"};
    std::vector<std::string> unknown;
    int disabled = 0;
    std::map<std::string, int> ignored;
    for (const tinyxml2::XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string tag = e->Name();
      if (tag == "disable_collisions") {
        const char* a = e->Attribute("link1");
        const char* b = e->Attribute("link2");
        if (!a || !b) return Error{o_.srdf + Line(e->GetLineNum()) + ": <disable_collisions> needs link1 and link2"};
        bool ok = true;
        for (const char* n : {a, b})
          if (!KnownLink(LinkName(n))) {
            unknown.push_back("\"" + std::string(n) + "\" (line " + std::to_string(e->GetLineNum()) + ")");
            ok = false;
          }
        if (ok) {
          Compatible(LinkName(a), LinkName(b), out);
          ++disabled;
        }
      } else {
        ++ignored[tag];
      }
    }
    if (!unknown.empty()) {
      std::string list;
      for (std::size_t i = 0; i < unknown.size(); ++i) list += (i ? ", " : "") + unknown[i];
      return Error{o_.srdf + ": <disable_collisions> names links the URDF " + path_ + " does not have: " + list};
    }
    std::string rest;
    for (const auto& [tag, n] : ignored) rest += (rest.empty() ? "" : ", ") + tag + " x" + std::to_string(n);
    out->notes.push_back("SRDF " + o_.srdf + ": " + std::to_string(disabled) + " <disable_collisions> read" +
                         (rest.empty() ? "" : "; ignored (no bearing on collision checking): " + rest));
    return std::nullopt;
  }

  struct Pending {
    std::string urdf_link, label;
    int collision = 0, kept = 0, fit = -1;
    int part = 0, parts = 1;  // a mesh cover's part and its number of parts
    std::size_t count_in_link = 1;
    Primitive shape;
  };

  std::string path_;
  const UrdfOptions& o_;
  UrdfXml xml_;
  std::vector<Pending> pending_;
  std::map<std::string, std::vector<std::string>> prim_names_;
  std::vector<std::string> all_links_;
  std::map<std::string, urdf_detail::Mesh> meshes_;
  int notes_capsule_ = 0, notes_cylinder_ = 0;
  std::vector<char> used_velocity_;  // per joint_velocity entry: it named a moving joint
};

// The farthest any primitive can be from the world origin: the base's
// offset, then along each link's path to the root, joint offsets and
// prismatic travel, plus its extent.
double Reach(const RobotSpec& r) {
  std::vector<double> path(r.links.size(), 0.0);
  for (std::size_t j = 0; j < r.joints.size(); ++j) {
    const JointSpec& js = r.joints[j];
    path[j + 1] = path[static_cast<std::size_t>(ParentLink(r, j))] + js.X_PJ.translation().norm() +
                  (js.type == JointType::kPrismatic ? std::max(std::abs(js.lower), std::abs(js.upper)) : 0.0);
  }
  double reach = 0;
  for (std::size_t l = 0; l < r.links.size(); ++l)
    for (const LinkPrimitive& p : r.links[l].primitives) {
      const Primitive& s = p.shape_L;
      double e = std::max(s.a.norm(), s.b.norm()) + s.radius;
      if (s.kind == CoreKind::kBox) e = s.a.norm() + s.half.norm() + s.radius;
      reach = std::max(reach, path[l] + e);
    }
  return r.X_WB.translation().norm() + reach;
}

}  // namespace

Scene SceneOfUrdf(const UrdfRobot& r, double cycle_s) {
  Scene s;
  s.timing.cycle_s = cycle_s;
  const double reach = Reach(r.robot) + 0.5;
  s.edge_m = 1;
  while (s.edge_m < 2 * reach) s.edge_m *= 2;
  s.origin_m = Vec3::Constant(-s.edge_m / 2);
  s.robots.push_back(r.robot);
  s.compatible = r.compatible;
  return s;
}

std::string EscapeName(std::string_view name) {
  std::string out;
  out.reserve(name.size());
  for (const char c : name) {
    if (c == '%') out += "%25";
    else if (c == '/') out += "%2F";
    else out += c;
  }
  return out;
}

std::string UnescapeName(std::string_view name) {
  std::string out;
  out.reserve(name.size());
  for (std::size_t i = 0; i < name.size(); ++i) {
    const std::string_view three = name.substr(i, 3);  // shorter at the end
    if (three == "%2F" || three == "%25") {
      out += three == "%2F" ? '/' : '%';
      i += 2;
    } else {
      out += name[i];
    }
  }
  return out;
}

Result<std::string> ResolveUrdfUri(const std::string& uri, const std::string& urdf_path,
                                   const std::vector<std::pair<std::string, std::string>>& packages) {
  std::string file;
  if (uri.rfind("package:///", 0) == 0) {
    // An empty package name (example-robot-data writes package:///NAME/...):
    // read as package://NAME/..., the first segment naming the package, as
    // Pinocchio's and ROS 2's retrievers find it; else refused.
    const std::string rest = uri.substr(11);
    const std::size_t slash = rest.find('/');
    const std::string pkg = rest.substr(0, slash);
    const auto it = std::find_if(packages.begin(), packages.end(), [&](const auto& p) { return p.first == pkg; });
    if (pkg.empty() || it == packages.end())
      return Error{"\"" + uri + "\": a package:// URI with an empty package name is read as package://" +
                   (pkg.empty() ? std::string("NAME") : pkg) + "/...; package \"" + pkg +
                   "\" has no folder (give it: --package " + (pkg.empty() ? std::string("NAME") : pkg) + "=DIR)"};
    file = (fs::path(it->second) / (slash == std::string::npos ? "" : rest.substr(slash + 1))).string();
  } else if (uri.rfind("package://", 0) == 0) {
    const std::string rest = uri.substr(10);
    const std::size_t slash = rest.find('/');
    const std::string pkg = rest.substr(0, slash);
    const auto it = std::find_if(packages.begin(), packages.end(), [&](const auto& p) { return p.first == pkg; });
    if (it == packages.end())
      return Error{"\"" + uri + "\": package \"" + pkg + "\" has no folder (give it: --package " + pkg +
                   "=DIR, or \"packages\": {\"" + pkg + "\": \"DIR\"} in the scene)"};
    file = (fs::path(it->second) / (slash == std::string::npos ? "" : rest.substr(slash + 1))).string();
  } else if (uri.rfind("file://", 0) == 0) {
    file = uri.substr(7);
  } else if (uri.find("://") != std::string::npos) {
    return Error{"\"" + uri + "\": only package:// and file:// URIs and plain paths are read"};
  } else {
    file = (fs::path(urdf_path).parent_path() / uri).string();
  }
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return Error{"\"" + uri + "\": no such file: " + file};
  return file;
}

Result<UrdfRobot> ImportUrdf(const std::string& urdf_path, const UrdfOptions& options) {
  Importer imp(urdf_path, options);
  return imp.Run();
}

Result<UrdfRobot> ImportUrdfText(const std::string& text, const std::string& urdf_path, const UrdfOptions& options) {
  Importer imp(urdf_path, options);
  return imp.Run(text);
}

}  // namespace octoguard
