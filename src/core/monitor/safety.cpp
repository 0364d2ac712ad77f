// The safety buffer and minimum node edge from speed and latency
// (docs/safety-buffer.md): see include/octoguard/core/scene.h.
#include <algorithm>
#include <cmath>
#include <vector>

#include "octoguard/core/robot.h"
#include "octoguard/core/scene.h"

namespace octoguard {

Result<SafetyBudget> DeriveSafetyBudget(const Scene& scene) {
  SafetyBudget b;
  const Timing& t = scene.timing;
  if (!(t.compute_budget_s >= 0) || !std::isfinite(t.compute_budget_s))
    return Error{scene.source + ": timing.compute_budget_s must be finite and >= 0, got " + Num(t.compute_budget_s)};
  if (t.compute_budget_s > t.cycle_s)
    return Error{scene.source + ": timing.compute_budget_s " + Num(t.compute_budget_s) + " s exceeds timing.cycle_s " +
                 Num(t.cycle_s) + " s: the monitor would fall behind its input and T_r would grow without bound"};
  b.reaction_s = t.latency_s + t.cycle_s + t.compute_budget_s + t.stop_issue_s;
  b.compute_budget_declared = t.compute_budget_s > 0;
  b.deadline_s = b.compute_budget_declared ? t.compute_budget_s : t.cycle_s;
  for (const RobotSpec& robot : scene.robots) {
    SafetyBudget::PerRobot p;
    p.name = robot.name;
    if (robot.joints.size() + 1 != robot.links.size())  // a robot without links fails this too
      return Error{scene.source + ": robot \"" + robot.name + "\" has " + std::to_string(robot.links.size()) + " links and " +
                   std::to_string(robot.joints.size()) + " joints; each link after the first is moved by one joint"};
    for (std::size_t i = 0; i < robot.joints.size(); ++i)
      if (robot.joints[i].parent_link > static_cast<int>(i))
        return Error{scene.source + ": robot \"" + robot.name + "\", joint \"" + robot.joints[i].name +
                     "\": its parent link comes after its child (links must be in topological order)"};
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
    // K2 needs every joint's velocity limit; without one the robot's own bound
    // is the only one (docs/formats.md, "Robots from URDF").
    std::string unknown;
    for (const JointSpec& j : robot.joints)
      if (!(j.velocity > 0) || !std::isfinite(j.velocity)) unknown += (unknown.empty() ? "\"" : ", \"") + j.name + "\"";
    if (!unknown.empty() && !(robot.max_speed_mps > 0))
      return Error{scene.source + ": robot \"" + robot.name + "\": joints " + unknown +
                   " have no usable velocity limit (absent, 0 or a placeholder in the URDF), so the speed bound cannot be "
                   "derived: give the robot max_speed_mps in the scene, or import with --joint-velocity NAME=V"};
    p.derived_speed_mps = unknown.empty() ? DerivedSpeedBound(robot, attached) : 0.0;
    p.speed_mps = robot.max_speed_mps > 0 ? robot.max_speed_mps : p.derived_speed_mps;
    p.reaction_m = p.speed_mps * b.reaction_s;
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
