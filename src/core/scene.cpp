// Scene loading and validation, and the safety budget (docs/formats.md,
// docs/safety-buffer.md).
#include "octoguard/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "octoguard/json.h"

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
  if (const Value* f = root.Find("format")) {
    OG_TRY(fmt, r.String("format", *f));
    if (fmt != "octoguard-scene/1")
      return r.Err("format", *f, "unsupported format \"" + fmt + "\" (expected \"octoguard-scene/1\")");
  }

  OG_TRY(ws, r.Field("scene", root, "workspace"));
  if (auto e = r.Object("workspace", *ws, {"origin_m", "edge_m"})) return *e;
  OG_TRY(ov, r.Field("workspace", *ws, "origin_m"));
  OG_TRY(origin, r.Vector("workspace.origin_m", *ov, -1000, 1000, kMetres));
  OG_TRY(ev, r.Field("workspace", *ws, "edge_m"));
  OG_TRY(edge, r.Number("workspace.edge_m", *ev, 1e-3, 1000, kMetres));
  s.origin_m = origin;
  s.edge_m = edge;
  s.lines.emplace_back("workspace.origin_m", ov->line);
  s.lines.emplace_back("workspace.edge_m", ev->line);

  if (const Value* oc = root.Find("octree")) {
    if (auto e = r.Object("octree", *oc, {"split_threshold", "min_edge_m", "node_budget", "entry_budget"})) return *e;
    if (const Value* n = oc->Find("split_threshold")) {
      OG_TRY(nn, r.Integer("octree.split_threshold", *n, 1, 10000, "N is a count of primitives"));
      s.split_threshold = static_cast<int>(nn);
      s.lines.emplace_back("octree.split_threshold", n->line);
    }
    if (const Value* m = oc->Find("min_edge_m")) {
      OG_TRY(me, r.Number("octree.min_edge_m", *m, 1e-6, 1000, kMetres));
      s.min_edge_m = me;
      s.lines.emplace_back("octree.min_edge_m", m->line);
    }
    if (const Value* nb = oc->Find("node_budget")) {
      OG_TRY(x, r.Integer("octree.node_budget", *nb, 1, std::int64_t{1} << 24, "a count of octree nodes"));
      s.node_budget = static_cast<int>(x);
      s.lines.emplace_back("octree.node_budget", nb->line);
    }
    if (const Value* eb = oc->Find("entry_budget")) {
      OG_TRY(x, r.Integer("octree.entry_budget", *eb, 1, std::int64_t{1} << 26, "a count of memberships"));
      s.entry_budget = static_cast<int>(x);
      s.lines.emplace_back("octree.entry_budget", eb->line);
    }
  }

  OG_TRY(tv, r.Field("scene", root, "timing"));
  if (auto e = r.Object("timing", *tv, {"cycle_s", "latency_s", "stop_issue_s", "braking_s", "position_uncertainty_m",
                                        "time_tolerance"}))
    return *e;
  {
    OG_TRY(cv, r.Field("timing", *tv, "cycle_s"));
    OG_TRY(cycle, r.Number("timing.cycle_s", *cv, 1e-5, 10, kSeconds));
    s.timing.cycle_s = cycle;
    s.lines.emplace_back("timing.cycle_s", cv->line);
    const auto opt = [&](const char* key, double hi, const char* hint, double* out) -> std::optional<Error> {
      if (const Value* x = tv->Find(key)) {
        auto n = r.Number(std::string("timing.") + key, *x, 0, hi, hint);
        if (!n) return n.error();
        *out = n.value();
      }
      return std::nullopt;
    };
    if (auto e = opt("latency_s", 10, kSeconds, &s.timing.latency_s)) return *e;
    if (auto e = opt("stop_issue_s", 10, kSeconds, &s.timing.stop_issue_s)) return *e;
    if (auto e = opt("braking_s", 10, kSeconds, &s.timing.braking_s)) return *e;
    if (auto e = opt("position_uncertainty_m", 1, "metres, at most 1", &s.timing.position_uncertainty_m)) return *e;
    if (auto e = opt("time_tolerance", 10, "a share of the cycle", &s.timing.time_tolerance)) return *e;
  }
  if (const Value* b = root.Find("buffer_m")) {
    OG_TRY(buf, r.Number("buffer_m", *b, 0, 10, "a safety buffer is in metres and at most 10 m"));
    s.buffer_m = buf;
  }

  std::set<std::string> names;  // every primitive name, unique
  std::set<std::string> robot_names;
  const auto unique = [&](const std::string& path, const Value& v, const std::string& name) -> std::optional<Error> {
    if (!names.insert(name).second) return r.Err(path, v, "duplicate name \"" + name + "\"");
    return std::nullopt;
  };

  if (const Value* robots = root.Find("robots")) {
    if (robots->type != T::kArray) return r.Err("robots", *robots, "expected an array");
    for (std::size_t ri = 0; ri < robots->array.size(); ++ri) {
      const Value& rv = robots->array[ri];
      const std::string rp = "robots[" + std::to_string(ri) + "]";
      if (auto e = r.Object(rp, rv, {"name", "base", "max_speed_mps", "links", "joints"})) return *e;
      RobotSpec robot;
      OG_TRY(nv, r.Field(rp, rv, "name"));
      OG_TRY(name, r.Name(rp + ".name", *nv, "/,"));
      if (!robot_names.insert(name).second) return r.Err(rp + ".name", *nv, "duplicate robot name \"" + name + "\"");
      robot.name = name;
      if (const Value* b = rv.Find("base")) {
        OG_TRY(X, ReadPose(r, rp + ".base", *b));
        robot.X_WB = X;
      }
      if (const Value* sp = rv.Find("max_speed_mps")) {
        OG_TRY(v, r.Number(rp + ".max_speed_mps", *sp, 1e-6, 20, "a speed is in m/s and at most 20 m/s"));
        robot.max_speed_mps = v;
      }
      OG_TRY(lv, r.Field(rp, rv, "links"));
      if (lv->type != T::kArray || lv->array.empty()) return r.Err(rp + ".links", *lv, "expected a non-empty array of links");
      for (std::size_t li = 0; li < lv->array.size(); ++li) {
        const Value& l = lv->array[li];
        const std::string lp = rp + ".links[" + std::to_string(li) + "]";
        if (auto e = r.Object(lp, l, {"name", "primitives"})) return *e;
        LinkSpec link;
        OG_TRY(lnv, r.Field(lp, l, "name"));
        OG_TRY(lname, r.Name(lp + ".name", *lnv, "/"));
        link.name = lname;
        if (const Value* pv = l.Find("primitives")) {
          if (pv->type != T::kArray) return r.Err(lp + ".primitives", *pv, "expected an array");
          for (std::size_t pi = 0; pi < pv->array.size(); ++pi) {
            const std::string pp = lp + ".primitives[" + std::to_string(pi) + "]";
            OG_TRY(prim, ReadPrimitive(r, pp, pv->array[pi], true));
            std::string full = robot.name + "/" + link.name;
            if (const Value* pn = pv->array[pi].Find("name")) {
              OG_TRY(pname, r.Name(pp + ".name", *pn));
              full += "/" + pname;
            } else if (pv->array.size() > 1) {
              full += "/" + std::to_string(pi);
            }
            if (auto e = unique(pp, pv->array[pi], full)) return *e;
            link.primitives.push_back({full, prim});
          }
        }
        robot.links.push_back(std::move(link));
      }
      OG_TRY(jv, r.Field(rp, rv, "joints"));
      if (jv->type != T::kArray) return r.Err(rp + ".joints", *jv, "expected an array");
      if (jv->array.size() + 1 != robot.links.size())
        return r.Err(rp + ".joints", *jv,
                     "a serial chain of " + std::to_string(robot.links.size()) + " links needs " +
                         std::to_string(robot.links.size() - 1) + " joints, got " + std::to_string(jv->array.size()));
      std::set<std::string> jnames;
      for (std::size_t ji = 0; ji < jv->array.size(); ++ji) {
        const Value& j = jv->array[ji];
        const std::string jp = rp + ".joints[" + std::to_string(ji) + "]";
        if (auto e = r.Object(jp, j, {"name", "type", "parent", "child", "origin", "axis", "lower", "upper", "velocity"}))
          return *e;
        JointSpec js;
        OG_TRY(jn, r.Field(jp, j, "name"));
        OG_TRY(jname, r.Name(jp + ".name", *jn, ","));
        if (!jnames.insert(jname).second) return r.Err(jp + ".name", *jn, "duplicate joint name \"" + jname + "\"");
        js.name = jname;
        OG_TRY(jt, r.Field(jp, j, "type"));
        OG_TRY(jtype, r.String(jp + ".type", *jt));
        if (jtype == "revolute") js.type = JointType::kRevolute;
        else if (jtype == "prismatic") js.type = JointType::kPrismatic;
        else return r.Err(jp + ".type", *jt, "unknown joint type \"" + jtype + "\" (expected revolute or prismatic)");
        OG_TRY(pv, r.Field(jp, j, "parent"));
        OG_TRY(parent, r.String(jp + ".parent", *pv));
        OG_TRY(cv, r.Field(jp, j, "child"));
        OG_TRY(child, r.String(jp + ".child", *cv));
        if (parent != robot.links[ji].name)
          return r.Err(jp + ".parent", *pv, "expected \"" + robot.links[ji].name + "\" (joint i joins links[i] to links[i+1])");
        if (child != robot.links[ji + 1].name)
          return r.Err(jp + ".child", *cv, "expected \"" + robot.links[ji + 1].name + "\" (joint i joins links[i] to links[i+1])");
        if (const Value* o = j.Find("origin")) {
          OG_TRY(X, ReadPose(r, jp + ".origin", *o));
          js.X_PJ = X;
        }
        OG_TRY(av, r.Field(jp, j, "axis"));
        OG_TRY(axis, r.Vector(jp + ".axis", *av, -1e3, 1e3, nullptr));
        if (axis.norm() < 1e-9) return r.Err(jp + ".axis", *av, "the axis must not be zero");
        js.axis_J = axis.normalized();
        const bool rev = js.type == JointType::kRevolute;
        const double lim = rev ? 4 * M_PI : kMaxLength;
        const char* lh = rev ? "revolute limits are in radians (is it in degrees?)" : "prismatic limits are in metres";
        OG_TRY(lov, r.Field(jp, j, "lower"));
        OG_TRY(lo, r.Number(jp + ".lower", *lov, -lim, lim, lh));
        OG_TRY(upv, r.Field(jp, j, "upper"));
        OG_TRY(up, r.Number(jp + ".upper", *upv, -lim, lim, lh));
        if (lo > up) return r.Err(jp + ".upper", *upv, "upper limit " + Num(up) + " is below lower limit " + Num(lo));
        OG_TRY(vv, r.Field(jp, j, "velocity"));
        OG_TRY(vel, r.Number(jp + ".velocity", *vv, 1e-9, rev ? 50.0 : 20.0,
                             rev ? "rad/s, at most 50 (is it in degrees per second?)" : "m/s, at most 20"));
        js.lower = lo;
        js.upper = up;
        js.velocity = vel;
        robot.joints.push_back(std::move(js));
      }
      s.robots.push_back(std::move(robot));
    }
  }

  if (const Value* objects = root.Find("objects")) {
    if (objects->type != T::kArray) return r.Err("objects", *objects, "expected an array");
    for (std::size_t oi = 0; oi < objects->array.size(); ++oi) {
      const Value& o = objects->array[oi];
      const std::string op = "objects[" + std::to_string(oi) + "]";
      if (auto e = r.Object(op, o, {"name", "pose", "movable", "max_speed_mps", "shape"})) return *e;
      SceneObject obj;
      OG_TRY(nv, r.Field(op, o, "name"));
      OG_TRY(name, r.Name(op + ".name", *nv, ","));
      if (auto e = unique(op + ".name", *nv, name)) return *e;
      obj.name = name;
      if (const Value* p = o.Find("pose")) {
        OG_TRY(X, ReadPose(r, op + ".pose", *p));
        obj.X_WO = X;
      }
      if (const Value* m = o.Find("movable")) {
        if (m->type != T::kBool) return r.Err(op + ".movable", *m, "expected true or false");
        obj.movable = m->boolean;
      }
      if (const Value* sp = o.Find("max_speed_mps")) {
        OG_TRY(v, r.Number(op + ".max_speed_mps", *sp, 0, 20, "a speed is in m/s and at most 20 m/s"));
        obj.max_speed_mps = v;
      }
      OG_TRY(sv, r.Field(op, o, "shape"));
      OG_TRY(shape, ReadPrimitive(r, op + ".shape", *sv, false));
      obj.shape_O = shape;
      s.objects.push_back(std::move(obj));
    }
  }

  const auto find_object = [&](const std::string& n) {
    return std::find_if(s.objects.begin(), s.objects.end(), [&](const SceneObject& o) { return o.name == n; });
  };
  if (const Value* at = root.Find("attachments")) {
    if (at->type != T::kArray) return r.Err("attachments", *at, "expected an array");
    for (std::size_t ai = 0; ai < at->array.size(); ++ai) {
      const Value& a = at->array[ai];
      const std::string ap = "attachments[" + std::to_string(ai) + "]";
      if (auto e = r.Object(ap, a, {"object", "robot", "link"})) return *e;
      Attachment x;
      OG_TRY(objv, r.Field(ap, a, "object"));
      OG_TRY(obj, r.String(ap + ".object", *objv));
      OG_TRY(rv, r.Field(ap, a, "robot"));
      OG_TRY(rob, r.String(ap + ".robot", *rv));
      OG_TRY(lv, r.Field(ap, a, "link"));
      OG_TRY(link, r.String(ap + ".link", *lv));
      const auto it = find_object(obj);
      if (it == s.objects.end()) return r.Err(ap + ".object", *objv, "no object named \"" + obj + "\"");
      it->movable = true;  // an attached object moves with its link
      const auto rit = std::find_if(s.robots.begin(), s.robots.end(), [&](const RobotSpec& q) { return q.name == rob; });
      if (rit == s.robots.end()) return r.Err(ap + ".robot", *rv, "no robot named \"" + rob + "\"");
      if (std::none_of(rit->links.begin(), rit->links.end(), [&](const LinkSpec& l) { return l.name == link; }))
        return r.Err(ap + ".link", *lv, "robot \"" + rob + "\" has no link named \"" + link + "\"");
      s.attachments.push_back({obj, rob, link});
    }
  }

  if (const Value* cp = root.Find("compatible")) {
    if (cp->type != T::kArray) return r.Err("compatible", *cp, "expected an array of [name, name] pairs");
    for (std::size_t ci = 0; ci < cp->array.size(); ++ci) {
      const Value& c = cp->array[ci];
      const std::string pp = "compatible[" + std::to_string(ci) + "]";
      if (c.type != T::kArray || c.array.size() != 2) return r.Err(pp, c, "expected a pair [name, name]");
      OG_TRY(a, r.String(pp + "[0]", c.array[0]));
      OG_TRY(b, r.String(pp + "[1]", c.array[1]));
      for (int k = 0; k < 2; ++k) {
        const std::string& n = k == 0 ? a : b;
        if (!names.count(n))
          return r.Err(pp + "[" + std::to_string(k) + "]", c.array[k], "no primitive named \"" + n + "\"");
      }
      s.compatible.emplace_back(a, b);
    }
  }
  return s;
}

Result<Scene> LoadScene(const std::string& path) {
  auto text = ReadFile(path);
  if (!text) return text.error();
  return ParseScene(text.value(), path);
}

Result<SafetyBudget> DeriveSafetyBudget(const Scene& scene) {
  SafetyBudget b;
  const Timing& t = scene.timing;
  for (const RobotSpec& robot : scene.robots) {
    SafetyBudget::PerRobot p;
    p.name = robot.name;
    std::vector<std::pair<int, Primitive>> attached;
    for (const Attachment& a : scene.attachments) {
      if (a.robot != robot.name) continue;
      const auto obj = std::find_if(scene.objects.begin(), scene.objects.end(),
                                    [&](const SceneObject& o) { return o.name == a.object; });
      const auto link = std::find_if(robot.links.begin(), robot.links.end(),
                                     [&](const LinkSpec& l) { return l.name == a.link; });
      if (obj == scene.objects.end() || link == robot.links.end()) continue;
      // The object's extent in the link frame at the zero configuration.
      std::vector<Pose> X(robot.links.size());
      const std::vector<double> q(robot.joints.size(), 0.0);
      Forward(robot, q, X);
      const auto li = static_cast<int>(link - robot.links.begin());
      attached.emplace_back(li, Transformed(obj->shape_O, X[li].inverse() * obj->X_WO));
    }
    p.derived_speed_mps = DerivedSpeedBound(robot, attached);
    p.speed_mps = robot.max_speed_mps > 0 ? robot.max_speed_mps : p.derived_speed_mps;
    p.reaction_m = p.speed_mps * (t.latency_s + t.cycle_s + t.stop_issue_s);
    p.stopping_m = p.speed_mps * t.braking_s;
    p.uncertainty_m = t.position_uncertainty_m;
    p.buffer_m = p.reaction_m + p.stopping_m + p.uncertainty_m;
    b.derived_buffer_m = std::max(b.derived_buffer_m, p.buffer_m);
    b.max_speed_mps = std::max(b.max_speed_mps, p.speed_mps);
    b.robots.push_back(p);
  }
  for (const SceneObject& o : scene.objects)
    if (o.movable) b.max_speed_mps = std::max(b.max_speed_mps, o.max_speed_mps);
  b.buffer_m = b.derived_buffer_m;
  if (scene.buffer_m) {
    if (*scene.buffer_m < b.derived_buffer_m)
      return Error{scene.source + ": buffer_m " + Num(*scene.buffer_m) + " m is below the " + Num(b.derived_buffer_m) +
                   " m that speed and latency require (docs/safety-buffer.md); raise it or remove it to use the derived value"};
    b.buffer_m = *scene.buffer_m;
  }
  b.max_step_m = b.max_speed_mps * t.cycle_s;
  // The smallest root / 2^k that is at least the largest step.
  double edge = scene.edge_m;
  while (edge * 0.5 >= b.max_step_m && edge * 0.5 >= scene.edge_m / double(1 << 24)) edge *= 0.5;
  b.min_edge_m = edge;
  b.speed_min_edge_m = edge;
  if (scene.min_edge_m) {
    if (*scene.min_edge_m < b.max_step_m)
      return Error{scene.source + ": octree.min_edge_m " + Num(*scene.min_edge_m) + " m is below the largest step per cycle, " +
                   Num(b.max_step_m) + " m: the incremental update would be incomplete"};
    b.min_edge_m = *scene.min_edge_m;
    b.speed_min_edge_m = *scene.min_edge_m;
  }
  return b;
}

}  // namespace octoguard
