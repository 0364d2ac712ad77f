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
