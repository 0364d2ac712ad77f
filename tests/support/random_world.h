// Seeded random worlds and motion sequences for the index tests: moving
// primitives that drift and turn by a bounded displacement per step, among
// static ones. Coordinates are kept inside the workspace cube.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "octoguard/core/geometry.h"
#include "octoguard/core/index.h"

namespace octoguard::testing {

struct WorldSpec {
  int moving = 6;
  int statics = 10;
  double extent_m = 3.0;     ///< objects within [-extent, extent]^3
  double size_m = 0.6;       ///< largest dimension scale
};

inline double U(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
/// A dyadic value on a 1/256 m grid: core and oracle then see the same numbers.
inline double D(std::mt19937_64& rng, double lo, double hi) { return std::round(U(rng, lo, hi) * 256.0) / 256.0; }

inline Mat3 RandomRotation(std::mt19937_64& rng) {
  Eigen::Quaterniond q(U(rng, -1, 1), U(rng, -1, 1), U(rng, -1, 1), U(rng, -1, 1));
  if (q.norm() < 1e-3) return Mat3::Identity();
  return q.normalized().toRotationMatrix();
}

inline Primitive RandomPrimitive(std::mt19937_64& rng, const WorldSpec& w, int kind = -1) {
  if (kind < 0) kind = static_cast<int>(rng() % 3);
  const Vec3 c(D(rng, -w.extent_m, w.extent_m), D(rng, -w.extent_m, w.extent_m), D(rng, -w.extent_m, w.extent_m));
  const double r = (rng() % 4 == 0) ? 0.0 : D(rng, 0, w.size_m * 0.25);
  if (kind == 0) return Primitive::Sphere(c, std::max(r, 1.0 / 256)).value();
  if (kind == 1) {
    const Vec3 d(D(rng, -w.size_m, w.size_m), D(rng, -w.size_m, w.size_m), D(rng, -w.size_m, w.size_m));
    return Primitive::Capsule(c - 0.5 * d, c + 0.5 * d, r).value();
  }
  const Vec3 h(D(rng, 0, w.size_m * 0.5), D(rng, 0, w.size_m * 0.5), D(rng, 0, w.size_m * 0.5));
  const Mat3 R = (rng() % 2) ? Mat3::Identity().eval() : RandomRotation(rng);
  return Primitive::Box(c, R, h, (rng() % 3 == 0) ? r : 0.0).value();
}

/// Moves p rigidly: a turn about its centre and a drift, scaled so that no
/// core point moves farther than max_step_m.
inline Primitive Step(std::mt19937_64& rng, const Primitive& p, double max_step_m, double extent_m) {
  const Vec3 centre = 0.5 * (p.a + p.b);
  Vec3 axis(U(rng, -1, 1), U(rng, -1, 1), U(rng, -1, 1));
  if (axis.norm() < 1e-6) axis = Vec3::UnitZ();
  double reach = 0;  // farthest core point from the centre
  if (p.kind == CoreKind::kSegment) reach = 0.5 * (p.b - p.a).norm();
  if (p.kind == CoreKind::kBox) reach = p.half.norm();
  const double share = U(rng, 0, 1);  // split the budget between turn and drift
  const double angle = reach > 0 ? share * max_step_m / reach * 0.999 : 0.0;
  const Mat3 Q = Eigen::AngleAxisd(std::min(angle, 0.5), axis.normalized()).toRotationMatrix();
  Vec3 drift(U(rng, -1, 1), U(rng, -1, 1), U(rng, -1, 1));
  if (drift.norm() > 0) drift *= (1 - share) * max_step_m * 0.999 / drift.norm();
  // Keep the centre within extent_m: near the edge, drift towards the origin
  // (every coordinate shrinks), so a centre that starts inside stays inside.
  if (centre.cwiseAbs().maxCoeff() > extent_m - max_step_m && centre.norm() > 0)
    drift = -centre.normalized() * (1 - share) * max_step_m * 0.999;
  Primitive q = p;
  q.a = centre + Q * (p.a - centre) + drift;
  q.b = centre + Q * (p.b - centre) + drift;
  if (p.kind == CoreKind::kBox) {
    q.R = Q * p.R;
    q.b = q.a;
  }
  return q;
}

}  // namespace octoguard::testing
