#include "scenes.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

namespace octoguard::bench {

namespace {

// Where the copies of the paper's pair of arms stand (the pair's own origin
// is between its two bases). Chosen so every arm stays inside the 8 m root
// cube: reach 1.90 m + buffer.
const Vec3 kPairOffset[4] = {{-1.9, -1.3, 0}, {-1.9, 1.3, 0}, {1.9, -1.3, 0}, {1.9, 1.3, 0}};
constexpr double kReach = 1.95;  // the paper's arms: 1.90 m reach, plus the buffer, rounded up
constexpr double kHalfSpace = 3.9;  // statics stay this far inside the 8 m root cube

struct Rng {
  std::mt19937_64 g;
  explicit Rng(std::uint32_t seed) : g(seed) {}
  double U(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(g); }
  Vec3 UnitVector() {
    for (;;) {
      const Vec3 v(U(-1, 1), U(-1, 1), U(-1, 1));
      const double n = v.norm();
      if (n > 1e-3 && n <= 1) return v / n;
    }
  }
};

// A small static sphere or box (half of each), 2-6 cm, at p.
SceneObject SmallStatic(Rng& rng, const Vec3& p, int k) {
  SceneObject o;
  o.name = "static" + std::to_string(k);
  if (rng.U(0, 1) < 0.5) {
    o.shape_O = Primitive::Sphere(Vec3::Zero(), rng.U(0.02, 0.06)).value();
  } else {
    const Eigen::Quaterniond qr(Eigen::Vector4d(rng.U(-1, 1), rng.U(-1, 1), rng.U(-1, 1), rng.U(-1, 1)).normalized());
    o.shape_O = Primitive::Box(Vec3::Zero(), qr.toRotationMatrix(), Vec3(rng.U(0.02, 0.06), rng.U(0.02, 0.06), rng.U(0.02, 0.06)))
                    .value();
  }
  o.X_WO = Pose::Identity();
  o.X_WO.translation() = p;
  return o;
}

bool InsideWorkspace(const Vec3& p) { return (p.array().abs() <= kHalfSpace).all(); }

}  // namespace

Motion FromTrace(const Trace& t) { return Motion{t.joints, t.time_s}; }

const char* ToString(Placement p) { return p == Placement::kSpread ? "spread" : "packed"; }

std::string CrowdedLayout() {
  return "pairs of arms at (x, y) = (-1.9, -1.3), (-1.9, 1.3), (1.9, -1.3), (1.9, 1.3) m, each the paper's two arms "
         "0.75 m either side of its centre";
}

Scene CrowdedScene(const Scene& paper, int pairs, int statics, Placement placement, std::uint32_t seed) {
  Scene s = paper;
  s.source = "crowded cell";
  s.robots.clear();
  s.objects.clear();
  s.attachments.clear();
  s.compatible.clear();
  std::vector<Vec3> bases;
  for (int k = 0; k < pairs; ++k)
    for (const RobotSpec& arm : paper.robots) {
      RobotSpec r = arm;
      r.name = arm.name + std::to_string(k);
      r.X_WB.translation() += kPairOffset[k];
      for (auto& l : r.links)
        for (auto& p : l.primitives) p.name = r.name + p.name.substr(p.name.find('/'));
      bases.push_back(r.X_WB.translation());
      s.robots.push_back(r);
    }
  // The paper's declared compatible pairs between links (link5 and link7 of
  // each arm), renamed for each copy; those naming a pedestal have no object here.
  for (int k = 0; k < pairs; ++k)
    for (const auto& [a, b] : paper.compatible) {
      const auto robot_of = [&](const std::string& n) {
        for (const RobotSpec& arm : paper.robots)
          if (n.rfind(arm.name + "/", 0) == 0) return arm.name;
        return std::string();
      };
      const std::string ra = robot_of(a), rb = robot_of(b);
      if (ra.empty() || rb.empty()) continue;
      s.compatible.emplace_back(ra + std::to_string(k) + a.substr(ra.size()), rb + std::to_string(k) + b.substr(rb.size()));
    }
  Rng rng(seed);
  for (int k = 0; k < statics;) {
    Vec3 p;
    if (placement == Placement::kSpread) {
      p = Vec3(rng.U(-kHalfSpace, kHalfSpace), rng.U(-kHalfSpace, kHalfSpace), rng.U(-kHalfSpace, kHalfSpace));
      bool far = true;
      for (const Vec3& b : bases) far = far && (p - b).norm() > kReach + 0.15 + 0.11;
      if (!far) continue;
    } else {
      const Vec3& b = bases[static_cast<std::size_t>(rng.U(0, static_cast<double>(bases.size()))) % bases.size()];
      Vec3 d = rng.UnitVector();
      d.z() = std::abs(d.z()) - 0.2;
      p = b + rng.U(0.4, kReach) * d.normalized();
      if (!InsideWorkspace(p)) continue;
    }
    s.objects.push_back(SmallStatic(rng, p, k));
    ++k;
  }
  return s;
}

Motion CrowdedMotion(const std::vector<Trace>& paper_tasks, int pairs, int cycles) {
  Motion m;
  const Trace& t0 = paper_tasks.front();
  for (int row = 0; row < cycles; ++row) {
    std::vector<double> q;
    for (int k = 0; k < pairs; ++k) {
      const Trace& t = paper_tasks[static_cast<std::size_t>(k) % paper_tasks.size()];
      const auto& src = t.joints[std::min(static_cast<std::size_t>(row + 97 * k), t.rows() - 1)];
      q.insert(q.end(), src.begin(), src.end());
    }
    m.q.push_back(std::move(q));
    m.time_s.push_back(static_cast<double>(row) * (t0.time_s[1] - t0.time_s[0]));
  }
  return m;
}

Motion Dithered(const Motion& m, double amp) {
  Motion d = m;
  for (std::size_t row = 0; row < d.q.size(); ++row)
    for (double& v : d.q[row]) v += row % 2 ? amp : -amp;
  return d;
}

Motion AllJointsMoving(const Scene& scene, int cycles, double amplitude_rad, double speed_fraction, double phase) {
  Motion m;
  const double dt = scene.timing.cycle_s;
  struct J {
    double amp, omega, phase;
  };
  std::vector<J> js;
  for (std::size_t r = 0; r < scene.robots.size(); ++r) {
    const RobotSpec& rb = scene.robots[r];
    const std::vector<double> reach = JointReach(rb);
    const double v = speed_fraction * (rb.max_speed_mps > 0 ? rb.max_speed_mps : DerivedSpeedBound(rb));
    const double n = static_cast<double>(rb.joints.size());
    for (std::size_t j = 0; j < rb.joints.size(); ++j) {
      const JointSpec& js_ = rb.joints[j];
      const double amp = std::min({amplitude_rad, std::abs(js_.lower), std::abs(js_.upper)});
      const double speed = v / (n * std::max(reach[j], 1e-3));  // |dq_j/dt| <= speed, sum_j speed R_j = v
      js.push_back({amp, amp > 0 ? speed / amp : 0.0, phase * static_cast<double>(r) + 0.7 * static_cast<double>(j)});
    }
  }
  for (int row = 0; row < cycles; ++row) {
    const double t = row * dt;
    std::vector<double> q;
    for (const J& j : js) q.push_back(j.amp * std::sin(j.omega * t + j.phase));
    m.q.push_back(std::move(q));
    m.time_s.push_back(t);
  }
  return m;
}

Scene NearArmsScene(const Scene& paper, int total, std::uint32_t seed) {
  Scene s = paper;
  s.source = "paper arms + primitives near them";
  s.objects.clear();
  for (const SceneObject& o : paper.objects)
    if (o.name == "table_front/top") s.objects.push_back(o);
  // Keep the declared compatible pairs whose primitives are still here.
  s.compatible.clear();
  for (const auto& pr : paper.compatible)
    if (pr.first.find("pedestal") == std::string::npos && pr.second.find("pedestal") == std::string::npos)
      s.compatible.push_back(pr);
  std::vector<Vec3> bases;
  int fixed = static_cast<int>(s.objects.size());
  for (const RobotSpec& r : s.robots) {
    bases.push_back(r.X_WB.translation());
    for (const auto& l : r.links) fixed += static_cast<int>(l.primitives.size());
  }
  Rng rng(seed);
  for (int k = 0; fixed + k < total;) {
    const Vec3& b = bases[static_cast<std::size_t>(k) % bases.size()];
    Vec3 d = rng.UnitVector();
    d.z() = std::abs(d.z());
    const Vec3 p = b + rng.U(0.4, 1.9) * d;
    s.objects.push_back(SmallStatic(rng, p, k));
    ++k;
  }
  return s;
}

}  // namespace octoguard::bench

namespace octoguard::bench {

Scene OverlapFamilyScene(std::uint32_t seed) {
  Rng rng(seed * 2654435761u + 17u);
  Scene s;
  s.source = "overlap family #" + std::to_string(seed);
  s.origin_m = Vec3::Constant(-4);
  s.edge_m = 8;
  const int ns[3] = {2, 4, 10};
  s.split_threshold = ns[seed % 3];
  s.timing.cycle_s = 0.001 * (1 + static_cast<int>(rng.U(0, 10)));  // 1-10 ms
  s.timing.latency_s = 0.005;
  s.timing.braking_s = 0.01;
  const int arms = 1 + static_cast<int>(rng.U(0, 4));
  std::vector<Vec3> bases;
  for (int a = 0; a < arms; ++a) {
    RobotSpec r;
    r.name = "arm" + std::to_string(a);
    const Vec3 base(rng.U(-1.5, 1.5), rng.U(-1.5, 1.5), 0.0);
    bases.push_back(base);
    r.X_WB = PoseFromXyzRpy(base, Vec3(0, 0, rng.U(-M_PI, M_PI)));
    const int links = 3 + static_cast<int>(rng.U(0, 5));  // 3-7
    std::vector<double> len;
    for (int l = 0; l < links; ++l) {
      LinkSpec link;
      link.name = "link" + std::to_string(l);
      const double L = rng.U(0.15, 0.4), rad = rng.U(0.03, 0.07);
      len.push_back(L);
      // A capsule from the link's origin along its z axis: consecutive links
      // overlap at every joint (the case that subdivided to the minimum edge).
      link.primitives.push_back({r.name + "/" + link.name, Primitive::Capsule(Vec3::Zero(), Vec3(0, 0, L), rad).value()});
      r.links.push_back(std::move(link));
    }
    for (int j = 0; j + 1 < links; ++j) {
      JointSpec js;
      js.name = "j" + std::to_string(j + 1);
      js.X_PJ = PoseFromXyzRpy(Vec3(0, 0, len[j]), Vec3::Zero());
      js.axis_J = j % 2 == 0 ? Vec3::UnitZ() : Vec3::UnitY();
      js.lower = -2.5;
      js.upper = 2.5;
      js.velocity = 1.5;
      r.joints.push_back(js);
    }
    s.robots.push_back(std::move(r));
  }
  // Statics: boxes, capsules and spheres near the arms; a third of them on
  // (overlapping) the one before (a box on a table, a stack of parts), some
  // touching an arm's base link (it stands on them).
  const int statics = 5 + static_cast<int>(rng.U(0, 26));  // 5-30
  Vec3 prev = bases[0] + Vec3(0.5, 0, 0.3);
  for (int k = 0; k < statics; ++k) {
    Vec3 p;
    const double pick = rng.U(0, 1);
    if (k > 0 && pick < 0.33) {
      p = prev + 0.08 * rng.UnitVector();  // overlaps the previous one
    } else if (pick < 0.45) {
      p = bases[k % bases.size()] + Vec3(rng.U(-0.08, 0.08), rng.U(-0.08, 0.08), rng.U(0.0, 0.1));  // at a base
    } else {
      const Vec3& b = bases[static_cast<std::size_t>(rng.U(0, static_cast<double>(bases.size()))) % bases.size()];
      Vec3 d = rng.UnitVector();
      d.z() = std::abs(d.z());
      p = b + rng.U(0.3, 1.2) * d;
    }
    p = p.cwiseMax(Vec3::Constant(-3.3)).cwiseMin(Vec3::Constant(3.3));
    prev = p;
    SceneObject o;
    o.name = "static" + std::to_string(k);
    const double kind = rng.U(0, 3);
    if (kind < 1) {
      o.shape_O = Primitive::Box(Vec3::Zero(), PoseFromXyzRpy(Vec3::Zero(), Vec3(0, 0, rng.U(-1, 1))).linear(),
                                 Vec3(rng.U(0.03, 0.3), rng.U(0.03, 0.3), rng.U(0.02, 0.1)))
                      .value();
    } else if (kind < 2) {
      o.shape_O = Primitive::Capsule(Vec3(-rng.U(0.05, 0.3), 0, 0), Vec3(rng.U(0.05, 0.3), 0, 0), rng.U(0.02, 0.06)).value();
    } else {
      o.shape_O = Primitive::Sphere(Vec3::Zero(), rng.U(0.03, 0.12)).value();
    }
    o.X_WO = Pose::Identity();
    o.X_WO.translation() = p;
    s.objects.push_back(std::move(o));
  }
  return s;
}

Scene ScalingScene(const Scene& paper, int arms) {
  Scene s = paper;
  s.source = "scaling cell, " + std::to_string(arms) + " arms";
  s.robots.clear();
  s.objects.clear();
  s.attachments.clear();
  s.compatible.clear();
  // A square grid of the paper's left arm, 1.6 m apart (beyond two reaches:
  // arms do not meet each other), in a 32 m root centred on the grid.
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(arms))));
  s.origin_m = Vec3::Constant(-16);
  s.edge_m = 32;
  const RobotSpec& arm = paper.robots.front();
  for (int k = 0; k < arms; ++k) {
    RobotSpec r = arm;
    r.name = "arm" + std::to_string(k);
    r.X_WB.translation() = Vec3(1.6 * (k % side - 0.5 * (side - 1)), 1.6 * (k / side - 0.5 * (side - 1)), 0.0);
    for (auto& l : r.links)
      for (auto& p : l.primitives) p.name = r.name + p.name.substr(p.name.find('/'));
    s.robots.push_back(std::move(r));
  }
  for (const auto& [a, b] : paper.compatible) {
    const std::string prefix = arm.name + "/";
    if (a.rfind(prefix, 0) != 0 || b.rfind(prefix, 0) != 0) continue;
    for (int k = 0; k < arms; ++k)
      s.compatible.emplace_back("arm" + std::to_string(k) + a.substr(arm.name.size()),
                                "arm" + std::to_string(k) + b.substr(arm.name.size()));
  }
  return s;
}

}  // namespace octoguard::bench
