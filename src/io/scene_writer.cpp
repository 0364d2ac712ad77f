// The scene file writer (docs/formats.md): a Scene as an octoguard-scene/1
// document that ParseScene reads back to the same Scene (numbers with 17
// significant digits; rotations as roll-pitch-yaw, exact to rounding).
#include <cmath>
#include <cstdio>
#include <string>

#include "octoguard/io/report.h"
#include "octoguard/io/scene_file.h"

namespace octoguard {
namespace {

std::string N(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x == 0 ? 0.0 : x);  // no "-0"
  return b;
}

std::string V(const Vec3& v) { return "[" + N(v.x()) + ", " + N(v.y()) + ", " + N(v.z()) + "]"; }

}  // namespace

Vec3 RpyFromRotation(const Mat3& R) {
  // R = Rz(yaw) Ry(pitch) Rx(roll).
  const double c = std::hypot(R(0, 0), R(1, 0));
  if (c > 1e-12) return {std::atan2(R(2, 1), R(2, 2)), std::atan2(-R(2, 0), c), std::atan2(R(1, 0), R(0, 0))};
  // Gimbal lock: pitch +-pi/2; only roll -+ yaw is defined, roll is set to 0.
  return {0.0, std::atan2(-R(2, 0), c), std::atan2(-R(0, 1), R(1, 1))};
}

namespace {

std::string PoseJson(const Pose& X) {
  return "{\"xyz_m\": " + V(X.translation()) + ", \"rpy_rad\": " + V(RpyFromRotation(X.linear())) + "}";
}

std::string PrimitiveJson(const Primitive& p, const std::string& name) {
  std::string s = "{";
  if (!name.empty()) s += "\"name\": " + JsonQuote(name) + ", ";
  switch (p.kind) {
    case CoreKind::kPoint: s += "\"type\": \"sphere\", \"center_m\": " + V(p.a); break;
    case CoreKind::kSegment: s += "\"type\": \"capsule\", \"a_m\": " + V(p.a) + ", \"b_m\": " + V(p.b); break;
    case CoreKind::kBox:
      s += "\"type\": \"box\", \"center_m\": " + V(p.a) + ", \"rpy_rad\": " + V(RpyFromRotation(p.R)) +
           ", \"half_extents_m\": " + V(p.half);
      break;
  }
  return s + ", \"radius_m\": " + N(p.radius) + "}";
}

}  // namespace

std::string WriteScene(const Scene& s) {
  std::string o = "{\n  \"format\": \"octoguard-scene/1\",\n";
  o += "  \"workspace\": {\"origin_m\": " + V(s.origin_m) + ", \"edge_m\": " + N(s.edge_m) + "},\n";
  o += "  \"octree\": {\"split_threshold\": " + std::to_string(s.split_threshold);
  if (s.min_edge_m) o += ", \"min_edge_m\": " + N(*s.min_edge_m);
  if (s.node_budget > 0) o += ", \"node_budget\": " + std::to_string(s.node_budget);
  if (s.entry_budget > 0) o += ", \"entry_budget\": " + std::to_string(s.entry_budget);
  o += "},\n";
  const Timing& t = s.timing;
  o += "  \"timing\": {\"cycle_s\": " + N(t.cycle_s) + ", \"latency_s\": " + N(t.latency_s) + ", \"stop_issue_s\": " +
       N(t.stop_issue_s) + ", \"braking_s\": " + N(t.braking_s) + ", \"position_uncertainty_m\": " +
       N(t.position_uncertainty_m) + ", \"time_tolerance\": " + N(t.time_tolerance);
  if (t.compute_budget_s > 0) o += ", \"compute_budget_s\": " + N(t.compute_budget_s);
  o += "},\n";
  if (s.buffer_m) o += "  \"buffer_m\": " + N(*s.buffer_m) + ",\n";
  o += "  \"robots\": [";
  for (std::size_t r = 0; r < s.robots.size(); ++r) {
    const RobotSpec& rb = s.robots[r];
    o += std::string(r ? "," : "") + "\n    {\"name\": " + JsonQuote(rb.name) + ", \"base\": " + PoseJson(rb.X_WB);
    if (rb.max_speed_mps > 0) o += ", \"max_speed_mps\": " + N(rb.max_speed_mps);
    o += ",\n     \"links\": [";
    for (std::size_t l = 0; l < rb.links.size(); ++l) {
      const LinkSpec& ln = rb.links[l];
      const std::string stem = rb.name + "/" + ln.name;
      o += std::string(l ? "," : "") + "\n       {\"name\": " + JsonQuote(ln.name) + ", \"primitives\": [";
      for (std::size_t p = 0; p < ln.primitives.size(); ++p) {
        const std::string& full = ln.primitives[p].name;
        const std::string label = full == stem ? "" : full.substr(std::min(full.size(), stem.size() + 1));
        o += std::string(p ? ",\n         " : "\n         ") + PrimitiveJson(ln.primitives[p].shape_L, label);
      }
      o += "]}";
    }
    o += "],\n     \"joints\": [";
    for (std::size_t j = 0; j < rb.joints.size(); ++j) {
      const JointSpec& js = rb.joints[j];
      const bool continuous = js.type == JointType::kRevolute && std::isinf(js.lower) && std::isinf(js.upper);
      o += std::string(j ? "," : "") + "\n       {\"name\": " + JsonQuote(js.name) + ", \"type\": \"" +
           (continuous ? "continuous" : js.type == JointType::kRevolute ? "revolute" : "prismatic") + "\", \"parent\": " +
           JsonQuote(rb.links[static_cast<std::size_t>(ParentLink(rb, j))].name) + ", \"child\": " +
           JsonQuote(rb.links[j + 1].name) + ",\n        \"origin\": " + PoseJson(js.X_PJ) + ", \"axis\": " + V(js.axis_J);
      if (!continuous) o += ", \"lower\": " + N(js.lower) + ", \"upper\": " + N(js.upper);
      o += ", \"velocity\": " + (std::isnan(js.velocity) ? std::string("null") : N(js.velocity)) + "}";
    }
    o += "]}";
  }
  o += "\n  ],\n  \"objects\": [";
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const SceneObject& ob = s.objects[i];
    o += std::string(i ? "," : "") + "\n    {\"name\": " + JsonQuote(ob.name) + ", \"pose\": " + PoseJson(ob.X_WO) +
         ", \"movable\": " + (ob.movable ? "true" : "false");
    if (ob.max_speed_mps > 0) o += ", \"max_speed_mps\": " + N(ob.max_speed_mps);
    o += ", \"shape\": " + PrimitiveJson(ob.shape_O, "") + "}";
  }
  o += "\n  ],\n  \"attachments\": [";
  for (std::size_t i = 0; i < s.attachments.size(); ++i)
    o += std::string(i ? ", " : "") + "{\"object\": " + JsonQuote(s.attachments[i].object) + ", \"robot\": " +
         JsonQuote(s.attachments[i].robot) + ", \"link\": " + JsonQuote(s.attachments[i].link) + "}";
  o += "],\n  \"compatible\": [";
  for (std::size_t i = 0; i < s.compatible.size(); ++i)
    o += std::string(i ? ",\n    " : "\n    ") + "[" + JsonQuote(s.compatible[i].first) + ", " +
         JsonQuote(s.compatible[i].second) + "]";
  o += s.compatible.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return o;
}

}  // namespace octoguard
