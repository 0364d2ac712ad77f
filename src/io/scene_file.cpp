// The scene file reader (docs/formats.md): see include/octoguard/io/scene_file.h.
#include "octoguard/io/scene_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "octoguard/io/json.h"
#ifdef OCTOGUARD_HAVE_URDF
#include <filesystem>

#include "octoguard/io/urdf.h"
#endif

namespace octoguard {

Result<std::string> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open the file"};
  // Read at most one byte past the limit: a larger file is refused without
  // being held (a pipe or a growing file included).
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxDocumentBytes)
      return Error{path + ": the file is larger than " + std::to_string(kMaxDocumentBytes >> 20) +
                   " MiB, the limit for a scene or case file (docs/formats.md, \"Limits\")"};
  }
  if (in.bad()) return Error{path + ": read error"};
  return text;
}

namespace {

using json::Value;
using T = Value::Type;

using json::Reader;

constexpr double kMaxLength = 100.0;  // m: anything larger is not a workstation
constexpr const char* kMetres = "lengths are in metres";
constexpr const char* kRadians = "angles are in radians (is it in degrees?)";
constexpr const char* kSeconds = "times are in seconds (is it in milliseconds?)";

// Optional field helpers: `fn` runs only when the key is there.
#define OG_TRY(var, expr)                \
  auto var##_r = (expr);                 \
  if (!var##_r) return var##_r.error();  \
  auto var = std::move(var##_r).value()

Result<Pose> ReadPose(const Reader& r, const std::string& path, const Value& v) {
  if (auto e = r.Object(path, v, {"xyz_m", "rpy_rad"})) return *e;
  Vec3 xyz = Vec3::Zero(), rpy = Vec3::Zero();
  if (const Value* x = v.Find("xyz_m")) {
    OG_TRY(p, r.Vector(path + ".xyz_m", *x, -kMaxLength, kMaxLength, kMetres));
    xyz = p;
  }
  if (const Value* x = v.Find("rpy_rad")) {
    OG_TRY(p, r.Vector(path + ".rpy_rad", *x, -2 * M_PI, 2 * M_PI, kRadians));
    rpy = p;
  }
  return PoseFromXyzRpy(xyz, rpy);
}

Result<Primitive> ReadPrimitive(const Reader& r, const std::string& path, const Value& v, bool named) {
  if (named) {
    if (auto e = r.Object(path, v, {"name", "type", "center_m", "a_m", "b_m", "rpy_rad", "half_extents_m", "radius_m"}))
      return *e;
  } else if (auto e = r.Object(path, v, {"type", "center_m", "a_m", "b_m", "rpy_rad", "half_extents_m", "radius_m"})) {
    return *e;
  }
  OG_TRY(tv, r.Field(path, v, "type"));
  OG_TRY(type, r.String(path + ".type", *tv));
  double radius = 0.0;
  if (const Value* x = v.Find("radius_m")) {
    OG_TRY(rad, r.Number(path + ".radius_m", *x, 0.0, 10.0, "a radius is in metres and at most 10 m"));
    radius = rad;
  }
  const auto forbid = [&](std::initializer_list<const char*> keys) -> std::optional<Error> {
    for (const char* k : keys)
      if (const Value* x = v.Find(k)) return r.Err(path + "." + k, *x, "\"" + std::string(k) + "\" does not apply to a " + type);
    return std::nullopt;
  };
  Result<Primitive> out = Error{""};
  if (type == "sphere") {
    if (auto e = forbid({"a_m", "b_m", "rpy_rad", "half_extents_m"})) return *e;
    OG_TRY(cv, r.Field(path, v, "center_m"));
    OG_TRY(c, r.Vector(path + ".center_m", *cv, -kMaxLength, kMaxLength, kMetres));
    out = Primitive::Sphere(c, radius);
  } else if (type == "capsule") {
    if (auto e = forbid({"center_m", "rpy_rad", "half_extents_m"})) return *e;
    OG_TRY(av, r.Field(path, v, "a_m"));
    OG_TRY(bv, r.Field(path, v, "b_m"));
    OG_TRY(a, r.Vector(path + ".a_m", *av, -kMaxLength, kMaxLength, kMetres));
    OG_TRY(b, r.Vector(path + ".b_m", *bv, -kMaxLength, kMaxLength, kMetres));
    out = Primitive::Capsule(a, b, radius);
  } else if (type == "box") {
    if (auto e = forbid({"a_m", "b_m"})) return *e;
    OG_TRY(hv, r.Field(path, v, "half_extents_m"));
    OG_TRY(h, r.Vector(path + ".half_extents_m", *hv, 0.0, kMaxLength, "half-extents are in metres and >= 0"));
    Vec3 c = Vec3::Zero(), rpy = Vec3::Zero();
    if (const Value* x = v.Find("center_m")) {
      OG_TRY(cc, r.Vector(path + ".center_m", *x, -kMaxLength, kMaxLength, kMetres));
      c = cc;
    }
    if (const Value* x = v.Find("rpy_rad")) {
      OG_TRY(rr, r.Vector(path + ".rpy_rad", *x, -2 * M_PI, 2 * M_PI, kRadians));
      rpy = rr;
    }
    out = Primitive::Box(c, PoseFromXyzRpy(Vec3::Zero(), rpy).linear(), h, radius);
  } else {
    return r.Err(path + ".type", *tv, "unknown primitive type \"" + type + "\" (expected sphere, capsule or box)");
  }
  if (!out) return r.Err(path, v, out.error().message);
  return out;
}

// One function per section of the file (docs/formats.md). Each returns the
// first located error of its section, or nothing; the messages are pinned by
// the tests.
class SceneReader {
 public:
  SceneReader(const Reader& r, Scene* s) : r_(r), s_(*s) {}

  std::optional<Error> Format(const Value& root) {
    if (const Value* f = root.Find("format")) {
      OG_TRY(fmt, r_.String("format", *f));
      if (fmt != "octoguard-scene/1")
        return r_.Err("format", *f, "unsupported format \"" + fmt + "\" (expected \"octoguard-scene/1\")");
    }
    return std::nullopt;
  }

  std::optional<Error> Workspace(const Value& root) {
    OG_TRY(ws, r_.Field("scene", root, "workspace"));
    if (auto e = r_.Object("workspace", *ws, {"origin_m", "edge_m"})) return *e;
    OG_TRY(ov, r_.Field("workspace", *ws, "origin_m"));
    OG_TRY(origin, r_.Vector("workspace.origin_m", *ov, -1000, 1000, kMetres));
    OG_TRY(ev, r_.Field("workspace", *ws, "edge_m"));
    OG_TRY(edge, r_.Number("workspace.edge_m", *ev, 1e-3, 1000, kMetres));
    s_.origin_m = origin;
    s_.edge_m = edge;
    s_.lines.emplace_back("workspace.origin_m", ov->line);
    s_.lines.emplace_back("workspace.edge_m", ev->line);
    return std::nullopt;
  }

  std::optional<Error> Octree(const Value& root) {
    const Value* oc = root.Find("octree");
    if (!oc) return std::nullopt;
    if (auto e = r_.Object("octree", *oc, {"split_threshold", "min_edge_m", "node_budget", "entry_budget"})) return *e;
    if (const Value* n = oc->Find("split_threshold")) {
      OG_TRY(nn, r_.Integer("octree.split_threshold", *n, 1, 10000, "N is a count of primitives"));
      s_.split_threshold = static_cast<int>(nn);
      s_.lines.emplace_back("octree.split_threshold", n->line);
    }
    if (const Value* m = oc->Find("min_edge_m")) {
      OG_TRY(me, r_.Number("octree.min_edge_m", *m, 1e-6, 1000, kMetres));
      s_.min_edge_m = me;
      s_.lines.emplace_back("octree.min_edge_m", m->line);
    }
    if (const Value* nb = oc->Find("node_budget")) {
      OG_TRY(x, r_.Integer("octree.node_budget", *nb, 1, std::int64_t{1} << 24, "a count of octree nodes"));
      s_.node_budget = static_cast<int>(x);
      s_.lines.emplace_back("octree.node_budget", nb->line);
    }
    if (const Value* eb = oc->Find("entry_budget")) {
      OG_TRY(x, r_.Integer("octree.entry_budget", *eb, 1, std::int64_t{1} << 26, "a count of memberships"));
      s_.entry_budget = static_cast<int>(x);
      s_.lines.emplace_back("octree.entry_budget", eb->line);
    }
    return std::nullopt;
  }

  std::optional<Error> TimingSection(const Value& root) {
    OG_TRY(tv, r_.Field("scene", root, "timing"));
    if (auto e = r_.Object("timing", *tv, {"cycle_s", "latency_s", "stop_issue_s", "braking_s", "position_uncertainty_m",
                                           "time_tolerance", "compute_budget_s"}))
      return *e;
    OG_TRY(cv, r_.Field("timing", *tv, "cycle_s"));
    OG_TRY(cycle, r_.Number("timing.cycle_s", *cv, 1e-5, 10, kSeconds));
    s_.timing.cycle_s = cycle;
    s_.lines.emplace_back("timing.cycle_s", cv->line);
    const auto opt = [&](const char* key, double hi, const char* hint, double* out) -> std::optional<Error> {
      if (const Value* x = tv->Find(key)) {
        auto n = r_.Number(std::string("timing.") + key, *x, 0, hi, hint);
        if (!n) return n.error();
        *out = n.value();
      }
      return std::nullopt;
    };
    if (auto e = opt("latency_s", 10, kSeconds, &s_.timing.latency_s)) return *e;
    if (auto e = opt("stop_issue_s", 10, kSeconds, &s_.timing.stop_issue_s)) return *e;
    if (auto e = opt("braking_s", 10, kSeconds, &s_.timing.braking_s)) return *e;
    if (auto e = opt("position_uncertainty_m", 1, "metres, at most 1", &s_.timing.position_uncertainty_m)) return *e;
    if (auto e = opt("time_tolerance", 10, "a share of the cycle", &s_.timing.time_tolerance)) return *e;
    if (const Value* x = tv->Find("compute_budget_s")) {  // M6: at most the cycle, or samples would queue
      OG_TRY(cb, r_.Number("timing.compute_budget_s", *x, 0, cycle,
                           "the compute budget of one cycle is in seconds and at most timing.cycle_s"));
      s_.timing.compute_budget_s = cb;
      s_.lines.emplace_back("timing.compute_budget_s", x->line);
    }
    return std::nullopt;
  }

  std::optional<Error> Buffer(const Value& root) {
    if (const Value* b = root.Find("buffer_m")) {
      OG_TRY(buf, r_.Number("buffer_m", *b, 0, 10, "a safety buffer is in metres and at most 10 m"));
      s_.buffer_m = buf;
    }
    return std::nullopt;
  }

  std::optional<Error> Robots(const Value& root) {
    const Value* robots = root.Find("robots");
    if (!robots) return std::nullopt;
    if (robots->type != T::kArray) return r_.Err("robots", *robots, "expected an array");
    for (std::size_t ri = 0; ri < robots->array.size(); ++ri)
      if (auto e = Robot("robots[" + std::to_string(ri) + "]", robots->array[ri])) return *e;
    return std::nullopt;
  }

  std::optional<Error> Objects(const Value& root) {
    const Value* objects = root.Find("objects");
    if (!objects) return std::nullopt;
    if (objects->type != T::kArray) return r_.Err("objects", *objects, "expected an array");
    for (std::size_t oi = 0; oi < objects->array.size(); ++oi)
      if (auto e = Object("objects[" + std::to_string(oi) + "]", objects->array[oi])) return *e;
    return std::nullopt;
  }

  std::optional<Error> Attachments(const Value& root) {
    const Value* at = root.Find("attachments");
    if (!at) return std::nullopt;
    if (at->type != T::kArray) return r_.Err("attachments", *at, "expected an array");
    for (std::size_t ai = 0; ai < at->array.size(); ++ai)
      if (auto e = AttachmentEntry("attachments[" + std::to_string(ai) + "]", at->array[ai])) return *e;
    return std::nullopt;
  }

  std::optional<Error> Compatible(const Value& root) {
    const Value* cp = root.Find("compatible");
    if (!cp) return std::nullopt;
    if (cp->type != T::kArray) return r_.Err("compatible", *cp, "expected an array of [name, name] pairs");
    for (std::size_t ci = 0; ci < cp->array.size(); ++ci) {
      const Value& c = cp->array[ci];
      const std::string pp = "compatible[" + std::to_string(ci) + "]";
      if (c.type != T::kArray || c.array.size() != 2) return r_.Err(pp, c, "expected a pair [name, name]");
      OG_TRY(a, r_.String(pp + "[0]", c.array[0]));
      OG_TRY(b, r_.String(pp + "[1]", c.array[1]));
      for (int k = 0; k < 2; ++k) {
        const std::string& n = k == 0 ? a : b;
        if (!names_.count(n))
          return r_.Err(pp + "[" + std::to_string(k) + "]", c.array[k], "no primitive named \"" + n + "\"");
      }
      s_.compatible.emplace_back(a, b);
    }
    return std::nullopt;
  }

 private:
  // Every primitive name is unique across robots and objects.
  std::optional<Error> Unique(const std::string& path, const Value& v, const std::string& name) {
    if (!names_.insert(name).second) return r_.Err(path, v, "duplicate name \"" + name + "\"");
    return std::nullopt;
  }

  std::optional<Error> Robot(const std::string& rp, const Value& rv) {
    if (rv.type == T::kObject && rv.Find("urdf")) return UrdfRobotEntry(rp, rv);
    if (auto e = r_.Object(rp, rv, {"name", "base", "max_speed_mps", "links", "joints", "urdf", "srdf", "packages", "prefix"}))
      return *e;
    for (const char* k : {"srdf", "packages", "prefix"})
      if (const Value* x = rv.Find(k)) return r_.Err(rp + "." + k, *x, "\"" + std::string(k) + "\" goes with \"urdf\"");
    RobotSpec robot;
    OG_TRY(nv, r_.Field(rp, rv, "name"));
    OG_TRY(name, r_.Name(rp + ".name", *nv, "/,"));
    if (!robot_names_.insert(name).second) return r_.Err(rp + ".name", *nv, "duplicate robot name \"" + name + "\"");
    robot.name = name;
    if (auto e = BaseAndSpeed(rp, rv, &robot.X_WB, &robot.max_speed_mps)) return *e;
    OG_TRY(lv, r_.Field(rp, rv, "links"));
    if (lv->type != T::kArray || lv->array.empty()) return r_.Err(rp + ".links", *lv, "expected a non-empty array of links");
    for (std::size_t li = 0; li < lv->array.size(); ++li)
      if (auto e = Link(rp + ".links[" + std::to_string(li) + "]", lv->array[li], &robot)) return *e;
    OG_TRY(jv, r_.Field(rp, rv, "joints"));
    if (jv->type != T::kArray) return r_.Err(rp + ".joints", *jv, "expected an array");
    if (jv->array.size() + 1 != robot.links.size())
      return r_.Err(rp + ".joints", *jv,
                    "a robot of " + std::to_string(robot.links.size()) + " links needs " +
                        std::to_string(robot.links.size() - 1) + " joints, got " + std::to_string(jv->array.size()));
    std::set<std::string> jnames;
    for (std::size_t ji = 0; ji < jv->array.size(); ++ji)
      if (auto e = Joint(rp + ".joints[" + std::to_string(ji) + "]", jv->array[ji], ji, &jnames, &robot)) return *e;
    s_.robots.push_back(std::move(robot));
    return std::nullopt;
  }

  // What a robot entry and a URDF entry share: the base pose and the speed bound.
  std::optional<Error> BaseAndSpeed(const std::string& rp, const Value& rv, Pose* X_WB, double* max_speed_mps) {
    if (const Value* b = rv.Find("base")) {
      OG_TRY(X, ReadPose(r_, rp + ".base", *b));
      *X_WB = X;
    }
    if (const Value* sp = rv.Find("max_speed_mps")) {
      OG_TRY(v, r_.Number(rp + ".max_speed_mps", *sp, 1e-6, 20, "a speed is in m/s and at most 20 m/s"));
      *max_speed_mps = v;
    }
    return std::nullopt;
  }

  // A robot read from a URDF (docs/formats.md, "Robots from URDF"): the
  // files are relative to the scene file's folder.
  std::optional<Error> UrdfRobotEntry(const std::string& rp, const Value& rv) {
    if (auto e = r_.Object(rp, rv, {"name", "base", "max_speed_mps", "urdf", "srdf", "packages", "prefix", "joint_velocity", "fit_slack_m",
                               "fit_max_primitives"}))
      return *e;
#ifdef OCTOGUARD_HAVE_URDF
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(s_.source).parent_path();
    const auto in_dir = [&](const std::string& f) { return fs::path(f).is_absolute() ? f : (dir / f).string(); };
    UrdfOptions o;
    const Value* uv = rv.Find("urdf");
    OG_TRY(urdf, r_.String(rp + ".urdf", *uv));
    if (const Value* nv = rv.Find("name")) {
      OG_TRY(name, r_.Name(rp + ".name", *nv, "/,"));
      o.robot_name = name;
    }
    if (auto e = BaseAndSpeed(rp, rv, &o.X_WB, &o.max_speed_mps)) return *e;
    if (const Value* sv = rv.Find("srdf")) {
      OG_TRY(srdf, r_.String(rp + ".srdf", *sv));
      o.srdf = in_dir(srdf);
    }
    if (const Value* pv = rv.Find("prefix")) {
      OG_TRY(prefix, r_.String(rp + ".prefix", *pv));
      o.prefix = prefix;
    }
    if (const Value* pk = rv.Find("packages")) {
      if (pk->type != T::kObject) return r_.Err(rp + ".packages", *pk, "expected an object {\"package\": \"folder\"}");
      for (std::size_t k = 0; k < pk->keys.size(); ++k) {
        OG_TRY(f, r_.String(rp + ".packages." + pk->keys[k], pk->values[k]));
        o.packages.emplace_back(pk->keys[k], in_dir(f));
      }
    }
    if (const Value* jv = rv.Find("joint_velocity")) {
      if (jv->type != T::kObject)
        return r_.Err(rp + ".joint_velocity", *jv, "expected an object {\"joint\": velocity (rad/s or m/s)}");
      for (std::size_t k = 0; k < jv->keys.size(); ++k) {
        OG_TRY(v, r_.Number(rp + ".joint_velocity." + jv->keys[k], jv->values[k], 1e-9, 1e9, "rad/s or m/s, positive"));
        o.joint_velocity.emplace_back(jv->keys[k], v);
      }
    }
    if (const Value* fv = rv.Find("fit_slack_m")) {
      OG_TRY(v, r_.Number(rp + ".fit_slack_m", *fv, 0, 10, "the mesh covers' slack target, in m"));
      o.fit_slack_m = v;
    }
    if (const Value* fv = rv.Find("fit_max_primitives")) {
      OG_TRY(v, r_.Integer(rp + ".fit_max_primitives", *fv, 1, 1000, "the most primitives per link's meshes"));
      o.fit_max_primitives = static_cast<int>(v);
    }
    auto imported = ImportUrdf(in_dir(urdf), o);
    if (!imported) return r_.Err(rp + ".urdf", *uv, imported.error().message);
    UrdfRobot& u = imported.value();
    const Value& where = rv.Find("name") ? *rv.Find("name") : *uv;
    if (!robot_names_.insert(u.robot.name).second)
      return r_.Err(rp + ".name", where, "duplicate robot name \"" + u.robot.name + "\"");
    for (const LinkSpec& l : u.robot.links)
      for (const LinkPrimitive& p : l.primitives)
        if (auto e = Unique(rp + ".urdf", *uv, p.name)) return *e;
    for (auto& c : u.compatible) s_.compatible.push_back(std::move(c));
    for (auto& n : u.notes) s_.notes.push_back(u.robot.name + ": " + n);
    for (const MeshFit& f : u.fits)
      s_.notes.push_back(u.robot.name + ": mesh " + f.file + " (" + std::to_string(f.vertices) + " vertices) -> " +
                         (f.parts.size() == 1 ? std::string(f.parts[0].shape) + " " + f.parts[0].primitive
                                              : std::to_string(f.parts.size()) + " primitives " + f.parts[0].primitive +
                                                    " .. " + f.parts.back().primitive) +
                         ", slack " + Num(f.slack_m) + " m" +
                         (f.met ? "" : " (over the target " + Num(f.target_m) + " m within " + std::to_string(f.max_parts) +
                                           " primitives)"));
    s_.robots.push_back(std::move(u.robot));
    return std::nullopt;
#else
    return r_.Err(rp + ".urdf", *rv.Find("urdf"),
                  "this build of octoguard reads no URDF (urdfdom, tinyxml2 or assimp was missing: run scripts/setup.sh)");
#endif
  }

  std::optional<Error> Link(const std::string& lp, const Value& l, RobotSpec* robot) {
    if (auto e = r_.Object(lp, l, {"name", "primitives"})) return *e;
    LinkSpec link;
    OG_TRY(lnv, r_.Field(lp, l, "name"));
    OG_TRY(lname, r_.Name(lp + ".name", *lnv, "/"));
    link.name = lname;
    if (const Value* pv = l.Find("primitives")) {
      if (pv->type != T::kArray) return r_.Err(lp + ".primitives", *pv, "expected an array");
      for (std::size_t pi = 0; pi < pv->array.size(); ++pi) {
        const std::string pp = lp + ".primitives[" + std::to_string(pi) + "]";
        OG_TRY(prim, ReadPrimitive(r_, pp, pv->array[pi], true));
        std::string full = robot->name + "/" + link.name;
        if (const Value* pn = pv->array[pi].Find("name")) {
          OG_TRY(pname, r_.Name(pp + ".name", *pn));
          full += "/" + pname;
        } else if (pv->array.size() > 1) {
          full += "/" + std::to_string(pi);
        }
        if (auto e = Unique(pp, pv->array[pi], full)) return *e;
        link.primitives.push_back({full, prim});
      }
    }
    robot->links.push_back(std::move(link));
    return std::nullopt;
  }

  // Joint ji moves links[ji + 1] relative to an earlier link: links[ji] (a
  // serial chain) or any links[k], k <= ji (a tree, e.g. two fingers on a hand).
  std::optional<Error> Joint(const std::string& jp, const Value& j, std::size_t ji, std::set<std::string>* jnames,
                             RobotSpec* robot) {
    if (auto e = r_.Object(jp, j, {"name", "type", "parent", "child", "origin", "axis", "lower", "upper", "velocity"}))
      return *e;
    JointSpec js;
    OG_TRY(jn, r_.Field(jp, j, "name"));
    OG_TRY(jname, r_.Name(jp + ".name", *jn, ","));
    if (!jnames->insert(jname).second) return r_.Err(jp + ".name", *jn, "duplicate joint name \"" + jname + "\"");
    js.name = jname;
    OG_TRY(jt, r_.Field(jp, j, "type"));
    OG_TRY(jtype, r_.String(jp + ".type", *jt));
    const bool continuous = jtype == "continuous";
    if (jtype == "revolute" || continuous) js.type = JointType::kRevolute;
    else if (jtype == "prismatic") js.type = JointType::kPrismatic;
    else return r_.Err(jp + ".type", *jt, "unknown joint type \"" + jtype + "\" (expected revolute, continuous or prismatic)");
    OG_TRY(pv, r_.Field(jp, j, "parent"));
    OG_TRY(parent, r_.String(jp + ".parent", *pv));
    OG_TRY(cv, r_.Field(jp, j, "child"));
    OG_TRY(child, r_.String(jp + ".child", *cv));
    int parent_link = -1;
    for (std::size_t k = 0; k <= ji; ++k)
      if (robot->links[k].name == parent) parent_link = static_cast<int>(k);
    if (parent_link < 0)
      return r_.Err(jp + ".parent", *pv,
                    "expected one of links[0.." + std::to_string(ji) + "], usually \"" + robot->links[ji].name +
                        "\" (joint i moves links[i+1] relative to an earlier link)");
    if (child != robot->links[ji + 1].name)
      return r_.Err(jp + ".child", *cv, "expected \"" + robot->links[ji + 1].name + "\" (joint i moves links[i+1])");
    js.parent_link = parent_link == static_cast<int>(ji) ? -1 : parent_link;
    if (const Value* o = j.Find("origin")) {
      OG_TRY(X, ReadPose(r_, jp + ".origin", *o));
      js.X_PJ = X;
    }
    OG_TRY(av, r_.Field(jp, j, "axis"));
    OG_TRY(axis, r_.Vector(jp + ".axis", *av, -1e3, 1e3, nullptr));
    if (axis.norm() < 1e-9) return r_.Err(jp + ".axis", *av, "the axis must not be zero");
    // An axis already of unit length to rounding is kept bit for bit (as
    // good as normalizing it again, which is not idempotent in floating
    // point), so a written scene reads back to the same axis.
    const double axis_norm = axis.norm();
    js.axis_J = std::abs(axis_norm - 1.0) <= 4 * std::numeric_limits<double>::epsilon() ? axis : Vec3(axis / axis_norm);
    const bool rev = js.type == JointType::kRevolute;
    const double lim = rev ? 4 * M_PI : kMaxLength;
    const char* lh = rev ? "revolute limits are in radians (is it in degrees?)" : "prismatic limits are in metres";
    double lo = -std::numeric_limits<double>::infinity(), up = std::numeric_limits<double>::infinity();
    if (continuous) {
      for (const char* k : {"lower", "upper"})
        if (const Value* x = j.Find(k)) return r_.Err(jp + "." + k, *x, "a continuous joint has no limits");
    } else {
      OG_TRY(lov, r_.Field(jp, j, "lower"));
      OG_TRY(lo_v, r_.Number(jp + ".lower", *lov, -lim, lim, lh));
      OG_TRY(upv, r_.Field(jp, j, "upper"));
      OG_TRY(up_v, r_.Number(jp + ".upper", *upv, -lim, lim, lh));
      if (lo_v > up_v) return r_.Err(jp + ".upper", *upv, "upper limit " + Num(up_v) + " is below lower limit " + Num(lo_v));
      lo = lo_v;
      up = up_v;
    }
    // null: no usable limit is known (an import wrote it so); the robot then
    // needs max_speed_mps (docs/formats.md, "Velocity limits").
    OG_TRY(vv, r_.Field(jp, j, "velocity"));
    double vel = std::numeric_limits<double>::quiet_NaN();
    if (vv->type != T::kNull) {
      OG_TRY(v, r_.Number(jp + ".velocity", *vv, 1e-9, 1e9, rev ? "rad/s, or null when no limit is known"
                                                                : "m/s, or null when no limit is known"));
      vel = v;
    }
    js.lower = lo;
    js.upper = up;
    js.velocity = vel;
    robot->joints.push_back(std::move(js));
    return std::nullopt;
  }

  std::optional<Error> Object(const std::string& op, const Value& o) {
    if (auto e = r_.Object(op, o, {"name", "pose", "movable", "max_speed_mps", "shape"})) return *e;
    SceneObject obj;
    OG_TRY(nv, r_.Field(op, o, "name"));
    OG_TRY(name, r_.Name(op + ".name", *nv, ","));
    if (auto e = Unique(op + ".name", *nv, name)) return *e;
    obj.name = name;
    if (const Value* p = o.Find("pose")) {
      OG_TRY(X, ReadPose(r_, op + ".pose", *p));
      obj.X_WO = X;
    }
    if (const Value* m = o.Find("movable")) {
      if (m->type != T::kBool) return r_.Err(op + ".movable", *m, "expected true or false");
      obj.movable = m->boolean;
    }
    if (const Value* sp = o.Find("max_speed_mps")) {
      OG_TRY(v, r_.Number(op + ".max_speed_mps", *sp, 0, 20, "a speed is in m/s and at most 20 m/s"));
      obj.max_speed_mps = v;
    }
    OG_TRY(sv, r_.Field(op, o, "shape"));
    OG_TRY(shape, ReadPrimitive(r_, op + ".shape", *sv, false));
    obj.shape_O = shape;
    s_.objects.push_back(std::move(obj));
    return std::nullopt;
  }

  std::optional<Error> AttachmentEntry(const std::string& ap, const Value& a) {
    if (auto e = r_.Object(ap, a, {"object", "robot", "link"})) return *e;
    OG_TRY(objv, r_.Field(ap, a, "object"));
    OG_TRY(obj, r_.String(ap + ".object", *objv));
    OG_TRY(rv, r_.Field(ap, a, "robot"));
    OG_TRY(rob, r_.String(ap + ".robot", *rv));
    OG_TRY(lv, r_.Field(ap, a, "link"));
    OG_TRY(link, r_.String(ap + ".link", *lv));
    const auto it = std::find_if(s_.objects.begin(), s_.objects.end(), [&](const SceneObject& o) { return o.name == obj; });
    if (it == s_.objects.end()) return r_.Err(ap + ".object", *objv, "no object named \"" + obj + "\"");
    it->movable = true;  // an attached object moves with its link
    const auto rit = std::find_if(s_.robots.begin(), s_.robots.end(), [&](const RobotSpec& q) { return q.name == rob; });
    if (rit == s_.robots.end()) return r_.Err(ap + ".robot", *rv, "no robot named \"" + rob + "\"");
    if (std::none_of(rit->links.begin(), rit->links.end(), [&](const LinkSpec& l) { return l.name == link; }))
      return r_.Err(ap + ".link", *lv, "robot \"" + rob + "\" has no link named \"" + link + "\"");
    // One link holds an object at a time: a second attachment would silently win.
    for (std::size_t i = 0; i < s_.attachments.size(); ++i)
      if (s_.attachments[i].object == obj)
        return r_.Err(ap + ".object", *objv,
                      "object \"" + obj + "\" is attached twice: attachments[" + std::to_string(i) + "] attaches it to \"" +
                          s_.attachments[i].robot + "/" + s_.attachments[i].link + "\" and this entry to \"" + rob + "/" +
                          link + "\"; an object is held by one link at a time");
    s_.attachments.push_back({obj, rob, link});
    return std::nullopt;
  }

  const Reader& r_;
  Scene& s_;
  std::set<std::string> names_;
  std::set<std::string> robot_names_;
};

}  // namespace

Result<Scene> ParseScene(std::string_view text, const std::string& source) {
  auto doc = json::Parse(text);
  if (!doc) return Error{source + ": " + doc.error().message};
  const Value& root = doc.value();
  const Reader r(source);
  Scene s;
  s.source = source;
  if (auto e = r.Object("scene", root, {"format", "workspace", "octree", "timing", "buffer_m", "robots", "objects",
                                        "attachments", "compatible"}))
    return *e;
  // The sections in the order of the file format; each stops at its first error.
  SceneReader sr(r, &s);
  if (auto e = sr.Format(root)) return *e;
  if (auto e = sr.Workspace(root)) return *e;
  if (auto e = sr.Octree(root)) return *e;
  if (auto e = sr.TimingSection(root)) return *e;
  if (auto e = sr.Buffer(root)) return *e;
  if (auto e = sr.Robots(root)) return *e;
  if (auto e = sr.Objects(root)) return *e;
  if (auto e = sr.Attachments(root)) return *e;
  if (auto e = sr.Compatible(root)) return *e;
  return s;
}

Result<Scene> LoadScene(const std::string& path) {
  auto text = ReadFile(path);
  if (!text) return text.error();
  return ParseScene(text.value(), path);
}

}  // namespace octoguard
