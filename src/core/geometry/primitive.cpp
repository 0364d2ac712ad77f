// Primitive creation, validation, inflation and bounds.
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "octoguard/core/geometry.h"

namespace octoguard {
namespace {

// Coordinates and lengths beyond this are rejected: a workspace is metres
// across, and the bound keeps every squared norm far from overflow.
constexpr double kMaxMagnitude_m = 1e6;

bool Finite(const Vec3& v) {
  return v.allFinite() && v.cwiseAbs().maxCoeff() <= kMaxMagnitude_m;
}

std::string Str(const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.17g, %.17g, %.17g)", v.x(), v.y(), v.z());
  return buf;
}

std::string Str(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

Result<double> CheckRadius(double r) {
  if (!std::isfinite(r) || r > kMaxMagnitude_m)
    return Error{"radius must be finite and at most 1e6 m, got " + Str(r)};
  if (r < 0) return Error{"radius must be >= 0 m, got " + Str(r)};
  return r;
}

}  // namespace

bool IsRotation(const Mat3& R) noexcept {
  if (!R.allFinite()) return false;
  const double off = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  return off <= 1e-9 && R.determinant() > 0.0;
}

const char* ToString(CoreKind kind) noexcept {
  switch (kind) {
    case CoreKind::kPoint: return "sphere";
    case CoreKind::kSegment: return "capsule";
    case CoreKind::kBox: return "box";
  }
  return "?";
}

Result<Primitive> Primitive::Sphere(const Vec3& p_W_centre, double radius_m) {
  if (!Finite(p_W_centre)) return Error{"sphere centre must be finite and within 1e6 m, got " + Str(p_W_centre)};
  auto r = CheckRadius(radius_m);
  if (!r) return Error{"sphere " + r.error().message};
  Primitive p;
  p.kind = CoreKind::kPoint;
  p.a = p.b = p_W_centre;
  p.radius = radius_m;
  return p;
}

Result<Primitive> Primitive::Capsule(const Vec3& p_W_a, const Vec3& p_W_b, double radius_m) {
  if (!Finite(p_W_a) || !Finite(p_W_b))
    return Error{"capsule end points must be finite and within 1e6 m, got " + Str(p_W_a) + " and " + Str(p_W_b)};
  auto r = CheckRadius(radius_m);
  if (!r) return Error{"capsule " + r.error().message};
  Primitive p;
  p.kind = CoreKind::kSegment;
  p.a = p_W_a;
  p.b = p_W_b;
  p.radius = radius_m;
  return p;
}

Result<Primitive> Primitive::Box(const Vec3& p_W_centre, const Mat3& R_WB,
                                 const Vec3& half_extents_m, double radius_m) {
  if (!Finite(p_W_centre)) return Error{"box centre must be finite and within 1e6 m, got " + Str(p_W_centre)};
  if (!Finite(half_extents_m) || (half_extents_m.array() < 0).any())
    return Error{"box half-extents must be finite, >= 0 and at most 1e6 m, got " + Str(half_extents_m)};
  if (!IsRotation(R_WB))
    return Error{"box orientation must be a rotation matrix (orthonormal to 1e-9, det +1)"};
  auto r = CheckRadius(radius_m);
  if (!r) return Error{"box " + r.error().message};
  Primitive p;
  p.kind = CoreKind::kBox;
  p.a = p.b = p_W_centre;
  p.R = R_WB;
  p.half = half_extents_m;
  p.radius = radius_m;
  return p;
}

Primitive Primitive::Inflated(double buffer_m) const noexcept {
  Primitive p = *this;
  if (buffer_m > 0) {
    p.radius = std::nextafter(radius + buffer_m, std::numeric_limits<double>::infinity());
  }
  return p;
}

bool Primitive::IsWellFormed() const noexcept {
  if (!a.allFinite() || !b.allFinite() || !std::isfinite(radius) || radius < 0) return false;
  switch (kind) {
    case CoreKind::kPoint: return a == b;
    case CoreKind::kSegment: return true;
    case CoreKind::kBox:
      return a == b && half.allFinite() && (half.array() >= 0).all() && IsRotation(R);
  }
  return false;
}

Aabb BoundsOf(const Primitive& p) noexcept {
  // Exact bounds are lo = min - ext - r, hi = max + ext + r. Each coordinate
  // is a sum of at most 5 non-negative magnitudes, so its rounding error is
  // below gamma_5 * (|min| + ext + r); pad by 8u times that (proofs/
  // distance-bounds.md, section "Bounds").
  Vec3 lo = p.a.cwiseMin(p.b);
  Vec3 hi = p.a.cwiseMax(p.b);
  Vec3 ext = Vec3::Constant(p.radius);
  if (p.kind == CoreKind::kBox) ext += p.R.cwiseAbs() * p.half;
  const Vec3 pad = 8.0 * kUnitRoundoff *
                   (lo.cwiseAbs().cwiseMax(hi.cwiseAbs()) + ext);
  Aabb box;
  box.lo = lo - ext - pad;
  box.hi = hi + ext + pad;
  return box;
}

bool AabbInsideCell(const Aabb& box, const Cell& cell) noexcept {
  return (box.lo.array() >= cell.lo.array()).all() &&
         (box.hi.array() <= cell.hi().array()).all();
}

Primitive CellAsBox(const Cell& cell) noexcept {
  Primitive p;
  p.kind = CoreKind::kBox;
  p.half = Vec3::Constant(0.5 * cell.edge);  // exact: halving a dyadic
  p.a = p.b = cell.lo + p.half;               // exact for a dyadic cell
  p.R = Mat3::Identity();
  p.radius = 0.0;
  return p;
}

}  // namespace octoguard
