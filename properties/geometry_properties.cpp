// Metamorphic and differential properties of the geometry (contracts G1-G7 in
// include/octoguard/core/geometry.h). Each generator checks its own hit rate.
#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <atomic>
#include <string>
#include <cmath>
#include <vector>

#include "generators.h"
#include "support/reference_geometry.h"
#include "octoguard/core/geometry.h"

using namespace octoguard;

namespace {

using reference::PointToCore;
using reference::SampleCore;
using Reference = reference::Sampled;
Reference SampledDistance(const Primitive& a, const Primitive& b) { return reference::SampledDistance(a, b); }
inline double RefPointToCore(const Vec3& x, const Primitive& p) { return PointToCore(x, p); }

constexpr double kTiny = 1e-12;  // rounding slack of the reference itself

// Hit-rate bookkeeping: the share of "close" cases must stay in [lo, hi].
struct HitRate {
  std::atomic<int> hits{0}, total{0};
  void Count(bool hit) {
    total++;
    if (hit) hits++;
  }
  double Ratio() const { return total ? double(hits) / total : 0.0; }
};

Mat3 RandomRotationFrom(const Vec3& v) {
  const double n = v.norm();
  if (n == 0) return Mat3::Identity();
  return Eigen::AngleAxisd(n, v / n).toRotationMatrix();
}

Primitive Moved(const Primitive& p, const Mat3& Q, const Vec3& t) {
  Primitive m = p;
  m.a = Q * p.a + t;
  m.b = Q * p.b + t;
  if (p.kind == CoreKind::kBox) {
    m.R = Q * p.R;
    m.b = m.a;
  }
  return m;
}

// The implementation under test: the core, or a mutant for a negative control.
struct Impl {
  DistanceResult (*dist)(const Primitive&, const Primitive&);
  bool (*within)(const Primitive&, const Primitive&, double);
  bool (*cell)(const Primitive&, const Cell&);
};

DistanceResult CoreDist(const Primitive& a, const Primitive& b) { return CoreDistance(a, b); }
bool CoreWithin(const Primitive& a, const Primitive& b, double t) { return MayBeWithin(a, b, t); }
bool CoreCell(const Primitive& p, const Cell& c) { return MayIntersectCell(p, c); }
const Impl kCore{CoreDist, CoreWithin, CoreCell};

// --- Mutants (bugs injected on purpose; each must be caught) ---------------
// M1: asymmetric rounding depending on the argument order.
DistanceResult AsymmetricDist(const Primitive& a, const Primitive& b) {
  DistanceResult r = CoreDistance(a, b);
  if (a.kind < b.kind) r.distance = std::nextafter(r.distance, 1e9);
  return r;
}
// M2: capsule-box through end points only (misses a box under the middle of a
// capsule, the FCL #568 kind of miss), reported as certain.
DistanceResult EndpointsOnlyDist(const Primitive& a, const Primitive& b) {
  DistanceResult r = CoreDistance(a, b);
  if (a.kind == CoreKind::kSegment && b.kind == CoreKind::kBox) {
    Primitive pa = a, pb = a;
    pa.kind = pb.kind = CoreKind::kPoint;
    pb.a = a.b;
    pa.b = a.a;
    const DistanceResult ra = CoreDistance(pa, b), rb = CoreDistance(pb, b);
    r = ra.distance <= rb.distance ? ra : rb;
    r.lower = r.upper = r.distance;
  }
  return r;
}
// M3: boxes treated as axis-aligned (rotation ignored).
DistanceResult NoRotationDist(const Primitive& a, const Primitive& b) {
  Primitive na = a, nb = b;
  na.R = nb.R = Mat3::Identity();
  return CoreDistance(na, nb);
}
// M4: the predicate forgets the second radius.
bool ForgetRadiusWithin(const Primitive& a, const Primitive& b, double t) {
  return CoreDistance(a, b).lower - a.radius <= t;
}
// M5: the cell test looks at the core only, not the swept radius.
bool CoreOnlyCell(const Primitive& p, const Cell& c) {
  Primitive q = p;
  q.radius = 0;
  return MayIntersectCell(q, c);
}

// --- Property bodies --------------------------------------------------------

void G1Symmetry(const Impl& impl) {
  const auto [a, b] = *gen::NearPair(0.35);
  const DistanceResult ab = impl.dist(a, b), ba = impl.dist(b, a);
  RC_TAG(std::string(ToString(a.kind)) + "-" + ToString(b.kind));
  RC_ASSERT(ab.distance == ba.distance);
  RC_ASSERT(ab.lower == ba.lower);
  RC_ASSERT(ab.upper == ba.upper);
  RC_ASSERT(ab.p_WA == ba.p_WB);
  RC_ASSERT(impl.within(a, b, 0.1) == impl.within(b, a, 0.1));
}

void G2Differential(const Impl& impl, HitRate* rate) {
  const auto [a, b] = *gen::NearPair(0.35);
  const DistanceResult r = impl.dist(a, b);
  const Reference ref = SampledDistance(a, b);
  const bool overlap = r.distance <= a.radius + b.radius;
  if (rate) rate->Count(overlap);
  RC_CLASSIFY(overlap, "overlapping primitives");
  RC_TAG(std::string(ToString(a.kind)) + "-" + ToString(b.kind));
  RC_ASSERT(0.0 <= r.lower);
  RC_ASSERT(r.lower <= r.distance);
  RC_ASSERT(r.distance <= r.upper);
  // Sound: the certified lower bound never exceeds a realized distance.
  RC_ASSERT(r.lower <= ref.d + kTiny);
  // Accurate: the estimate is no worse than the samples, and not below the
  // exact distance (which is >= ref.d - cover).
  RC_ASSERT(r.distance <= ref.d + kTiny);
  RC_ASSERT(r.upper >= ref.d - ref.cover - kTiny);
  // Tight: the certified band is tiny.
  RC_ASSERT(r.upper - r.lower <= 1e-9);
}

// Both cores contain x: a sphere at x, a segment through x, a box around x.
Primitive Through(const Vec3& x, int kind) {
  const Vec3 d = *gen::Point(0.5);
  const double t = *gen::Dyadic(0, 1);
  if (kind == 0) return Primitive::Sphere(x, 0).value();
  if (kind == 1) return Primitive::Capsule(x - t * d, x + (1 - t) * d, 0).value();
  const Vec3 h = (*gen::Point(0.5)).cwiseAbs();
  const Vec3 off = (*gen::Point(1.0)).cwiseProduct(h);  // |off_j| <= h_j
  const Mat3 R = *gen::Rotation();
  return Primitive::Box(x - R * off, R, h, 0).value();
}

void G3ZeroIfOverlapping(const Impl& impl) {
  const Vec3 x = *gen::Point(1.0);
  const Primitive a = Through(x, *gen::Uniform(0, 3));
  const Primitive b = Through(x, *gen::Uniform(0, 3));
  const DistanceResult r = impl.dist(a, b);
  RC_TAG(std::string(ToString(a.kind)) + "-" + ToString(b.kind));
  RC_ASSERT(r.distance <= 1e-12);
  RC_ASSERT(r.lower == 0.0);
  RC_ASSERT(RefPointToCore(r.p_WA, a) <= 1e-12);
  RC_ASSERT(RefPointToCore(r.p_WB, b) <= 1e-12);
}

void G3PositiveIfApart(const Impl& impl) {
  const auto [a, b] = *gen::NearPair(0.5);
  const Reference ref = SampledDistance(a, b);
  RC_PRE(ref.d - ref.cover > 1e-6);
  RC_TAG(std::string(ToString(a.kind)) + "-" + ToString(b.kind));
  RC_ASSERT(impl.dist(a, b).lower > 0.0);
}

void G4RigidMotion(const Impl& impl) {
  const auto [a, b] = *gen::NearPair(0.35);
  const Mat3 Q = RandomRotationFrom(*gen::Point(3.0));
  const Vec3 t = *gen::Point(4.0);
  const DistanceResult r0 = impl.dist(a, b);
  const DistanceResult r1 = impl.dist(Moved(a, Q, t), Moved(b, Q, t));
  RC_TAG(std::string(ToString(a.kind)) + "-" + ToString(b.kind));
  RC_ASSERT(std::abs(r0.distance - r1.distance) <= 1e-9);
  RC_ASSERT(r1.lower <= r0.upper + 1e-9);
  RC_ASSERT(r0.lower <= r1.upper + 1e-9);
}

void G5CapsuleIsSphere(const Impl& impl) {
  const Vec3 c = *gen::Point(1.0);
  const double r = *gen::Dyadic(0, 0.25);
  const Primitive other = *gen::AnyPrimitive();
  const Primitive cap = Primitive::Capsule(c, c, r).value();
  const Primitive sph = Primitive::Sphere(c, r).value();
  RC_TAG(std::string("against ") + ToString(other.kind));
  RC_ASSERT(std::abs(impl.dist(cap, other).distance - impl.dist(sph, other).distance) <= 1e-12);
  RC_ASSERT(impl.within(cap, other, 0.05) == impl.within(sph, other, 0.05));
}

void G5BoxIsSegment(const Impl& impl) {
  const Vec3 c = *gen::Point(1.0);
  const Mat3 R = *gen::Rotation();
  const double hx = *gen::Dyadic(0, 0.5);
  const Primitive other = *gen::AnyPrimitive();
  const Primitive box = Primitive::Box(c, R, Vec3(hx, 0, 0), 0).value();
  const Primitive seg = Primitive::Capsule(c - hx * R.col(0), c + hx * R.col(0), 0).value();
  RC_TAG(std::string("against ") + ToString(other.kind));
  RC_CLASSIFY(hx == 0.0, "zero length");
  RC_ASSERT(std::abs(impl.dist(box, other).distance - impl.dist(seg, other).distance) <= 1e-12);
}

void G5BoxIsRectangle(const Impl& impl) {
  // Distance from a point to the rectangle |x| <= hx, |y| <= hy in z = 0 of the
  // box frame is sqrt(z^2 + dx^2 + dy^2), computed independently here.
  const Vec3 c = *gen::Point(1.0);
  const Mat3 R = *gen::Rotation();
  const double hx = *gen::Dyadic(0, 0.5), hy = *gen::Dyadic(0, 0.5);
  const Vec3 p = *gen::Point(2.0);
  const Primitive box = Primitive::Box(c, R, Vec3(hx, hy, 0), 0).value();
  const Vec3 l = R.transpose() * (p - c);
  const double dx = std::max(0.0, std::abs(l.x()) - hx), dy = std::max(0.0, std::abs(l.y()) - hy);
  const double expected = std::sqrt(l.z() * l.z() + dx * dx + dy * dy);
  RC_CLASSIFY(dx == 0.0 && dy == 0.0, "above the rectangle");
  RC_ASSERT(std::abs(impl.dist(box, Primitive::Sphere(p, 0).value()).distance - expected) <= 1e-12);
}

void G6Conservative(const Impl& impl, HitRate* rate) {
  const auto [a, b] = *gen::NearPair(0.65);
  const double threshold = *gen::Dyadic(0, 0.5);
  const bool close = impl.within(a, b, threshold);
  const Reference ref = SampledDistance(a, b);
  const DistanceResult r = CoreDistance(a, b);
  if (rate) rate->Count(close);
  RC_CLASSIFY(close, "close");
  // ref.d is realized by two core points: the primitives are within that.
  if (ref.d - a.radius - b.radius <= threshold - kTiny) RC_ASSERT(close);
  // The estimate is realized too (up to rounding).
  if (r.distance - a.radius - b.radius <= threshold - kTiny) RC_ASSERT(close);
  // Exactly at the threshold counts as close.
  RC_ASSERT(impl.within(a, b, std::max(0.0, r.upper - a.radius - b.radius)));
  // 'close' only within the band: exact >= lower.
  if (close) RC_ASSERT(r.lower - a.radius - b.radius <= threshold * (1 + 1e-15) + 1e-15);
}

void G7Cell(const Impl& impl, HitRate* rate) {
  const Primitive p = *gen::AnyPrimitive(1.0, 0.5);
  const Cell cell = *gen::CellNear(p.a);
  const bool meets = impl.cell(p, cell);
  if (rate) rate->Count(meets);
  RC_CLASSIFY(meets, "meets");
  const Reference ref = SampledDistance(p, CellAsBox(cell));
  if (ref.d <= p.radius - kTiny) RC_ASSERT(meets);
  if (!meets) RC_ASSERT(ref.d + kTiny >= p.radius - 1e-9 || ref.d - ref.cover > p.radius);
  const Aabb box = BoundsOf(p);
  if (AabbInsideCell(box, cell)) {
    RC_ASSERT(meets);
    // Every sample of the core, pushed out by the radius along each axis, is inside.
    for (const Vec3& x : SampleCore(p).pts) {
      for (int i = 0; i < 3; ++i) {
        RC_ASSERT(x[i] - p.radius >= cell.lo[i]);
        RC_ASSERT(x[i] + p.radius <= cell.hi()[i]);
      }
    }
  }
}

void CheckRate(const HitRate& rate, const char* what) {
  INFO(what << " share " << rate.Ratio() << " of " << rate.total);
  CHECK(rate.Ratio() >= 0.3);
  CHECK(rate.Ratio() <= 0.7);
}

}  // namespace

TEST_CASE("G1 symmetry", "[property][geometry]") {
  rc::prop("G1: CoreDistance(a, b) and CoreDistance(b, a) agree exactly", [] { G1Symmetry(kCore); });
}

TEST_CASE("G2 G3 differential against dense sampling", "[property][geometry]") {
  static HitRate rate;
  rc::prop("G2/G3: lower <= sampled distance; upper and estimate within the sampling cover",
           [] { G2Differential(kCore, &rate); });
  CheckRate(rate, "overlap");
}

TEST_CASE("G3 zero iff overlapping", "[property][geometry]") {
  rc::prop("G3: two cores built to share a point have distance 0; witnesses on both cores",
           [] { G3ZeroIfOverlapping(kCore); });
  rc::prop("G3: cores the reference proves apart have positive certified distance",
           [] { G3PositiveIfApart(kCore); });
}

TEST_CASE("G4 rigid motion invariance", "[property][geometry]") {
  rc::prop("G4: moving both primitives rigidly keeps the distance (within 1e-9 m)", [] { G4RigidMotion(kCore); });
}

TEST_CASE("G5 degenerate shapes", "[property][geometry]") {
  rc::prop("G5: a zero-length capsule is a sphere", [] { G5CapsuleIsSphere(kCore); });
  rc::prop("G5: a box with two zero half-extents is its segment", [] { G5BoxIsSegment(kCore); });
  rc::prop("G5: a box with one zero half-extent is its rectangle", [] { G5BoxIsRectangle(kCore); });
}

TEST_CASE("G6 conservative predicate", "[property][geometry]") {
  static HitRate rate;
  rc::prop("G6: never 'apart' when a realized pair is within the threshold; 'close' only within the band",
           [] { G6Conservative(kCore, &rate); });
  CheckRate(rate, "close");
}

TEST_CASE("G7 cell tests", "[property][geometry]") {
  static HitRate rate;
  rc::prop("G7: a primitive that meets the cell is never reported outside; 'inside' means inside",
           [] { G7Cell(kCore, &rate); });
  CheckRate(rate, "meets");
}

// --- Negative controls: each property, run against an injected bug, must find
// a counterexample (rc::check shrinks it and prints it) and so return false.

TEST_CASE("negative controls: every geometry property can fail", "[property][geometry][negative]") {
  const Impl asym{AsymmetricDist, CoreWithin, CoreCell};
  const Impl endpoints{EndpointsOnlyDist, CoreWithin, CoreCell};
  const Impl norot{NoRotationDist, CoreWithin, CoreCell};
  const Impl forget{CoreDist, ForgetRadiusWithin, CoreCell};
  const Impl coreonly{CoreDist, CoreWithin, CoreOnlyCell};
  CHECK_FALSE(rc::check("negative G1 (asymmetric rounding)", [&] { G1Symmetry(asym); }));
  CHECK_FALSE(rc::check("negative G2 (capsule-box by end points)", [&] { G2Differential(endpoints, nullptr); }));
  CHECK_FALSE(rc::check("negative G3 (rotation ignored)", [&] { G3ZeroIfOverlapping(norot); }));
  CHECK_FALSE(rc::check("negative G3 apart (rotation ignored)", [&] { G3PositiveIfApart(norot); }));
  CHECK_FALSE(rc::check("negative G4 (rotation ignored)", [&] { G4RigidMotion(norot); }));
  CHECK_FALSE(rc::check("negative G5 segment (rotation ignored)", [&] { G5BoxIsSegment(norot); }));
  CHECK_FALSE(rc::check("negative G5 rectangle (rotation ignored)", [&] { G5BoxIsRectangle(norot); }));
  CHECK_FALSE(rc::check("negative G6 (second radius forgotten)", [&] { G6Conservative(forget, nullptr); }));
  CHECK_FALSE(rc::check("negative G7 (radius ignored in the cell test)", [&] { G7Cell(coreonly, nullptr); }));
}
