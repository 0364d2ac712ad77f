// The exact oracle (CGAL): see oracle.h. The only translation unit that
// includes CGAL.
#include "oracle.h"

#include <CGAL/Gmpq.h>
#include <CGAL/Gmpzf.h>
#include <CGAL/Homogeneous.h>
#include <CGAL/Polytope_distance_d.h>
#include <CGAL/Polytope_distance_d_traits_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/squared_distance_3.h>

#include <sstream>

namespace octoguard::oracle {
namespace {

// Segments, points: Cartesian with exact rationals and CGAL's exact
// squared_distance. Anything with a box: Polytope_distance_d over the convex
// hulls of the cores' vertices (1, 2 or 8 points), homogeneous with Gmpzf.
using Q = CGAL::Gmpq;  // exact rationals (numerator() and denominator() are Gmpz)
using KQ = CGAL::Simple_cartesian<Q>;
using ET = CGAL::Gmpzf;
using KH = CGAL::Homogeneous<ET>;
using PD = CGAL::Polytope_distance_d<CGAL::Polytope_distance_d_traits_3<KH>>;

KQ::Point_3 QPoint(const Vec3& p) { return {Q(p.x()), Q(p.y()), Q(p.z())}; }

// The exact vertices of a core in Gmpzf (box: c + R (s . h), exact).
std::vector<KH::Point_3> Vertices(const Primitive& p) {
  std::vector<KH::Point_3> v;
  const auto H = [](ET x, ET y, ET z) { return KH::Point_3(x, y, z, ET(1)); };
  switch (p.kind) {
    case CoreKind::kPoint: v.push_back(H(ET(p.a.x()), ET(p.a.y()), ET(p.a.z()))); break;
    case CoreKind::kSegment:
      v.push_back(H(ET(p.a.x()), ET(p.a.y()), ET(p.a.z())));
      v.push_back(H(ET(p.b.x()), ET(p.b.y()), ET(p.b.z())));
      break;
    case CoreKind::kBox:
      for (int i = 0; i < 8; ++i) {
        const ET s[3] = {ET((i & 1) ? p.half[0] : -p.half[0]), ET((i & 2) ? p.half[1] : -p.half[1]),
                         ET((i & 4) ? p.half[2] : -p.half[2])};
        ET c[3];
        for (int r = 0; r < 3; ++r) {
          c[r] = ET(p.a[r]);
          for (int k = 0; k < 3; ++k) c[r] = c[r] + ET(p.R(r, k)) * s[k];
        }
        v.push_back(H(c[0], c[1], c[2]));
      }
      break;
  }
  return v;
}

// The exact squared distance as a fraction num/den of Gmpzf (den > 0).
struct Fraction {
  ET num, den;
};

Fraction Squared(const Primitive& a, const Primitive& b) {
  if (a.kind != CoreKind::kBox && b.kind != CoreKind::kBox) {
    const bool pa = a.kind == CoreKind::kPoint || a.a == a.b, pb = b.kind == CoreKind::kPoint || b.a == b.b;
    Q d;
    if (pa && pb) d = CGAL::squared_distance(QPoint(a.a), QPoint(b.a));
    else if (pa) d = CGAL::squared_distance(QPoint(a.a), KQ::Segment_3(QPoint(b.a), QPoint(b.b)));
    else if (pb) d = CGAL::squared_distance(QPoint(b.a), KQ::Segment_3(QPoint(a.a), QPoint(a.b)));
    else d = CGAL::squared_distance(KQ::Segment_3(QPoint(a.a), QPoint(a.b)), KQ::Segment_3(QPoint(b.a), QPoint(b.b)));
    // Back to a fraction of Gmpzf through the exact integers of the rational.
    const auto num = d.numerator(), den = d.denominator();
    return {ET(num), ET(den)};
  }
  const auto va = Vertices(a), vb = Vertices(b);
  PD pd(va.begin(), va.end(), vb.begin(), vb.end());
  return {pd.squared_distance_numerator(), pd.squared_distance_denominator()};
}

// Gmpzf is man * 2^exp; as an exact rational.
Q ToQ(const ET& x) {
  mpq_t q;
  mpq_init(q);
  mpq_set_z(q, x.man());
  const long e = x.exp();
  if (e > 0) mpq_mul_2exp(q, q, static_cast<mp_bitcnt_t>(e));
  else if (e < 0) mpq_div_2exp(q, q, static_cast<mp_bitcnt_t>(-e));
  Q out(q);
  mpq_clear(q);
  return out;
}

// sign(num/den - x^2) for x >= 0.
int CompareSquared(const Fraction& f, const ET& x) {
  const ET lhs = f.num, rhs = x * x * f.den;
  if (lhs < rhs) return -1;
  if (rhs < lhs) return 1;
  return 0;
}

}  // namespace

SquaredDistance CoreSquaredDistance(const Primitive& a, const Primitive& b) {
  const Fraction f = Squared(a, b);
  const Q q = ToQ(f.num) / ToQ(f.den);
  std::ostringstream text;
  text << q;  // exact: numerator/denominator in lowest terms
  return {CGAL::to_double(q), text.str()};
}

int CompareCoreDistance(const Primitive& a, const Primitive& b, double x) {
  return CompareSquared(Squared(a, b), ET(x));
}

bool Within(const Primitive& a, const Primitive& b, double threshold_m) {
  const ET reach = ET(a.radius) + ET(b.radius) + ET(threshold_m);
  return CompareSquared(Squared(a, b), reach) <= 0;
}

bool Inside(const Primitive& inner, const Primitive& outer) {
  // Swept spheres: inner = K + r, outer = L + R, K and L convex. inner lies
  // in outer exactly when every point of K is within R - r of L; the
  // distance to a convex set is convex, so K's vertices decide it.
  const Q room = Q(outer.radius) - Q(inner.radius);
  if (room < 0 && outer.kind == CoreKind::kBox && outer.R == Mat3::Identity()) {
    // An axis-aligned box L + R holding a thicker inner (r > R, such as the
    // octree's membership boxes, R = 0): for convex L, the points whose
    // r-ball lies in L + R are those whose (r - R)-ball lies in L, the box
    // L shrunk by r - R on every side; K is inside it when its vertices are
    // (exact rationals).
    const Q shrink = -room;
    for (const KH::Point_3& v : Vertices(inner)) {
      const Q w = ToQ(v.hw());
      const Q xs[3] = {ToQ(v.hx()) / w, ToQ(v.hy()) / w, ToQ(v.hz()) / w};
      for (int k = 0; k < 3; ++k) {
        Q off = xs[k] - Q(outer.a[k]);
        if (off < 0) off = -off;
        if (off > Q(outer.half[k]) - shrink) return false;
      }
    }
    return true;
  }
  if (room < 0) return false;
  const Q room2 = room * room;
  const auto vo = Vertices(outer);
  for (const KH::Point_3& v : Vertices(inner)) {
    PD pd(&v, &v + 1, vo.begin(), vo.end());
    if (ToQ(pd.squared_distance_numerator()) > room2 * ToQ(pd.squared_distance_denominator())) return false;
  }
  return true;
}

bool MeetsCell(const Primitive& p, const Cell& cell) {
  Primitive box;
  box.kind = CoreKind::kBox;
  box.half = Vec3::Constant(0.5 * cell.edge);
  box.a = box.b = cell.lo + box.half;  // exact for a dyadic cell
  box.R = Mat3::Identity();
  return CompareSquared(Squared(p, box), ET(p.radius)) <= 0;
}

std::vector<std::pair<int, int>> ImminentPairs(std::span<const Primitive> extended, std::span<const bool> moving,
                                               const std::function<bool(int, int)>& compatible) {
  std::vector<std::pair<int, int>> out;
  const int n = static_cast<int>(extended.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      if (!moving[i] && !moving[j]) continue;
      if (compatible(i, j)) continue;
      if (Within(extended[i], extended[j], 0.0)) out.emplace_back(i, j);
    }
  return out;
}

}  // namespace octoguard::oracle
