// Hand-computed cases for every core pair, the predicates and the factories.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "octoguard/core/geometry.h"

using namespace octoguard;

namespace {

Primitive S(double x, double y, double z, double r = 0) {
  return Primitive::Sphere(Vec3(x, y, z), r).value();
}
Primitive C(const Vec3& a, const Vec3& b, double r = 0) { return Primitive::Capsule(a, b, r).value(); }
Primitive B(const Vec3& c, const Vec3& h, const Mat3& R = Mat3::Identity(), double r = 0) {
  return Primitive::Box(c, R, h, r).value();
}
Mat3 Rz(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }
Mat3 Rx(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
Mat3 Ry(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }

// Checks the interval and the estimate, in both argument orders.
void CheckDistance(const Primitive& a, const Primitive& b, double expected, double tol = 1e-12) {
  for (int order = 0; order < 2; ++order) {
    const DistanceResult r = order == 0 ? CoreDistance(a, b) : CoreDistance(b, a);
    INFO("order " << order << " distance " << r.distance << " lower " << r.lower << " upper " << r.upper);
    CHECK(r.distance == Approx(expected).margin(tol));
    CHECK(r.lower <= expected + 1e-15);
    CHECK(r.upper >= expected - 1e-15);
    CHECK(r.lower >= 0.0);
    CHECK(r.lower <= r.distance);
    CHECK(r.distance <= r.upper);
    // The witnesses realize the estimate.
    CHECK((r.p_WA - r.p_WB).norm() == Approx(r.distance).margin(1e-15));
  }
}

const Vec3 kUnit(1, 1, 1);

}  // namespace

TEST_CASE("point-point", "[geometry][distance]") {
  CheckDistance(S(0, 0, 0), S(3, 4, 0), 5.0);
  CheckDistance(S(1, 2, 3), S(1, 2, 3), 0.0);  // coincident
  CHECK(Distance(S(0, 0, 0, 1), S(3, 4, 0, 1.5)) == Approx(2.5));
}

TEST_CASE("point-segment", "[geometry][distance]") {
  const Primitive seg = C(Vec3(-1, 0, 0), Vec3(1, 0, 0));
  CheckDistance(S(0, 1, 0), seg, 1.0);           // interior
  CheckDistance(S(3, 0, 0), seg, 2.0);           // beyond an end
  CheckDistance(S(-2, 1, 0), seg, std::sqrt(2.0));
  CheckDistance(S(0.5, 0, 0), seg, 0.0);         // on it
  // Zero-length segment: a point.
  CheckDistance(S(0, 3, 4), C(Vec3(0, 0, 0), Vec3(0, 0, 0)), 5.0);
}

TEST_CASE("segment-segment", "[geometry][distance]") {
  SECTION("crossing at a right angle, one above the other") {
    CheckDistance(C(Vec3(-1, 0, 0), Vec3(1, 0, 0)), C(Vec3(0, -1, 1), Vec3(0, 1, 1)), 1.0);
  }
  SECTION("intersecting") {
    CheckDistance(C(Vec3(-1, 0, 0), Vec3(1, 0, 0)), C(Vec3(0, -1, 0), Vec3(0, 1, 0)), 0.0);
  }
  SECTION("parallel, overlapping in projection") {
    CheckDistance(C(Vec3(0, 0, 0), Vec3(2, 0, 0)), C(Vec3(1, 1, 0), Vec3(3, 1, 0)), 1.0);
  }
  SECTION("parallel, disjoint in projection") {
    CheckDistance(C(Vec3(0, 0, 0), Vec3(1, 0, 0)), C(Vec3(2, 1, 0), Vec3(3, 1, 0)), std::sqrt(2.0));
  }
  SECTION("collinear with a gap") {
    CheckDistance(C(Vec3(0, 0, 0), Vec3(1, 0, 0)), C(Vec3(2, 0, 0), Vec3(3, 0, 0)), 1.0);
  }
  SECTION("anti-parallel") {
    CheckDistance(C(Vec3(0, 0, 0), Vec3(2, 0, 0)), C(Vec3(3, 1, 0), Vec3(1, 1, 0)), 1.0);
  }
  SECTION("nearly parallel: 1e-9 rad, 1 m long, 0.25 m apart") {
    const double t = 1e-9;
    CheckDistance(C(Vec3(0, 0, 0), Vec3(1, 0, 0)),
                  C(Vec3(0, 0.25, 0), Vec3(std::cos(t), 0.25 + std::sin(t), 0)), 0.25, 1e-12);
  }
  SECTION("skew, the lines' closest points beyond an end of A (s = 2, then s = -1)") {
    CheckDistance(C(Vec3(0, 0, 0), Vec3(1, 0, 0)), C(Vec3(2, -1, 1), Vec3(2, 1, 1)), std::sqrt(2.0));
    CheckDistance(C(Vec3(0, 0, 0), Vec3(1, 0, 0)), C(Vec3(-1, -1, 1), Vec3(-1, 1, 1)), std::sqrt(2.0));
  }
  SECTION("skew, the lines' closest points beyond an end of B") {
    CheckDistance(C(Vec3(0, 0, 0), Vec3(1, 0, 0)), C(Vec3(0.5, 2, 1), Vec3(0.5, 3, 1)), std::sqrt(5.0));
  }
  SECTION("end touching interior") {
    CheckDistance(C(Vec3(0, 0, 0), Vec3(2, 0, 0)), C(Vec3(1, 0, 0), Vec3(1, 5, 0)), 0.0);
  }
  SECTION("capsule radii") {
    CHECK(Distance(C(Vec3(-1, 0, 0), Vec3(1, 0, 0), 0.25), C(Vec3(0, -1, 1), Vec3(0, 1, 1), 0.5)) ==
          Approx(0.25));
  }
}

TEST_CASE("point-box", "[geometry][distance]") {
  const Primitive box = B(Vec3(0, 0, 0), kUnit);
  CheckDistance(S(3, 0, 0), box, 2.0);                  // face region
  CheckDistance(S(2, 2, 0), box, std::sqrt(2.0));       // edge region
  CheckDistance(S(2, 2, 2), box, std::sqrt(3.0));       // vertex region
  CheckDistance(S(0.5, -0.25, 0.9), box, 0.0);          // inside
  CheckDistance(S(1, 0, 0), box, 0.0);                  // on a face
  // Rotated 45 degrees about z: the vertex (sqrt 2, 0) faces +x.
  CheckDistance(S(3, 0, 0), B(Vec3(0, 0, 0), kUnit, Rz(M_PI / 4)), 3.0 - std::sqrt(2.0));
  // Zero half-extents: a point.
  CheckDistance(S(0, 3, 4), B(Vec3(0, 0, 0), Vec3::Zero()), 5.0);
  // Zero z half-extent: a rectangle.
  CheckDistance(S(0.5, 0.5, 2), B(Vec3(0, 0, 0), Vec3(1, 1, 0)), 2.0);
}

TEST_CASE("segment-box", "[geometry][distance]") {
  const Primitive box = B(Vec3(0, 0, 0), kUnit);
  SECTION("a segment ending exactly on a face") {
    CheckDistance(C(Vec3(1, 0, 0), Vec3(3, 0, 0)), box, 0.0);
  }
  SECTION("parallel to a face, above it") {
    CheckDistance(C(Vec3(-5, 0, 2), Vec3(5, 0, 2)), box, 1.0);
  }
  SECTION("parallel to a face and lying in its plane, outside it") {
    CheckDistance(C(Vec3(-5, 3, 1), Vec3(5, 3, 1)), box, 2.0);
  }
  SECTION("passing through") {
    CheckDistance(C(Vec3(-5, 0, 0), Vec3(5, 0, 0)), box, 0.0);
  }
  SECTION("diagonal past a vertical edge") {
    // Line x + y = 3 in z = 0; the edge (1, 1, z) is 1/sqrt(2) away.
    CheckDistance(C(Vec3(3, 0, 0), Vec3(0, 3, 0)), box, 1.0 / std::sqrt(2.0));
  }
  SECTION("skew past an edge, above the box") {
    // Segment along y at x = 2, z = 2: the closest box point is the edge (1, y, 1).
    CheckDistance(C(Vec3(2, -5, 2), Vec3(2, 5, 2)), box, std::sqrt(2.0));
  }
  SECTION("entirely inside") {
    CheckDistance(C(Vec3(-0.5, 0, 0), Vec3(0.5, 0.2, 0)), box, 0.0);
  }
  SECTION("zero-length segment is a point") {
    CheckDistance(C(Vec3(3, 0, 0), Vec3(3, 0, 0)), box, 2.0);
  }
  SECTION("FCL #568: a 10 mm capsule-box penetration is seen") {
    const Primitive b = B(Vec3(0, 0, 0), Vec3(0.5, 0.5, 0.5));
    const Primitive cap = C(Vec3(-1, 0, 0.51), Vec3(1, 0, 0.51), 0.02);
    CheckDistance(cap, b, 0.01);
    CHECK(Distance(cap, b) == Approx(-0.01).margin(1e-12));
    CHECK(MayBeWithin(cap, b, 0.0));
  }
  SECTION("rotated box, segment through its vertex region") {
    // Box rotated 45 deg about z: vertex at (sqrt2, 0, z). Vertical segment at x = 2.
    CheckDistance(C(Vec3(2, 0, -3), Vec3(2, 0, 3)), B(Vec3(0, 0, 0), kUnit, Rz(M_PI / 4)),
                  2.0 - std::sqrt(2.0));
  }
}

// Segment against box, checked against a ternary search of the convex
// squared distance g(s) along the segment, with direction components of
// exactly 0 and +-1 among them: every break where a coordinate crosses a
// face must be a knot. (Found by the full mutation run: an axis whose
// direction component is exactly 1 could be skipped as if it were 0.)
TEST_CASE("segment-box: every break is a knot, whatever the direction's components", "[geometry][distance]") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-2.5, 2.5);
  const Vec3 h(1.0, 0.75, 0.5);
  const Primitive box = B(Vec3::Zero(), h);
  const auto g = [&h](const Vec3& p) { return (p - p.cwiseMax(-h).cwiseMin(h)).squaredNorm(); };
  const double picks[] = {0.0, 1.0, -1.0, 2.0};
  for (int i = 0; i < 4000; ++i) {
    const Vec3 a(U(rng), U(rng), U(rng));
    Vec3 d;
    for (int j = 0; j < 3; ++j) d[j] = (i >> (2 * j)) % 4 == 3 ? U(rng) : picks[(i >> (2 * j)) % 4];
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 200; ++it) {
      const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
      if (g(a + m1 * d) <= g(a + m2 * d)) hi = m2;  // g is convex: its minimum is in [lo, m2]
      else lo = m1;
    }
    const double ref = std::sqrt(std::min({g(a + lo * d), g(a), g(a + d)}));
    const DistanceResult r = CoreDistance(C(a, a + d), box);
    INFO("case " << i << " a " << a.transpose() << " d " << d.transpose());
    CHECK(r.distance == Approx(ref).margin(1e-9));
    CHECK(r.lower <= ref + 1e-12);
  }
}

TEST_CASE("box-box", "[geometry][distance]") {
  const Primitive a = B(Vec3(0, 0, 0), kUnit);
  SECTION("face to face, touching") { CheckDistance(a, B(Vec3(2, 0, 0), kUnit), 0.0); }
  SECTION("face to face, apart") { CheckDistance(a, B(Vec3(3, 0.5, 0.25), kUnit), 1.0); }
  SECTION("edge to edge, touching") { CheckDistance(a, B(Vec3(2, 2, 0), kUnit), 0.0); }
  SECTION("edge to edge, 1 nm apart") {
    CheckDistance(a, B(Vec3(2, 2 + 1e-9, 0), kUnit), 1e-9, 1e-15);
  }
  SECTION("vertex to vertex") { CheckDistance(a, B(Vec3(3, 3, 3), kUnit), std::sqrt(3.0)); }
  SECTION("crossing edges of two rotated boxes") {
    const double d = 0.125;
    const Primitive ra = B(Vec3(0, 0, 0), kUnit, Rx(M_PI / 4));  // top edge along x at z = sqrt2
    const Primitive rb = B(Vec3(0, 0, 2 * std::sqrt(2.0) + d), kUnit, Ry(M_PI / 4));  // bottom edge along y
    CheckDistance(ra, rb, d, 1e-12);
  }
  SECTION("edge of a rotated box against a face") {
    // Rotated 45 deg about z, its vertical edge at x = c - sqrt2 faces A's face x = 1.
    CheckDistance(a, B(Vec3(1.5 + std::sqrt(2.0), 0, 0), kUnit, Rz(M_PI / 4)), 0.5);
  }
  SECTION("deep penetration: one inside the other") {
    CheckDistance(a, B(Vec3(0.1, 0, 0), Vec3(0.25, 0.25, 0.25)), 0.0);
  }
  SECTION("a cross: no vertex of either inside the other") {
    CheckDistance(B(Vec3(0, 0, 0), Vec3(5, 0.5, 0.5)), B(Vec3(0, 0, 0), Vec3(0.5, 5, 0.5)), 0.0);
  }
  SECTION("an early edge exactly 1 m away is not the answer when a later one is closer") {
    // Small box [-1/4, 1/4]^3 and a box over y in [3/4, 7/4]: its first edge
    // (y = z = -1/4) is 1 m away, its top face 1/2 m (found by the full
    // mutation run: the search's early return at 0 made at 1 went unseen).
    CheckDistance(B(Vec3(0, 0, 0), Vec3::Constant(0.25)), B(Vec3(0, 1.25, 0), Vec3::Constant(0.5)), 0.5);
  }
  SECTION("the second box's edges go on past one exactly 1 m away when the first box's edges gave 1 m") {
    // A slab [-2, 2] x [-4, 4] x [-1, 1] and a unit cube [0, 1] x [-1/2, 1/2]
    // x [1, 2] standing on it, turned half a turn about x so that its first
    // edge (local y = z = -1/2) is its top edge. Taken in the order (slab,
    // cube): the slab's nearest edge (x = 2, z = 1) is exactly 1 m from the
    // cube, and the cube's first edge exactly 1 m from the slab; its bottom
    // edges touch (found by the full mutation run: the second loop's early
    // return at 0 made at 1 went unseen).
    const Mat3 half_turn = Vec3(1, -1, -1).asDiagonal();
    CheckDistance(B(Vec3(0, 0, 0), Vec3(2, 4, 1)), B(Vec3(0.5, 0, 1.5), Vec3::Constant(0.5), half_turn), 0.0);
  }
  SECTION("flat boxes (zero half-extent) stacked") {
    CheckDistance(B(Vec3(0, 0, 0), Vec3(1, 1, 0)), B(Vec3(0, 0, 0.5), Vec3(1, 1, 0)), 0.5);
  }
}

TEST_CASE("MayBeWithin is conservative at the threshold", "[geometry][predicate]") {
  // Spheres exactly touching at threshold 0.
  CHECK(MayBeWithin(S(0, 0, 0, 0.5), S(1, 0, 0, 0.5), 0.0));
  // 1 m apart, threshold exactly 1 (0.5 + 0.5 radii = 1, gap 1).
  CHECK(MayBeWithin(S(0, 0, 0, 0.5), S(2, 0, 0, 0.5), 1.0));
  CHECK_FALSE(MayBeWithin(S(0, 0, 0, 0.5), S(2, 0, 0, 0.5), 0.999));
  // Box and capsule at exactly the buffer.
  CHECK(MayBeWithin(C(Vec3(-5, 0, 2), Vec3(5, 0, 2), 0.25), B(Vec3(0, 0, 0), kUnit), 0.75));
  CHECK_FALSE(MayBeWithin(C(Vec3(-5, 0, 2), Vec3(5, 0, 2), 0.25), B(Vec3(0, 0, 0), kUnit), 0.7));
}

TEST_CASE("cell tests", "[geometry][cell]") {
  const Cell cell{Vec3(0, 0, 0), 1.0};
  SECTION("sphere touching a face") {
    CHECK(MayIntersectCell(S(1.5, 0.5, 0.5, 0.5), cell));
    CHECK_FALSE(MayIntersectCell(S(1.5, 0.5, 0.5, 0.49), cell));
  }
  SECTION("a point on a face at 0: its bounds are not padded and touch the closed cell exactly") {
    // Found by mutation analysis (the prefilter's > and < made >= and <=
    // survived): at coordinate 0 with radius 0 BoundsOf pads nothing, so the
    // bounds equal the face and only a strict comparison keeps the point.
    CHECK(BoundsOf(S(0, 0.5, 0.5, 0)).lo.x() == 0.0);
    CHECK(MayIntersectCell(S(0, 0.5, 0.5, 0), Cell{Vec3(-1, 0, 0), 1.0}));  // bounds' lo on the cell's high face
    CHECK(MayIntersectCell(S(0, 0.5, 0.5, 0), cell));                      // bounds' hi on the cell's low face
    CHECK(MayIntersectCell(C(Vec3(0, 0.2, 0.5), Vec3(0, 0.8, 0.5), 0), Cell{Vec3(-1, 0, 0), 1.0}));
    CHECK_FALSE(MayIntersectCell(S(0, 0.5, 0.5, 0), Cell{Vec3(-2, 0, 0), 1.0}));  // a cell short of it
  }
  SECTION("sphere near a corner: the bounding box overlaps, the sphere does not") {
    const double touch = std::sqrt(0.75);
    CHECK(MayIntersectCell(S(1.5, 1.5, 1.5, touch + 1e-12), cell));
    CHECK_FALSE(MayIntersectCell(S(1.5, 1.5, 1.5, 0.86), cell));
  }
  SECTION("capsule passing a cell edge") {
    // Line x + y = 2.5 in z = 0.5, edge (1, 1, z): distance 0.5/sqrt2.
    const double d = 0.5 / std::sqrt(2.0);
    CHECK(MayIntersectCell(C(Vec3(2.5, 0, 0.5), Vec3(0, 2.5, 0.5), d + 1e-12), cell));
    CHECK_FALSE(MayIntersectCell(C(Vec3(2.5, 0, 0.5), Vec3(0, 2.5, 0.5), d - 1e-9), cell));
  }
  SECTION("box rotated 45 degrees, vertex just touching") {
    // Centre at x = 1 + sqrt2 * 0.25 + gap; half 0.25; the vertex faces -x.
    const double h = 0.25, c = 1.0 + std::sqrt(2.0) * h;
    CHECK(MayIntersectCell(B(Vec3(c, 0.5, 0.5), Vec3(h, h, h), Rz(M_PI / 4)), cell));
    CHECK_FALSE(MayIntersectCell(B(Vec3(c + 1e-9, 0.5, 0.5), Vec3(h, h, h), Rz(M_PI / 4)), cell));
  }
  SECTION("a primitive containing the cell") {
    CHECK(MayIntersectCell(B(Vec3(0.5, 0.5, 0.5), Vec3(5, 5, 5)), cell));
    CHECK(MayIntersectCell(S(0.5, 0.5, 0.5, 10), cell));
  }
  SECTION("inside test") {
    CHECK(AabbInsideCell(BoundsOf(S(0.5, 0.5, 0.5, 0.25)), cell));
    CHECK_FALSE(AabbInsideCell(BoundsOf(S(0.5, 0.5, 0.5, 0.5)), cell));  // touches the boundary: padding
    CHECK_FALSE(AabbInsideCell(BoundsOf(S(0.9, 0.5, 0.5, 0.25)), cell));
  }
}

TEST_CASE("bounds contain the primitive", "[geometry][bounds]") {
  const Aabb b = BoundsOf(B(Vec3(1, 2, 3), Vec3(1, 0.5, 0.25), Rz(M_PI / 4), 0.1));
  const double ex = (1 + 0.5) / std::sqrt(2.0) + 0.1;
  CHECK(b.lo.x() <= 1 - ex);
  CHECK(b.hi.x() >= 1 + ex);
  CHECK(b.lo.x() == Approx(1 - ex));
  CHECK(b.lo.z() == Approx(3 - 0.35));
}

TEST_CASE("factories reject bad input with a clear error", "[geometry][errors]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto r1 = Primitive::Sphere(Vec3(nan, 0, 0), 1);
  REQUIRE_FALSE(r1.ok());
  CHECK_THAT(r1.error().message, Catch::Contains("sphere centre must be finite"));
  auto r2 = Primitive::Capsule(Vec3(0, 0, 0), Vec3(inf, 0, 0), 1);
  REQUIRE_FALSE(r2.ok());
  CHECK_THAT(r2.error().message, Catch::Contains("capsule end points must be finite"));
  auto r3 = Primitive::Sphere(Vec3(0, 0, 0), -0.1);
  REQUIRE_FALSE(r3.ok());
  CHECK_THAT(r3.error().message, Catch::Contains("radius must be >= 0"));
  auto r4 = Primitive::Box(Vec3(0, 0, 0), Mat3::Identity() * 2.0, kUnit);
  REQUIRE_FALSE(r4.ok());
  CHECK_THAT(r4.error().message, Catch::Contains("rotation matrix"));
  auto r5 = Primitive::Box(Vec3(0, 0, 0), Mat3::Identity(), Vec3(1, -1, 1));
  REQUIRE_FALSE(r5.ok());
  CHECK_THAT(r5.error().message, Catch::Contains("half-extents"));
  Mat3 reflect = Mat3::Identity();
  reflect(2, 2) = -1;
  CHECK_FALSE(Primitive::Box(Vec3(0, 0, 0), reflect, kUnit).ok());
  // A rotation with a NaN or an infinity in it is refused as such (found by
  // mutation analysis: the finiteness test made to pass everything survived).
  for (const double bad : {nan, inf}) {
    Mat3 R = Mat3::Identity();
    R(1, 2) = bad;
    auto r = Primitive::Box(Vec3(0, 0, 0), R, kUnit);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("rotation matrix"));
  }
  CHECK_FALSE(Primitive::Sphere(Vec3(0, 0, 0), nan).ok());
  CHECK_FALSE(Primitive::Sphere(Vec3(2e6, 0, 0), 1).ok());
  CHECK(Primitive::Sphere(Vec3(0, 0, 0), 0).ok());  // zero radius is defined
}

TEST_CASE("inflation rounds up and keeps the core", "[geometry]") {
  const Primitive p = C(Vec3(0, 0, 0), Vec3(1, 0, 0), 0.1);
  const Primitive q = p.Inflated(0.2);
  CHECK(q.radius >= 0.1 + 0.2);
  CHECK(q.radius == Approx(0.3));
  CHECK(q.a == p.a);
  CHECK(q.b == p.b);
  CHECK(p.Inflated(0.0).radius == p.radius);
  CHECK(q.IsWellFormed());
}

// MayIntersectCell decides most capsule and sphere cases with cheap tests
// (an end of the core within r of the cell, the circumscribed ball, the core
// point nearest the centre, separating axes core x face normal) before the
// certified distance. Each has a margin far above its rounding, so each is
// certain: an accept must be accepted by the certified test too, and a reject
// must leave the certified upper bound above the radius. Where the certified
// lower bound is loose (near-touching cases) a cheap reject is the more
// precise answer; such cases are counted, and rare.
TEST_CASE("cell test: the cheap decisions never contradict the certified test", "[geometry][cell]") {
  const auto certified = [](const Primitive& p, const Cell& cell) {
    return CoreDistance(p, CellAsBox(cell)).lower <= p.radius * (1.0 + 2.0 * kUnitRoundoff);
  };
  const auto certainly_meets = [](const Primitive& p, const Cell& cell) {
    return CoreDistance(p, CellAsBox(cell)).upper <= p.radius * (1.0 - 2.0 * kUnitRoundoff);
  };
  std::uint64_t x = 0x9e3779b97f4a7c15ull;
  const auto uniform = [&x](double lo, double hi) {  // splitmix64: the same stream everywhere
    x += 0x9e3779b97f4a7c15ull;
    std::uint64_t z = x;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return lo + (hi - lo) * static_cast<double>(z >> 11) * 0x1p-53;
  };
  int meets = 0, misses = 0, contradictions = 0, sharper = 0;
  for (int i = 0; i < 200000; ++i) {
    const double edge = std::ldexp(1.0, static_cast<int>(uniform(-5, 2)));
    const Cell cell{Vec3::Constant(edge * std::floor(uniform(-4, 4))), edge};
    const Vec3 centre = cell.lo + Vec3::Constant(0.5 * edge);
    const double spread = edge * uniform(0.5, 2.5);
    const Vec3 a = centre + spread * Vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    const Vec3 b = i % 4 == 0 ? a : centre + spread * Vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    const double r = edge * uniform(0.0, 0.6);
    const Primitive p = i % 4 == 0 ? S(a.x(), a.y(), a.z(), r) : C(a, b, r);
    const bool expected = certified(p, cell);
    (expected ? meets : misses) += 1;
    for (const bool prefilter : {true, false}) {
      const bool got = MayIntersectCell(p, cell, prefilter);
      if (got && !expected) ++contradictions;                    // an accept the certified test rejects
      if (!got && certainly_meets(p, cell)) ++contradictions;    // a reject of a certain meet
      if (!got && expected) ++sharper;                           // the certified lower bound was loose
    }
  }
  INFO(meets << " meet, " << misses << " miss, " << sharper << " sharper rejects");
  CHECK(meets > 40000);
  CHECK(misses > 40000);
  CHECK(contradictions == 0);
  CHECK(sharper < 100);  // rare: near-touching cases only
  // Each cheap decision, by hand (unit cell).
  const Cell unit{Vec3::Zero(), 1.0};
  CHECK(MayIntersectCell(C(Vec3(1.2, 0.5, 0.5), Vec3(3, 0.5, 0.5), 0.25), unit));   // an end within r of a face
  CHECK(MayIntersectCell(C(Vec3(-1, 0.5, 1.2), Vec3(2, 0.5, 1.2), 0.25), unit));    // the point nearest the centre
  CHECK_FALSE(MayIntersectCell(C(Vec3(3, 3, 3), Vec3(4, 4, 4), 0.1), unit, false));  // beyond the circumscribed ball
  // Passes the edge (1, 1, z) at 0.5/sqrt2 - r = 0.0536 m: the axis core x z separates.
  CHECK_FALSE(MayIntersectCell(C(Vec3(2.5, 0, 0.5), Vec3(0, 2.5, 0.5), 0.3), unit));
  CHECK_FALSE(MayIntersectCell(S(1.5, 1.5, 1.5, 0.8), unit));                        // sphere off the corner
}

// Assumptions A-DISP and A-DISP-ERR of proofs/displacement_lemma.smt2 and
// proofs/guard_margin.smt2: Displacement returns the largest core-vertex
// displacement plus the radius change, within 1e-15 relative plus
// kDisplacementAbsError * L absolute (L the largest coordinate magnitude),
// and it bounds the distance from every point of the new shape to its
// partner in the old one (same parameter, offset min(r, r') w).
TEST_CASE("A-DISP Displacement is the largest core-vertex displacement plus the radius change, and bounds every point",
          "[geometry][proof]") {
  std::mt19937_64 rng(16122026);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto vec = [&](double s) -> Vec3 { return Vec3(u(rng), u(rng), u(rng)) * s; };
  const auto rot = [&] { return Eigen::AngleAxisd(3.2 * u(rng), vec(1).normalized()).toRotationMatrix(); };
  const double L = 8.0;  // coordinates in [-8, 8]
  int checked = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    const int kind = trial % 3;
    const double scale = trial % 4 == 0 ? 1e-6 : (trial % 4 == 1 ? 1e-3 : 0.1);  // small steps too
    const Vec3 c = vec(L - 1);
    const double r = 0.2 * (u(rng) + 1), r2 = std::max(0.0, r + scale * u(rng));
    Primitive from, to;
    if (kind == 0) {
      from = Primitive::Sphere(c, r).value();
      to = Primitive::Sphere(c + vec(scale), r2).value();
    } else if (kind == 1) {
      const Vec3 d = vec(0.5);
      from = Primitive::Capsule(c, c + d, r).value();
      to = Primitive::Capsule(c + vec(scale), c + d + vec(scale), r2).value();
    } else {
      const Vec3 h = (vec(0.3).cwiseAbs().array() + 0.01).matrix();
      const Mat3 R = rot();
      const Mat3 dR = Eigen::AngleAxisd(scale * u(rng), vec(1).normalized()).toRotationMatrix();
      const Mat3 R2 = dR * R;
      auto f = Primitive::Box(c, R, h, r), t2 = Primitive::Box(c + vec(scale), R2, h, r2);
      INFO((f.ok() ? std::string() : f.error().message) << (t2.ok() ? std::string() : t2.error().message));
      REQUIRE((f.ok() && t2.ok()));
      from = f.value();
      to = t2.value();
    }
    const double got = Displacement(from, to);
    // The reference in long double, from the definition.
    using LV = Eigen::Matrix<long double, 3, 1>;
    const auto verts = [](const Primitive& p) {
      std::vector<LV> v;
      const LV a = p.a.cast<long double>(), b = p.b.cast<long double>();
      const Eigen::Matrix<long double, 3, 3> R = p.R.cast<long double>();
      if (p.kind == CoreKind::kPoint) v.push_back(a);
      if (p.kind == CoreKind::kSegment) {
        v.push_back(a);
        v.push_back(b);
      }
      if (p.kind == CoreKind::kBox)
        for (int i = 0; i < 8; ++i) {
          const LV s((i & 1) ? p.half[0] : -p.half[0], (i & 2) ? p.half[1] : -p.half[1], (i & 4) ? p.half[2] : -p.half[2]);
          const LV x = a + R * s;
          v.push_back(x);
        }
      return v;
    };
    const auto vf = verts(from), vt = verts(to);
    long double ref = 0;
    for (std::size_t i = 0; i < vf.size(); ++i) ref = std::max(ref, (vt[i] - vf[i]).norm());
    ref += std::fabs(static_cast<long double>(to.radius) - static_cast<long double>(from.radius));
    INFO("trial " << trial << " kind " << kind << " computed " << got << " reference " << static_cast<double>(ref));
    REQUIRE(std::fabs(static_cast<long double>(got) - ref) <= 1e-15L * ref + static_cast<long double>(kDisplacementAbsError * L));
    // Every sampled point of the new shape is within the displacement of its partner.
    for (int k = 0; k < 20; ++k) {
      Vec3 w = vec(1);
      if (w.norm() > 1) w.normalize();
      const double t = 0.5 * (u(rng) + 1);
      const Vec3 uu = vec(1);
      const auto core = [&](const Primitive& p) -> Vec3 {
        if (p.kind == CoreKind::kPoint) return p.a;
        if (p.kind == CoreKind::kSegment) return p.a + t * (p.b - p.a);
        return p.a + p.R * uu.cwiseProduct(p.half);
      };
      const Vec3 y2 = core(to) + to.radius * w;
      const Vec3 y1 = core(from) + std::min(from.radius, to.radius) * w;
      REQUIRE((y2 - y1).norm() <= got + 1e-12);
      ++checked;
    }
  }
  CHECK(checked == 120000);
}

// The factories' magnitude bound, on both sides: a coordinate or radius of
// exactly 1e6 m is accepted and the next double above is refused (found by
// the full mutation run: `<=` made `<` and `>` made `>=` survived).
TEST_CASE("primitive bounds: exactly 1e6 m is accepted and the next double above refused", "[geometry][errors]") {
  using namespace octoguard;
  const double max = 1e6;
  const double above = std::nextafter(max, 2 * max);
  CHECK(Primitive::Sphere(Vec3(max, 0, 0), 0.1).ok());
  CHECK(Primitive::Sphere(Vec3(0, -max, 0), 0.1).ok());
  CHECK_FALSE(Primitive::Sphere(Vec3(above, 0, 0), 0.1).ok());
  CHECK_FALSE(Primitive::Sphere(Vec3(0, 0, -above), 0.1).ok());
  CHECK(Primitive::Sphere(Vec3::Zero(), max).ok());
  REQUIRE_FALSE(Primitive::Sphere(Vec3::Zero(), above).ok());
  CHECK_THAT(Primitive::Sphere(Vec3::Zero(), above).error().message, Catch::Contains("at most 1e6 m"));
  CHECK(Primitive::Capsule(Vec3(-max, 0, 0), Vec3(max, 0, 0), max).ok());
  CHECK_FALSE(Primitive::Capsule(Vec3(-max, 0, 0), Vec3(above, 0, 0), 0.1).ok());
}

// Where several pairs are closest (parallel segments, parallel faces), the
// witness is the first closest candidate in the search's order, and the
// canonical argument order makes it the same for (a, b) and (b, a): a report
// replayed on the same build names the same points. (Found by the full
// mutation run: a search keeping the last of equal candidates went unseen.)
TEST_CASE("witness ties: the first closest candidate is kept, in both argument orders", "[geometry][distance]") {
  SECTION("parallel segments: a's end 1 and its projection, not b's end 0 and its projection") {
    const Primitive a = C(Vec3(0, 0, 0), Vec3(2, 0, 0)), b = C(Vec3(1, 1, 0), Vec3(3, 1, 0));
    for (const bool swapped : {false, true}) {
      const DistanceResult r = swapped ? CoreDistance(b, a) : CoreDistance(a, b);
      const Vec3 on_a = swapped ? r.p_WB : r.p_WA, on_b = swapped ? r.p_WA : r.p_WB;
      CHECK(r.distance == 1.0);
      CHECK(on_a == Vec3(2, 0, 0));
      CHECK(on_b == Vec3(2, 1, 0));
    }
  }
  SECTION("parallel faces: the first edge of the first box that reaches the distance") {
    // x gap 1; the faces overlap on y, z in [0, 1]: four edges of a reach it.
    const Primitive a = B(Vec3(0, 0, 0), kUnit), b = B(Vec3(3, 1, 1), kUnit);
    for (const bool swapped : {false, true}) {
      const DistanceResult r = swapped ? CoreDistance(b, a) : CoreDistance(a, b);
      const Vec3 on_a = swapped ? r.p_WB : r.p_WA, on_b = swapped ? r.p_WA : r.p_WB;
      CHECK(r.distance == 1.0);
      CHECK(on_a == Vec3(1, 1, 1));  // a's edge +y, +z along x (the first), at its +x end
      CHECK(on_b == Vec3(2, 1, 1));
    }
  }
  SECTION("a whole face at the distance: the first edge in the list, vertex 0's, not the one opposite") {
    // b's +x face covers a's -x face 1 m away: every edge of that face and
    // every edge along x reach 1 m. The first is edge {0, 1} at its -x end,
    // vertex 0 = c + R (-h). (Mutation analysis: the vertices as c - R s,
    // the same eight in the opposite order, went unseen.)
    const Primitive a = B(Vec3(0, 0, 0), kUnit), b = B(Vec3(-3, 0, 0), Vec3(1, 5, 5));
    for (const bool swapped : {false, true}) {
      const DistanceResult r = swapped ? CoreDistance(b, a) : CoreDistance(a, b);
      const Vec3 on_a = swapped ? r.p_WB : r.p_WA, on_b = swapped ? r.p_WA : r.p_WB;
      CHECK(r.distance == 1.0);
      CHECK(on_a == Vec3(-1, -1, -1));
      CHECK(on_b == Vec3(-2, -1, -1));
    }
  }
}

namespace {
// The certificate's bounds as proofs/distance-bounds.md derives them (P-G2),
// written out again from the proof: upper = d (1 + 8u) + 32u S + 1e-300,
// lower = max(0, min(d, (gap - 16u M - 1e-300)(1 - 16u))) along
// n = (q - p) / d, with S the sum of the magnitudes of both cores'
// coordinates, gap the support gap and M the magnitudes of its products.
struct SupportGap {
  double max, min, mag;
};
SupportGap SupportAlong(const Primitive& p, const Vec3& n) {
  const Vec3 an = n.cwiseAbs();
  switch (p.kind) {
    case CoreKind::kPoint: {
      const double s = n.dot(p.a);
      return {s, s, an.dot(p.a.cwiseAbs())};
    }
    case CoreKind::kSegment: {
      const double s0 = n.dot(p.a), s1 = n.dot(p.b);
      return {std::max(s0, s1), std::min(s0, s1), an.dot(p.a.cwiseAbs()) + an.dot(p.b.cwiseAbs())};
    }
    case CoreKind::kBox: {
      const double centre = n.dot(p.a);
      double ext = 0.0, mag = an.dot(p.a.cwiseAbs());
      for (int j = 0; j < 3; ++j) {
        ext += p.half[j] * std::abs(n.dot(p.R.col(j)));
        mag += p.half[j] * an.dot(p.R.col(j).cwiseAbs());
      }
      return {centre + ext, centre - ext, mag};
    }
  }
  return {0, 0, 0};
}
double CoordinateScale(const Primitive& p) {
  double s = p.a.cwiseAbs().sum();
  if (p.kind == CoreKind::kSegment) s += p.b.cwiseAbs().sum();
  if (p.kind == CoreKind::kBox) s += (p.R.cwiseAbs() * p.half).sum();
  return s;
}
}  // namespace

// The interval is exactly the proof's (P-G2), bit for bit, for every pair
// type at every scale down to subnormal distances: a margin made looser is
// an interval wider than proven, one made tighter is no longer the proven
// bound (the exact oracle sees the latter only where rounding reaches the
// margin, which it seldom does). (Found by the full mutation run: each
// constant and sign of the certificate could change unseen.)
TEST_CASE("P-G2 certificate: the bounds are exactly the proof's formulas, at every scale", "[geometry][distance]") {
  constexpr double u = kUnitRoundoff;
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int cases = 0, positive_lower = 0, zero_lower = 0;
  for (const double scale : {1.0, 1e3, 1e-3, 1e-290, 1e-305}) {
    const auto V = [&]() -> Vec3 { return Vec3(U(rng), U(rng), U(rng)) * scale; };  // a Vec3, not an expression of a temporary
    const auto make = [&](int kind, const Vec3& at) {
      if (kind == 0) return S(at.x(), at.y(), at.z());
      if (kind == 1) return C(at, at + V());
      const Mat3 R = (Rz(3 * U(rng)) * Rx(3 * U(rng)) * Ry(3 * U(rng)));
      return B(at, V().cwiseAbs() * 0.5, R);
    };
    for (int i = 0; i < 600; ++i) {
      const Primitive a = make(i % 3, V()), b = make((i / 3) % 3, V() + V() * (i % 5));
      const DistanceResult r = CoreDistance(a, b);
      INFO("scale " << scale << " case " << i << " distance " << r.distance);
      const double upper = r.distance * (1.0 + 8.0 * u) + 32.0 * u * (CoordinateScale(a) + CoordinateScale(b)) + 1e-300;
      CHECK(r.upper == upper);
      double lower = 0.0;
      if (r.distance > 0.0) {
        const Vec3 n = (r.p_WB - r.p_WA) / r.distance;
        const SupportGap sa = SupportAlong(a, n), sb = SupportAlong(b, n);
        const double lo = (sb.min - sa.max - (16.0 * u * (sa.mag + sb.mag) + 1e-300)) * (1.0 - 16.0 * u);
        lower = lo > 0.0 ? std::min(lo, r.distance) : 0.0;
      }
      CHECK(r.lower == lower);
      ++cases;
      positive_lower += lower > 0.0;
      zero_lower += lower == 0.0;
    }
  }
  CHECK(cases == 3000);
  CHECK(positive_lower > 1000);  // most pairs are apart
  CHECK(zero_lower > 100);       // and some meet
}

// Exactly parallel segments (denom = a e - b^2 = 0 in floating point) are
// answered by an end-point projection, bit for bit: one witness is an end of
// its segment as stored. (Found by the full mutation run: the stationary
// point taken at denom = 0 too, where it divides by zero, clamps to an end
// recomputed as a0 + d1, which rounding can make another point than a1.)
TEST_CASE("segment-segment: exactly parallel segments are answered by an end-point projection", "[geometry][distance]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  int parallel = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 a0(U(rng), U(rng), U(rng)), d1(U(rng), U(rng), U(rng)), b0(U(rng), U(rng), U(rng));
    const double k = (i % 4 == 0) ? 1.0 : (i % 4 == 1) ? -1.0 : (i % 4 == 2) ? 2.0 : -0.5;  // exact: d2 = k d1
    const Vec3 a1 = a0 + d1, b1 = b0 + k * d1;
    const Vec3 e1 = a1 - a0, e2 = b1 - b0;  // the directions as the search computes them
    const double bb = e1.dot(e2);
    if (e1.squaredNorm() * e2.squaredNorm() - bb * bb != 0.0) continue;  // rounding made them not parallel
    ++parallel;
    const Primitive A = C(a0, a1), B2 = C(b0, b1);
    const DistanceResult r = CoreDistance(A, B2);
    INFO("case " << i);
    const bool end_a = r.p_WA == A.a || r.p_WA == A.b;
    const bool end_b = r.p_WB == B2.a || r.p_WB == B2.b;
    CHECK((end_a || end_b));
  }
  CHECK(parallel > 1000);
}

// A primitive of no kind the factories make (a cast, a corrupted record)
// is answered "may be close": its certified lower bound is 0 against every
// kind, so no check can wrongly clear it (found by the full mutation run:
// the support function's unreachable end returned a support of 0, which
// could certify a gap that is not there).
TEST_CASE("fail-safe: a primitive of an unknown kind has lower bound 0 against every kind", "[geometry][distance]") {
  Primitive bad = S(5, 5, 5);
  bad.kind = static_cast<CoreKind>(3);
  for (const Primitive& other : {S(0, 0, 0), S(10, 10, 10), C(Vec3(10, 10, 10), Vec3(11, 10, 10)),
                                 C(Vec3(-3, 0, 0), Vec3(-4, 0, 0)), B(Vec3(10, 10, 10), kUnit), B(Vec3(-9, 2, 2), kUnit)}) {
    for (int order = 0; order < 2; ++order) {
      const DistanceResult r = order ? CoreDistance(other, bad) : CoreDistance(bad, other);
      CHECK(r.lower == 0.0);
      CHECK(MayBeWithin(bad, other, 0.0, false));
    }
  }
}

// The cell test's cheap decisions near touching: spheres and capsules placed
// a relative 1e-12 to 1e-6 of their radius inside or outside a cell (a face,
// an edge or a corner), where the cheap tests' margins of 1e-9 lie. Every
// cheap accept must be a meet the certified test allows, and no certain meet
// may be rejected. (Found by the full mutation run: a margin made the wrong
// way round, accepting within r (1 + 1e-9) or rejecting beyond
// r (1 - 1e-9) + 1e-9, went unseen, as no case fell in the band.)
TEST_CASE("cell test near touching: the cheap decisions' margins are on the safe side", "[geometry][cell]") {
  const Cell cell{Vec3::Zero(), 1.0};
  const auto lower = [&cell](const Primitive& p) { return CoreDistance(p, CellAsBox(cell)).lower; };
  const auto upper = [&cell](const Primitive& p) { return CoreDistance(p, CellAsBox(cell)).upper; };
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int in_band = 0, accepts = 0, rejects = 0, contradictions = 0;
  for (int i = 0; i < 60000; ++i) {
    // A direction to a face (1 axis), an edge (2) or a corner (3) of the cell.
    const int axes = 1 + i % 3;
    Vec3 dir = Vec3::Zero();
    for (int k = 0; k < axes; ++k) dir[(i / 3 + k) % 3] = (i / 9) % 2 ? 1.0 : -1.0;
    dir.normalize();
    Vec3 foot;  // on the cell's face, edge or corner: 0 or 1 along dir's axes, anywhere across the others
    for (int k = 0; k < 3; ++k) foot[k] = dir[k] > 0 ? 1.0 : dir[k] < 0 ? 0.0 : U(rng);
    const double r = std::ldexp(1.0, 2 - i % 8);  // 4 m to 1/32 m: above and below 1 m, where r (1 +- 1e-9) +- 1e-9 differ in kind
    const double rel = std::pow(10.0, -6.0 - 6.0 * U(rng)) * ((i / 2) % 2 ? 1.0 : -1.0);
    const Vec3 c = foot + dir * (r * (1.0 + rel));  // the core point at distance r (1 + rel) from the cell
    const Primitive p = (i / 6) % 2 ? S(c.x(), c.y(), c.z(), r)
                                    : C(c, c + dir.unitOrthogonal() * 0.25, r);  // a capsule parallel to the face
    ++in_band;
    for (const bool prefilter : {true, false}) {
      const bool got = MayIntersectCell(p, cell, prefilter);
      (got ? accepts : rejects) += 1;
      if (got && lower(p) > r * (1.0 + 2.0 * kUnitRoundoff)) ++contradictions;   // an accept of a certain miss
      if (!got && upper(p) <= r * (1.0 - 2.0 * kUnitRoundoff)) ++contradictions;  // a reject of a certain meet
    }
  }
  INFO(accepts << " accepts, " << rejects << " rejects");
  CHECK(in_band == 60000);
  CHECK(contradictions == 0);
  CHECK(accepts > 30000);
  CHECK(rejects > 30000);
}

// Primitive::Box's rotation check: orthonormal to 1e-9 inclusive, the
// largest entry of |R^T R - I|. R = I with R(0, 1) = e has R^T R - I =
// [[0, e, 0], [e, e^2, 0], [0, 0, 0]], and 1 + e^2 rounds to 1 for e near
// 1e-9, so the test reads e itself: exactly the double 1e-9 is accepted,
// the next double above it refused. Found by the full mutation run of
// primitive.cpp: the bound's <= made < and 1e-9 made 2e-9 survived.
TEST_CASE("Box's rotation check: off-orthonormal by exactly 1e-9 accepted, by the next double refused", "[geometry][errors]") {
  Mat3 R = Mat3::Identity();
  R(0, 1) = 1e-9;
  REQUIRE((R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() == 1e-9);
  CHECK(Primitive::Box(Vec3(0, 0, 0), R, Vec3::Constant(0.5)).ok());
  R(0, 1) = std::nextafter(1e-9, 1.0);
  const auto r = Primitive::Box(Vec3(0, 0, 0), R, Vec3::Constant(0.5));
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error().message, Catch::Contains("rotation matrix"));
}

// IsWellFormed refuses a primitive of no known kind (a cast, a corrupted
// record). Found by the full mutation run of primitive.cpp: its last
// `return false` made `return true` survived.
TEST_CASE("IsWellFormed: a primitive of an unknown kind is not well formed", "[geometry][errors]") {
  Primitive bad = S(5, 5, 5);
  REQUIRE(bad.IsWellFormed());
  bad.kind = static_cast<CoreKind>(3);
  CHECK_FALSE(bad.IsWellFormed());
}

// BoundsOf is the proof's formula bit for bit (proofs/distance-bounds.md,
// "Bounds"): lo = min - ext - pad, hi = max + ext + pad, pad = 8 u (max(|min|,
// |max|) + ext) per axis, ext the radius plus |R| half for a box. A looser
// pad would still be safe, but it would refuse primitives near the
// workspace's faces that the proof's bounds admit. Found by the full
// mutation run of primitive.cpp: the pad's 8 made 16 survived.
TEST_CASE("BoundsOf: the proof's formula, bit for bit", "[geometry][bounds]") {
  const Mat3 R = Rz(0.3);
  for (const Primitive& p : {S(1.25, -2.5, 3.75, 0.5), C(Vec3(-1, 2, 0.5), Vec3(3, -0.25, 1.5), 0.125),
                             B(Vec3(1, 2, 3), Vec3(1, 0.5, 0.25), R, 0.1), S(0, 0, 0, 0)}) {
    Vec3 lo = p.a.cwiseMin(p.b), hi = p.a.cwiseMax(p.b), ext = Vec3::Constant(p.radius);
    if (p.kind == CoreKind::kBox) ext += p.R.cwiseAbs() * p.half;
    const Vec3 pad = 8.0 * kUnitRoundoff * (lo.cwiseAbs().cwiseMax(hi.cwiseAbs()) + ext);
    const Aabb b = BoundsOf(p);
    CHECK(b.lo == lo - ext - pad);
    CHECK(b.hi == hi + ext + pad);
  }
}

// AabbInsideCell is the closed test: bounds on the cell's faces, low or
// high, are inside; a hair beyond either is not. (The workspace check at
// Add reads it.) Found by the full mutation run of primitive.cpp: the low
// faces' >= made > survived, since no test put bounds exactly on a low face.
TEST_CASE("AabbInsideCell: bounds on the low and high faces are inside", "[geometry][bounds]") {
  const Cell cell{Vec3(-1, 2, 0.5), 0.25};
  for (int k = 0; k < 3; ++k) {
    INFO("axis " << k);
    Aabb b;
    b.lo = cell.lo + Vec3::Constant(0.0625);
    b.hi = cell.hi() - Vec3::Constant(0.0625);
    REQUIRE(AabbInsideCell(b, cell));
    Aabb on_low = b, on_high = b, below = b, above = b;
    on_low.lo[k] = cell.lo[k];
    on_high.hi[k] = cell.hi()[k];
    below.lo[k] = std::nextafter(cell.lo[k], -INFINITY);
    above.hi[k] = std::nextafter(cell.hi()[k], INFINITY);
    CHECK(AabbInsideCell(on_low, cell));
    CHECK(AabbInsideCell(on_high, cell));
    CHECK_FALSE(AabbInsideCell(below, cell));
    CHECK_FALSE(AabbInsideCell(above, cell));
  }
}

namespace {
// G1 bit for bit: the answer for (b, a) is the answer for (a, b) with the
// witnesses swapped.
void CheckExactlySymmetric(const Primitive& a, const Primitive& b) {
  const DistanceResult ab = CoreDistance(a, b), ba = CoreDistance(b, a);
  CHECK(ab.distance == ba.distance);
  CHECK(ab.lower == ba.lower);
  CHECK(ab.upper == ba.upper);
  CHECK(ab.p_WA == ba.p_WB);
  CHECK(ab.p_WB == ba.p_WA);
}
}  // namespace

// CoreDistance orders its arguments by a key (a, the half-extents, R, the
// radius) so that one arithmetic runs for both orders. Two primitives that
// differ in one entry of the key only are where a key missing that entry
// would leave them unordered and the two orders would run different
// arithmetic: each pair below is one of those, and each is shown (by the
// mutation run of distance.cpp: every entry of the key could be dropped
// unseen, as random pairs never tie) to answer differently in the two
// orders without its entry.
TEST_CASE("G1 when two primitives differ in one key entry only: exactly symmetric", "[geometry][distance]") {
  const Mat3 R = Rz(0.3) * Rx(0.2) * Ry(-0.7);
  const Vec3 o(0.25, -0.5, 0.125);
  SECTION("a: collinear segments with one end b, starts 1 m apart along each axis") {
    // (a, b) answers a's start, which lies on b; (b, a) answers the shared end.
    for (int j = 0; j < 3; ++j) {
      const Vec3 e = Vec3::Unit(j);
      const Primitive a = C(o + 1.0 * e, o + 3.0 * e), b = C(o, o + 3.0 * e);
      CheckExactlySymmetric(a, b);
    }
  }
  SECTION("half: boxes with one centre and rotation, one half-extent longer") {
    for (int j = 0; j < 3; ++j) {
      Vec3 h(0.3, 0.2, 0.1), h2 = h;
      h2[j] += 0.15;
      CheckExactlySymmetric(B(o, h, R), B(o, h2, R));
    }
  }
  SECTION("R: boxes with one centre and half-extents, one rotation entry 1e-12 off") {
    for (int i = 0; i < 9; ++i) {
      const Primitive a = B(o, Vec3(0.3, 0.2, 0.1), R);
      Primitive b = a;
      b.R.data()[i] += 1e-12;
      REQUIRE(b.IsWellFormed());  // within the factory's 1e-9 of a rotation
      CheckExactlySymmetric(a, b);
    }
  }
  SECTION("radius: one core, two radii") {
    // Both orders run one search; its witness must come back swapped. That
    // shows only where the witness of a core against itself is two points
    // (every candidate rounds outside the box by an ulp, d2 > 0): about 4 %
    // of rotations; the loop finds them on any build.
    int apart = 0;
    for (int k = 0; k < 2000; ++k) {
      const Mat3 Rk = Rz(0.0031 * k) * Rx(0.0017 * k) * Ry(-0.0023 * k);
      const Primitive a = B(o, Vec3(0.3, 0.2, 0.1), Rk, 0.1), b = B(o, Vec3(0.3, 0.2, 0.1), Rk, 0.2);
      const DistanceResult self = CoreDistance(a, a);
      if (self.p_WA == self.p_WB && k % 100 != 0) continue;
      apart += self.p_WA == self.p_WB ? 0 : 1;
      CheckExactlySymmetric(a, b);
    }
    CHECK(apart > 0);
    CheckExactlySymmetric(C(o, o + Vec3(1, 2, 3), 0.1), C(o, o + Vec3(1, 2, 3), 0.2));
  }
  SECTION("b and the kind are not in the key: pairs that tie without them are symmetric anyway") {
    const Vec3 e(0.6, -0.8, 0.0);
    CheckExactlySymmetric(C(o, o + e), C(o, o + 2.0 * e));              // one start
    CheckExactlySymmetric(C(o, o + e), C(o, o + Vec3(0.1, 0.2, 0.3)));  // one start, not collinear
    CheckExactlySymmetric(S(o.x(), o.y(), o.z()), C(o, o));              // one core, two kinds
  }
}

// ProximityOf's two margins, exactly as written in distance.cpp and derived
// there: the reach (ra + rb + t)(1 + 4u) that the certified lower bound is
// compared with, and the prefilter's rejection gap (1 - 2u) > t on the
// conservative bounds. The thresholds are put inside each margin's band,
// where a margin made tighter, looser or turned would answer otherwise
// (found by the full mutation run of distance.cpp: random thresholds never
// fall within 4u of a bound, so each margin could change unseen).
TEST_CASE("ProximityOf: the reach (ra + rb + t)(1 + 4u) and the prefilter's gap (1 - 2u) > t, exactly", "[geometry][predicate]") {
  constexpr double u = kUnitRoundoff;
  std::mt19937_64 rng(20261220);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const auto V = [&]() -> Vec3 { return Vec3(U(rng), U(rng), U(rng)); };
  const auto make = [&](int kind, const Vec3& at, double r) {
    if (kind == 0) return S(at.x(), at.y(), at.z(), r);
    if (kind == 1) return C(at, at + 0.5 * V(), r);
    return B(at, V().cwiseAbs() * 0.3, Rz(3 * U(rng)) * Rx(3 * U(rng)), r);
  };
  int near_in = 0, far_out = 0, cut = 0, passed = 0;
  for (int i = 0; i < 900; ++i) {
    const Primitive a = make(i % 3, V(), 0.0), core_b = make((i / 3) % 3, V() * 4.0, 0.0);
    const DistanceResult d = CoreDistance(a, core_b);
    if (d.lower <= 0.0) continue;
    // Radii of a fraction of the gap, so that thresholds stay positive.
    Primitive ar = a, b = core_b;
    ar.radius = 0.125 * d.lower * (i % 2);
    b.radius = 0.25 * d.lower;
    const double sum = ar.radius + b.radius;
    // The reach: t inside the band (2u below the lower bound's reach) and
    // just past it (6u), without the prefilter.
    for (const double k : {2.0, 6.0}) {
      const double t = d.lower / (1.0 + k * u) - sum;
      const Proximity p = ProximityOf(ar, b, t, false);
      const bool expected = d.lower <= (ar.radius + b.radius + t) * (1.0 + 4.0 * u);
      CHECK(p.may_be_within == expected);
      CHECK(p.distance_m == d.distance - ar.radius - b.radius);
      (k == 2.0 ? near_in : far_out) += (expected == (k == 2.0)) ? 1 : 0;
    }
    // The prefilter: t at the bounds' gap (just outside its band) and 3u
    // below it (inside).
    const Aabb ba = BoundsOf(ar), bb = BoundsOf(b);
    const double gap = (ba.lo - bb.hi).cwiseMax(bb.lo - ba.hi).maxCoeff();
    if (gap <= 0.0) continue;
    for (const double t : {gap, gap * (1.0 - 3.0 * u)}) {
      const Proximity p = ProximityOf(ar, b, t, true);
      if (gap * (1.0 - 2.0 * u) > t) {
        ++cut;
        CHECK_FALSE(p.may_be_within);
        CHECK(p.distance_m == gap);
      } else {
        ++passed;
        CHECK(p.may_be_within == (d.lower <= (ar.radius + b.radius + t) * (1.0 + 4.0 * u)));
        CHECK(p.distance_m == d.distance - ar.radius - b.radius);
      }
    }
  }
  // Each threshold fell where it was meant to (the bands are real), in many pairs.
  INFO(near_in << " inside the reach, " << far_out << " past it, " << cut << " cut, " << passed << " passed");
  CHECK(near_in > 300);
  CHECK(far_out > 300);
  CHECK(cut > 200);
  CHECK(passed > 200);
}

// The cell test's prefilter rejects on the conservative bounds alone, as
// soon as they miss the closed cell on one side of one axis: there the
// certified test, whose margin is wider than the bounds' padding, may still
// accept. A sphere 2e-12 m beyond each face of a cell 1 000 m from the
// origin on every axis is such a case (bounds padded by about 9e-13 m; the certificate's
// margin is about 3.5e-12 m). Found by the full mutation run: the
// prefilter's `||` made `&&` (reject only when the bounds miss on both
// sides) went unseen.
TEST_CASE("cell test's prefilter: bounds that miss one face reject, where the certified test alone accepts", "[geometry][cell]") {
  const Cell cell{Vec3(1000, 1000, 1000), 1.0};
  const Vec3 mid = cell.lo + Vec3::Constant(0.5);
  const double r = 1.0, delta = 2e-12;
  for (int j = 0; j < 3; ++j)
    for (const double side : {-1.0, 1.0}) {
      Vec3 c = mid;
      c[j] = side < 0 ? cell.lo[j] - r - delta : cell.lo[j] + cell.edge + r + delta;
      const Primitive p = S(c.x(), c.y(), c.z(), r);
      INFO("axis " << j << " side " << side);
      const Aabb bp = BoundsOf(p);
      CHECK((side < 0 ? bp.hi[j] < cell.lo[j] : bp.lo[j] > cell.lo[j] + cell.edge));  // the bounds miss that face
      CHECK_FALSE(MayIntersectCell(p, cell, true));
      CHECK(MayIntersectCell(p, cell, false));  // the certified test is looser here: the prefilter decided
    }
}

// Near 1e6 m the certified test's margin (16u times coordinates of 1e6,
// about 3.5e-9 m) is wider than the cheap rejects' (1e-9 relative plus
// 1e-9 m), so there the cheap rejects decide: a primitive beyond them is
// refused although the certified test alone would accept it. Each case
// checks that the certified test accepts (so that it is the cheap reject
// that answers) and that the cell test refuses, or accepts exactly at the
// reject's bound. Found by the full mutation run: each margin of the point's
// reject, its `>` and the capsule branch's kind test could change unseen, as
// near the origin the certified test answers the same.
TEST_CASE("cell test near 1e6 m: the cheap rejects decide where the certified margin is wider", "[geometry][cell]") {
  const Cell cell{Vec3(999000, 999000, 999000), 1.0};
  const double face = cell.lo.x() + cell.edge;  // the +x face, 999001
  const auto certified = [&cell](const Primitive& p) {
    return CoreDistance(p, CellAsBox(cell)).lower <= p.radius * (1.0 + 2.0 * kUnitRoundoff);
  };
  const double y = cell.lo.y() + 0.5, z = cell.lo.z() + 0.5;
  SECTION("a sphere 2.5e-9 m beyond its reach is refused by the point's reject") {
    for (const double r : {1.0, 0.5, 0.25}) {
      const Primitive p = S(face + r + 2.5e-9, y, z, r);
      INFO("r " << r);
      CHECK(certified(p));
      CHECK_FALSE(MayIntersectCell(p, cell, false));
    }
  }
  SECTION("a sphere exactly at the reject's bound r (1 + 1e-9) + 1e-9 is not refused by it") {
    // A radius whose bound is a multiple of 2^-33, the spacing of doubles
    // near 1e6, so that the centre can sit exactly that far from the face.
    double r = 0.0, r_out = 0.0;
    for (int k = 0; k < (1 << 23) && r == 0.0; ++k) {
      const double rk = 1.0 + std::ldexp(static_cast<double>(k), -52);  // one ulp apart
      const double ok = rk * (1.0 + 1e-9) + 1e-9;
      if (std::ldexp(ok, 33) == std::floor(std::ldexp(ok, 33))) r = rk, r_out = ok;
    }
    REQUIRE(r > 0.0);
    const Primitive p = S(face + r_out, y, z, r);
    REQUIRE(p.a.x() - face == r_out);  // d2 is r_out^2 exactly
    CHECK(certified(p));
    CHECK(MayIntersectCell(p, cell, false));
  }
  SECTION("a capsule parallel to a face 2.5e-9 m beyond its reach is refused by a separating axis") {
    // Each face j, each direction m along it, lengths below, at and above
    // 1 m: the axis that separates is d x e_k with k the third axis, so
    // each of the three cross axes is the one that decides in some case.
    const Vec3 mid3 = cell.lo + Vec3::Constant(0.5);
    int cases = 0;
    for (int j = 0; j < 3; ++j)
      for (int m = 0; m < 3; ++m) {
        if (m == j) continue;
        for (const double len : {0.5, 1.0, 2.0}) {
          Vec3 a = mid3, b = mid3;
          a[j] = b[j] = cell.lo[j] + cell.edge + 1.0 + 2.5e-9;
          a[m] -= 0.5 * len;
          b[m] += 0.5 * len;
          const Primitive p = C(a, b, 1.0);
          INFO("face " << j << " direction " << m << " length " << len);
          CHECK(certified(p));
          CHECK_FALSE(MayIntersectCell(p, cell, false));
          ++cases;
        }
      }
    CHECK(cases == 18);
  }
  SECTION("a capsule beyond the circumscribed ball is refused by it") {
    // Across the +x+y+z corner 2e-9 m beyond its reach along the diagonal,
    // short and across the diagonal, so that no separating axis core x axis
    // and no face reject applies: the ball r + h sqrt(3) + 1e-9 decides.
    const Vec3 diag = Vec3::Constant(1.0).normalized();
    const Vec3 corner = cell.lo + Vec3::Constant(cell.edge);
    const Vec3 q = corner + diag * (1.0 + 2e-9), across = Vec3(1, -1, 0).normalized() * 0.05;
    const Primitive p = C(q - across, q + across, 1.0);
    CHECK(certified(p));
    CHECK_FALSE(MayIntersectCell(p, cell, false));
  }
}

// The cell test's last word, the certified test, accepts exactly where the
// certified lower bound is at most r (1 + 2u). Radii put just inside and just
// outside that band (the lower bound does not depend on the radius) show
// its margin; the cheap decisions are out of play, as the sphere's distance
// is within 1e-9 of r. Found by the full mutation run: the margin made
// tighter, looser or turned survived.
TEST_CASE("cell test's certified accept: the lower bound at most r (1 + 2u), exactly", "[geometry][cell]") {
  constexpr double u = kUnitRoundoff;
  const Cell cell{Vec3(0.5, -0.25, 0.0), 0.5};
  std::mt19937_64 rng(20261221);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int inside = 0, outside = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec3 c = cell.lo + Vec3::Constant(0.25) + Vec3(U(rng), U(rng), U(rng)) * 2.0;
    const double lower = CoreDistance(S(c.x(), c.y(), c.z()), CellAsBox(cell)).lower;
    if (lower <= 0.0) continue;
    for (const double k : {1.0, 3.0}) {  // r (1 + 2u) just above the bound, and just below it
      const double r = lower / (1.0 + k * u);
      const bool expected = lower <= r * (1.0 + 2.0 * u);
      CHECK(MayIntersectCell(S(c.x(), c.y(), c.z(), r), cell, false) == expected);
      (expected ? inside : outside) += 1;
    }
  }
  INFO(inside << " accepted at the margin, " << outside << " refused");
  CHECK(inside > 200);
  CHECK(outside > 200);
}

// The capsule's cheap decisions at their exact boundaries and where they do
// not apply. Found open by the full mutation runs (distance.cpp): each
// mutant below changes an answer only where the certified test's margin is
// wider than the cheap test's 1e-9 m, a cell of 2^20 m, and only at an exact
// tie or for a core shorter than 1e-162 m. At each case the exact geometry
// misses the cell by about 1e-9 m, the certified bound cannot tell, and the
// conservative answer is "may meet": the cheap test must not decide.
TEST_CASE("cell test's cheap capsule rejects: strict at their bounds, skipped for a zero squared length", "[geometry][cell]") {
  const double big = std::ldexp(1.0, 20);
  // Steps r by nextafter until `tie(r)` holds; returns -1 if none is near.
  const auto tied = [](double r, const auto& tie) {
    for (int k = 0; k <= 120; ++k) {
      double up = r, down = r;
      for (int j = 0; j < k; ++j) {
        up = std::nextafter(up, 1.0);
        down = std::nextafter(down, -1.0);
      }
      if (up >= 0 && tie(up)) return up;
      if (down >= 0 && tie(down)) return down;
    }
    return -1.0;
  };
  // At the tie, radius r: the cheap test must not reject, and the certified
  // test accepts. 5e-10 m less radius: beyond the tie by more than the margin
  // of 1e-9 m (not by 2e-9 m), the cheap test rejects, and the exact geometry
  // misses, where the certified test alone would still accept.
  const auto at_tie_and_inside = [](const Vec3& a, const Vec3& b, const Cell& cell, double r) {
    for (const double radius : {r, r - 5e-10}) {
      const Primitive p = Primitive::Capsule(a, b, radius).value();
      REQUIRE(CoreDistance(p, CellAsBox(cell)).lower <= radius * (1 + 2 * kUnitRoundoff));
      CHECK(MayIntersectCell(p, cell, false) == (radius == r));
    }
  };
  SECTION("a core whose squared length underflows to 0: the certified test alone decides") {
    // (1e-163)^2 is 0 in double: the cheap tests, which divide by it, are
    // skipped. The cell's corner is s sqrt 3 from the core.
    const Primitive p = Primitive::Capsule(Vec3::Zero(), Vec3(1e-163, 0, 0), 0.0).value();
    REQUIRE((p.b - p.a).squaredNorm() == 0.0);
    for (const int e : {29, 30}) {
      const double s = std::ldexp(1.0, -e);
      const Cell cell{Vec3(s, s, s), big};
      const DistanceResult d = CoreDistance(p, CellAsBox(cell));
      INFO("s = 2^-" << e << ", lower " << d.lower);
      REQUIRE(d.lower == 0.0);  // the certified bound cannot tell
      CHECK(MayIntersectCell(p, cell, false));
    }
  }
  SECTION("the ball: a core point exactly r + h sqrt 3 + 1e-9 from the centre is not rejected") {
    for (const int e : {29, 30}) {
      const double s = std::ldexp(1.0, -e);
      const Cell cell{Vec3(s, s, s), big};
      const double h = 0.5 * cell.edge;
      const Vec3 c = cell.lo + Vec3::Constant(h);
      const Vec3 a = Vec3::Zero(), b(-1.0, 1.0, 0.0);  // across the diagonal: the nearest point to c is a
      const double dc = (c - a).norm();
      const double r = tied(dc - h * 1.7320508075688772 - 1e-9,
                            [&](double x) { return x + h * 1.7320508075688772 + 1e-9 == dc; });
      INFO("s = 2^-" << e << ", r " << r);
      REQUIRE(r > 0.0);
      at_tie_and_inside(a, b, cell, r);
    }
  }
  SECTION("a separating axis exactly at its reach plus the margin does not reject") {
    // The cell [s, s + 2^20] x [-2^19, 2^19]^2, the core along y at x = 0:
    // the axis dir x e_z = (2, 0, 0) separates when 2 (s + h) > 2 h + 2 r + 2e-9.
    const double s = std::ldexp(1.0, -29), H = std::ldexp(1.0, 19);
    const Cell cell{Vec3(s, -H, -H), 2 * H};
    const double h = 0.5 * cell.edge;
    const Vec3 a(0, -1, 0), b(0, 1, 0);
    const Vec3 dir = b - a, w = cell.lo + Vec3::Constant(h) - a;
    const Vec3 nk = dir.cross(Vec3::UnitZ());
    const double len = nk.norm(), lhs = std::abs(nk.dot(w));
    const double r = tied((lhs - 1e-9 * len - h * nk.cwiseAbs().sum()) / len,
                          [&](double x) { return lhs == h * nk.cwiseAbs().sum() + x * len + 1e-9 * len; });
    INFO("r " << r);
    REQUIRE(r > 0.0);
    at_tie_and_inside(a, b, cell, r);
  }
}

// Box-box distance through each of the 12 edges: two boxes whose closest
// features are the same edge of each (the edge list is shared), crossing at
// right angles 0.25 m apart, every other feature farther. Found by the
// whole-kernel mutation run (7d64147), once the edge table could be
// switched: an edge made a face diagonal or a point survived, as no test's
// closest pair was an edge-edge pair of one edge index in both boxes.
TEST_CASE("box-box distance: each of the 12 edges as the closest pair of both boxes", "[geometry][distance]") {
  const Vec3 h(0.5, 0.7, 0.9);
  const double gap = 0.25;
  int checked = 0;
  for (int a = 0; a < 8; ++a)
    for (int k = 0; k < 3; ++k) {
      const int b = a | (1 << k);
      if (b == a) continue;  // each edge once: from its vertex with bit k clear
      const auto vertex = [&](int i) {
        return Vec3((i & 1) ? h[0] : -h[0], (i & 2) ? h[1] : -h[1], (i & 4) ? h[2] : -h[2]);
      };
      const Vec3 mid = 0.5 * (vertex(a) + vertex(b));
      const Vec3 u = Vec3::Unit(k);
      Vec3 n = mid;
      n[k] = 0.0;
      n.normalize();  // the edge's outward bisector: the box's farthest feature along n is this edge
      Mat3 local;
      local << u, n.cross(u), n;
      Mat3 world_a, world_b;
      world_a << Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ();    // the edge along x, n up
      world_b << Vec3::UnitY(), Vec3::UnitX(), -Vec3::UnitZ();   // the edge along y, n down
      const Mat3 Ra = world_a * local.transpose(), Rb = world_b * local.transpose();
      const Primitive A = Primitive::Box(-Ra * mid, Ra, h, 0.0).value();
      const Primitive B = Primitive::Box(Vec3(0, 0, gap) - Rb * mid, Rb, h, 0.0).value();
      INFO("edge " << a << "-" << b);
      const DistanceResult d = CoreDistance(A, B);
      CHECK(d.distance == Approx(gap).margin(1e-12));
      CHECK(d.lower <= gap);
      CHECK(d.upper >= gap);
      CHECK((d.p_WA - Vec3::Zero()).norm() < 1e-12);  // the witnesses are the edges' midpoints
      CHECK((d.p_WB - Vec3(0, 0, gap)).norm() < 1e-12);
      ++checked;
    }
  CHECK(checked == 12);
}

// The constants every certified bound is built on, by their definitions: the
// unit roundoff of IEEE double is half its machine epsilon, 2^-53. Found by
// the whole-kernel mutation run (7d64147): the constant doubled survived, as
// the tests that check a bound exactly read the same constant.
TEST_CASE("kUnitRoundoff is 2^-53, half of double's epsilon, and the displacement error 64 of them", "[geometry][distance]") {
  CHECK(kUnitRoundoff == 0x1p-53);
  CHECK(kUnitRoundoff == std::numeric_limits<double>::epsilon() / 2);
  CHECK(1.0 + kUnitRoundoff == 1.0);          // a tie rounds to even: 1
  CHECK(1.0 + 2 * kUnitRoundoff > 1.0);       // one ulp of 1
  // Displacement's absolute rounding, as documented (64 units of 2^-53):
  // unit:A-DISP measures the rounding against it, GuardBound subtracts it.
  CHECK(kDisplacementAbsError == 64.0 * 0x1p-53);
}
