// Serial robot arms with URDF semantics: each joint has an origin (xyz,
// roll-pitch-yaw) in its parent link's frame, an axis in its own frame,
// position limits and a velocity limit; the child link's frame is the joint
// frame moved by the joint (X_WC = X_WP * X_PJ * motion(q)).
//
// Contracts:
//   K1  Forward: X_WL[0] = X_WB and X_WL[i+1] = X_WL[p(i)] * X_PJ[i] * M_i(q_i),
//       p(i) = ParentLink(robot, i) (i for a chain), M a rotation of q about
//       the axis (revolute, continuous) or a translation of q along it
//       (prismatic). A robot is a tree of links (a URDF's, with its fixed
//       joints merged): links are in topological order, p(i) <= i.
//   K2  SpeedBound: no point of any link primitive moves faster than the bound
//       when every |dq_i/dt| <= its velocity limit and q stays in its limits
//       (proof in docs/safety-buffer.md; tested by finite differences).
#pragma once

#include <cstdint>

#include <Eigen/Geometry>
#include <span>
#include <string>
#include <vector>

#include "octoguard/core/geometry.h"

namespace octoguard {

using Pose = Eigen::Isometry3d;

/// A rigid motion: a finite translation and a rotation (IsRotation). The
/// monitor refuses any other pose of a robot base, a joint origin or an
/// object: a scaled or sheared pose would silently change a primitive's
/// shape (a capsule's length) while its radius stayed the same.
[[nodiscard]] bool IsRigid(const Pose& X) noexcept;

/// X from xyz (m) and roll-pitch-yaw (rad), URDF convention:
/// R = Rz(yaw) * Ry(pitch) * Rx(roll).
Pose PoseFromXyzRpy(const Vec3& xyz_m, const Vec3& rpy_rad);

/// A continuous joint is a revolute joint without limits (lower = -inf, upper = +inf).
enum class JointType : std::uint8_t { kRevolute, kPrismatic };

struct JointSpec {
  std::string name;
  JointType type = JointType::kRevolute;
  Pose X_PJ = Pose::Identity();  ///< joint origin in the parent link's frame
  Vec3 axis_J = Vec3::UnitZ();   ///< unit axis in the joint frame
  double lower = -M_PI, upper = M_PI;  ///< rad or m
  /// rad/s or m/s. NaN: no usable limit is known (a URDF's absent, zero or
  /// placeholder value); the robot then needs its own speed bound
  /// (RobotSpec::max_speed_mps), else DeriveSafetyBudget refuses the scene.
  double velocity = 1.0;
  /// The link this joint moves its child relative to: -1 means links[i]
  /// (a serial chain); else an earlier link, parent_link <= i (a tree).
  int parent_link = -1;
};

struct LinkPrimitive {
  std::string name;    ///< full name, e.g. "left/link6"
  Primitive shape_L;   ///< in the link's frame
};

struct LinkSpec {
  std::string name;
  std::vector<LinkPrimitive> primitives;
};

/// links[0] is fixed to the base; joints[i] moves links[i + 1] relative to
/// links[ParentLink(robot, i)] (links[i] in a serial chain).
struct RobotSpec {
  std::string name;
  Pose X_WB = Pose::Identity();
  std::vector<LinkSpec> links;
  std::vector<JointSpec> joints;
  double max_speed_mps = 0.0;  ///< given bound; 0 means derive it (K2)
};

/// The index of the link joint i moves relative to (joints[i].parent_link, or
/// i when it is -1).
[[nodiscard]] inline int ParentLink(const RobotSpec& robot, std::size_t i) noexcept {
  const int p = robot.joints[i].parent_link;
  return p < 0 ? static_cast<int>(i) : p;
}

/// K1. @pre q.size() == joints.size(), X_WL.size() == links.size(). No allocation.
void Forward(const RobotSpec& robot, std::span<const double> q, std::span<Pose> X_WL) noexcept;

/// What Forward decides per joint from the description alone (the joint's
/// coordinate axis, whether its origin has a rotation), decided once, so
/// that a monitor's cycle does not decide it again. The same poses, bit for
/// bit, as Forward without a plan.
struct ForwardPlan {
  std::vector<std::int8_t> axis;    ///< 0, 1, 2: revolute about that coordinate axis; -1: any other joint
  std::vector<std::uint8_t> plain;  ///< 1: the joint origin's rotation is the identity
};
ForwardPlan PlanForward(const RobotSpec& robot);
/// K1 with a plan made by PlanForward for this robot. No allocation.
void Forward(const RobotSpec& robot, const ForwardPlan& plan, std::span<const double> q, std::span<Pose> X_WL) noexcept;

/// The primitive given in frame L, expressed in W.
Primitive Transformed(const Primitive& p_L, const Pose& X_WL) noexcept;

/// R_i for each joint: an upper bound of the distance from joint i's origin
/// to any point of the links it moves (prismatic joints: 0, they add their
/// velocity directly). A joint-space velocity dq then moves no point faster
/// than sum_i |dq_i| R_i (revolute) + sum_i |dq_i| (prismatic).
std::vector<double> JointReach(const RobotSpec& robot, std::span<const std::pair<int, Primitive>> attached_L = {});

/// K2: the largest speed of any point of the robot's link primitives
/// (and of the extra primitives attached to links, if given), from the joint
/// velocity limits and the chain's geometry.
double DerivedSpeedBound(const RobotSpec& robot,
                         std::span<const std::pair<int, Primitive>> attached_L = {});

}  // namespace octoguard
