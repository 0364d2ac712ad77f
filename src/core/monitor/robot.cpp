// Forward kinematics and the speed bound of a serial arm.
#include "octoguard/core/robot.h"

#include <algorithm>
#include <cmath>

namespace octoguard {

bool IsRigid(const Pose& X) noexcept { return X.translation().allFinite() && IsRotation(X.linear()); }

Pose PoseFromXyzRpy(const Vec3& xyz_m, const Vec3& rpy_rad) {
  Pose X = Pose::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy_rad.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy_rad.y(), Vec3::UnitY()) *
                Eigen::AngleAxisd(rpy_rad.x(), Vec3::UnitX()))
                   .toRotationMatrix();
  X.translation() = xyz_m;
  return X;
}

namespace {

// The coordinate axis of a revolute joint (0, 1, 2), or -1.
int AxisOf(const JointSpec& j) noexcept {
  if (j.type != JointType::kRevolute) return -1;
  const Vec3& ax = j.axis_J;
  if (ax.x() == 1 && ax.y() == 0 && ax.z() == 0) return 0;
  if (ax.x() == 0 && ax.y() == 1 && ax.z() == 0) return 1;
  if (ax.x() == 0 && ax.y() == 0 && ax.z() == 1) return 2;
  return -1;
}

// One joint of Forward: X_WL[i+1] = X_WL[p(i)] * X_PJ * M(q), composed as
// rotations and translations (a rigid transform's last row is known; a 4x4
// product would spend half its work on it). `plain`: the joint origin has no
// rotation (the usual URDF case), which skips a 3x3 product; `k`: the
// coordinate axis of a revolute joint, about which the rotation only mixes
// two columns (R_WJ * Rx/Ry/Rz(q) without forming the 3x3 product).
inline void ForwardJoint(const RobotSpec& robot, std::size_t i, bool plain, int k, double qi,
                         std::span<Pose> X_WL) noexcept {
  const JointSpec& j = robot.joints[i];
  const Pose& X_WP = X_WL[static_cast<std::size_t>(ParentLink(robot, i))];
  const Mat3 R_WJ = plain ? Mat3(X_WP.linear()) : Mat3(X_WP.linear() * j.X_PJ.linear());
  Vec3 p_WJ = X_WP.linear() * j.X_PJ.translation() + X_WP.translation();
  Pose& X_WC = X_WL[i + 1];
  X_WC.makeAffine();
  if (j.type == JointType::kRevolute) {
    const double c = std::cos(qi), sn = std::sin(qi);
    if (k >= 0) {
      const int u = (k + 1) % 3, v = (k + 2) % 3;  // the rotated plane: e_u -> c e_u + s e_v
      X_WC.linear().col(k) = R_WJ.col(k);
      X_WC.linear().col(u) = c * R_WJ.col(u) + sn * R_WJ.col(v);
      X_WC.linear().col(v) = c * R_WJ.col(v) - sn * R_WJ.col(u);
    } else {
      X_WC.linear() = R_WJ * Eigen::AngleAxisd(qi, j.axis_J).toRotationMatrix();
    }
  } else {
    X_WC.linear() = R_WJ;
    p_WJ += R_WJ * (qi * j.axis_J);
  }
  X_WC.translation() = p_WJ;
}

}  // namespace

void Forward(const RobotSpec& robot, std::span<const double> q, std::span<Pose> X_WL) noexcept {
  X_WL[0] = robot.X_WB;
  for (std::size_t i = 0; i < robot.joints.size(); ++i)
    ForwardJoint(robot, i, robot.joints[i].X_PJ.linear() == Mat3::Identity(), AxisOf(robot.joints[i]), q[i], X_WL);
}

ForwardPlan PlanForward(const RobotSpec& robot) {
  ForwardPlan plan;
  for (const JointSpec& j : robot.joints) {
    plan.axis.push_back(static_cast<std::int8_t>(AxisOf(j)));
    plan.plain.push_back(j.X_PJ.linear() == Mat3::Identity() ? 1 : 0);
  }
  return plan;
}

void Forward(const RobotSpec& robot, const ForwardPlan& plan, std::span<const double> q, std::span<Pose> X_WL) noexcept {
  X_WL[0] = robot.X_WB;
  for (std::size_t i = 0; i < robot.joints.size(); ++i)
    ForwardJoint(robot, i, plan.plain[i] != 0, plan.axis[i], q[i], X_WL);
}

Primitive Transformed(const Primitive& p_L, const Pose& X_WL) noexcept {
  Primitive p = p_L;
  p.a = X_WL * p_L.a;
  p.b = X_WL * p_L.b;
  if (p_L.kind == CoreKind::kBox) {
    p.R = X_WL.linear() * p_L.R;
    p.b = p.a;
  }
  return p;
}

namespace {

// The farthest any point of the primitive (core and radius) is from the
// frame's origin.
double Extent(const Primitive& p) {
  double e = std::max(p.a.norm(), p.b.norm());
  if (p.kind == CoreKind::kBox) e = p.a.norm() + p.half.norm();
  return e + p.radius;
}

}  // namespace

// For revolute joint i (origin o_i, the origin of link i+1), a point p of a
// link m in the subtree of link i+1 moves at |w_i| dist(p, axis) <= v_i |p - o_i|,
// and |p - o_i| <= sum_k (|t_k| + travel_k) + extent_m over the joints k on
// the path from link i+1 down to link m, where t_k is joint k's origin offset
// and travel_k a prismatic joint's largest extension. A prismatic joint adds
// v_i. A point of link m moves only by the joints above it (its ancestors):
// summing their contributions bounds its speed (triangle inequality), and the
// largest such sum over the links bounds the robot. For a serial chain every
// joint is above the last link, so the bound is the sum over all joints.
std::vector<double> JointReach(const RobotSpec& robot, std::span<const std::pair<int, Primitive>> attached_L) {
  const std::size_t n = robot.joints.size();
  std::vector<double> extent(robot.links.size(), 0.0);
  for (std::size_t m = 0; m < robot.links.size(); ++m)
    for (const auto& lp : robot.links[m].primitives) extent[m] = std::max(extent[m], Extent(lp.shape_L));
  for (const auto& [link, prim] : attached_L)
    if (link >= 0 && static_cast<std::size_t>(link) < extent.size())
      extent[link] = std::max(extent[link], Extent(prim));
  std::vector<double> reach(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (robot.joints[i].type == JointType::kPrismatic) continue;
    for (std::size_t m = i + 1; m < robot.links.size(); ++m) {
      // Walk up from link m to link i+1, summing the joints in between (the
      // joint that moves link c is joints[c - 1]).
      double r = extent[m];
      std::size_t c = m;
      while (c > i + 1) {
        const JointSpec& k = robot.joints[c - 1];
        r += k.X_PJ.translation().norm();
        if (k.type == JointType::kPrismatic) r += std::max(std::abs(k.lower), std::abs(k.upper));
        c = static_cast<std::size_t>(ParentLink(robot, c - 1));
      }
      if (c == i + 1) reach[i] = std::max(reach[i], r);  // m is in joint i's subtree
    }
  }
  return reach;
}

double DerivedSpeedBound(const RobotSpec& robot, std::span<const std::pair<int, Primitive>> attached_L) {
  const std::vector<double> reach = JointReach(robot, attached_L);
  // The largest sum over one link's ancestor joints.
  double v = 0.0;
  for (std::size_t m = 1; m <= robot.joints.size(); ++m) {
    double vm = 0.0;
    for (std::size_t c = m; c > 0; c = static_cast<std::size_t>(ParentLink(robot, c - 1))) {
      const JointSpec& j = robot.joints[c - 1];
      vm += j.velocity * (j.type == JointType::kPrismatic ? 1.0 : reach[c - 1]);
    }
    v = std::max(v, vm);
  }
  return v;
}

}  // namespace octoguard
