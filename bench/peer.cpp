#include "peer.h"

#include <Eigen/Geometry>

namespace octoguard::bench {

namespace {

// The shape's frame: centre, and for a capsule its axis along z.
PeerPrim Describe(const Primitive& p_L, double extension, std::string* unsupported) {
  PeerPrim out;
  out.kind = p_L.kind;
  out.radius = p_L.radius + extension;
  out.X_LP = Pose::Identity();
  switch (p_L.kind) {
    case CoreKind::kPoint:
      out.X_LP.translation() = p_L.a;
      break;
    case CoreKind::kSegment: {
      const Vec3 d = p_L.b - p_L.a;
      out.length = d.norm();
      out.X_LP.translation() = 0.5 * (p_L.a + p_L.b);
      if (out.length > 0)
        out.X_LP.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), d / out.length).toRotationMatrix();
      else
        out.kind = CoreKind::kPoint;
      break;
    }
    case CoreKind::kBox:
      out.X_LP.translation() = p_L.a;
      out.X_LP.linear() = p_L.R;
      out.half = p_L.half;
      if (out.radius != 0 && unsupported->empty()) *unsupported = "a rounded (or moving, extended) box";
      break;
  }
  return out;
}

}  // namespace

PeerScene MakePeerScene(const Scene& scene, const Monitor& monitor) {
  PeerScene ps;
  ps.scene = &scene;
  const double buffer = monitor.Budget().buffer_m;
  int id = 0;
  for (std::size_t r = 0; r < scene.robots.size(); ++r) {
    const RobotSpec& spec = scene.robots[r];
    for (std::size_t l = 0; l < spec.links.size(); ++l)
      for (const LinkPrimitive& lp : spec.links[l].primitives) {
        const bool moving = l > 0;
        PeerPrim p = Describe(lp.shape_L, moving ? buffer : 0.0, &ps.unsupported);
        p.id = id++;
        if (moving) {
          p.robot = static_cast<int>(r);
          p.link = static_cast<int>(l);
        } else {
          p.X_LP = spec.X_WB * p.X_LP;
        }
        ps.prims.push_back(p);
      }
  }
  for (const SceneObject& so : scene.objects) {
    if (so.movable && ps.unsupported.empty()) ps.unsupported = "a movable object";
    PeerPrim p = Describe(so.shape_O, 0.0, &ps.unsupported);
    p.id = id++;
    p.X_LP = so.X_WO * p.X_LP;
    ps.prims.push_back(p);
  }
  const int n = static_cast<int>(ps.prims.size());
  ps.moving_row.assign(n, -1);
  for (const PeerPrim& p : ps.prims)
    if (p.robot >= 0) {
      ps.moving_row[p.id] = static_cast<int>(ps.moving.size());
      ps.moving.push_back(p.id);
      std::vector<std::uint8_t> row(n, 0);
      for (int b = 0; b < n; ++b) row[b] = (b == p.id || monitor.index().IsCompatible(p.id, b)) ? 1 : 0;
      ps.compatible_row.push_back(std::move(row));
    }
  return ps;
}

PeerKinematics::PeerKinematics(const Scene& scene) : scene_(&scene) {
  int off = 0;
  for (const RobotSpec& r : scene.robots) {
    x_.emplace_back(r.links.size(), Pose::Identity());
    offset_.push_back(off);
    off += static_cast<int>(r.joints.size());
  }
}

void PeerKinematics::Update(std::span<const double> q) {
  for (std::size_t r = 0; r < x_.size(); ++r) {
    const RobotSpec& spec = scene_->robots[r];
    Forward(spec, q.subspan(static_cast<std::size_t>(offset_[r]), spec.joints.size()), x_[r]);
  }
}

}  // namespace octoguard::bench
