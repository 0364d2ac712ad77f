// Core-to-core distances for the six pair types, with a certified interval.
//
// How an answer is made (proofs/distance-bounds.md has the derivations):
//  1. A closed-form search picks witness points p in A and q in B. Each search
//     enumerates a finite candidate set that contains the exact minimiser, so
//     it has no iteration that can stop early (point-point, point-segment,
//     point-box: one candidate; segment-segment: the four end-point
//     projections plus the interior stationary point (Ericson); segment-box:
//     the minimum of a convex piecewise quadratic over at most seven pieces;
//     box-box: every edge of each box against the other box).
//  2. upper = |p - q| plus a rounding allowance: p and q are (up to rounding)
//     points of A and B, so the exact distance cannot exceed it.
//  3. lower = the support-function gap along n = (q - p)/|q - p|:
//     min_{y in B} n.y - max_{x in A} n.x, minus its rounding allowance,
//     divided by an upper bound of |n|. By Cauchy-Schwarz this is a lower
//     bound of the distance for ANY vector n, so its soundness does not
//     depend on step 1 being accurate; step 1's accuracy only makes it tight.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "octoguard/core/geometry.h"

namespace octoguard {
namespace {

constexpr double u = kUnitRoundoff;
// Absolute allowance for gradual underflow: each of the at most ~40 operations
// in a support gap can lose at most 2^-1075 absolutely when a product is
// subnormal; 1e-300 covers them many times over and is invisible otherwise.
constexpr double kUnderflowAllowance = 1e-300;

double Clamp01(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

// --- Closed-form witness searches -------------------------------------------

struct Witness {
  Vec3 p, q;
  double d2;
};

Witness PointPoint(const Vec3& p, const Vec3& q) { return {p, q, (p - q).squaredNorm()}; }

// Closest point of segment [a, b] to point p.
Vec3 ClosestOnSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double dd = d.squaredNorm();
  if (dd == 0.0) return a;
  const double t = Clamp01((p - a).dot(d) / dd);
  return a + t * d;
}

Witness PointSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 q = ClosestOnSegment(p, a, b);
  return {p, q, (p - q).squaredNorm()};
}

// The minimum of the convex |P(s) - Q(t)|^2 over [0,1]^2 lies on an edge of
// the square, where it is one of the four end-point projections, or at the
// interior stationary point of the 2x2 normal equations (Ericson, Real-Time
// Collision Detection, 5.1.9): s = num / denom with denom = a e - b^2, and t
// the projection of P(s) on segment B. Both kinds are candidates and the
// least is kept. The stationary point is taken only where 0 < num < denom,
// so 0 < s < 1 and denom > 0 (neither segment a point, not parallel); near-
// parallel segments, where the system is ill-conditioned, are answered by an
// end-point candidate. At s = 0 or 1, P(s) = (1 - s) a0 + s a1 is a0 or a1
// exactly, so the interior candidate could only repeat an end-point one.
Witness SegmentSegment(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1) {
  Witness best = PointSegment(a0, b0, b1);
  const auto consider = [&best](const Witness& w) {
    if (w.d2 < best.d2) best = w;
  };
  consider(PointSegment(a1, b0, b1));
  Witness w = PointSegment(b0, a0, a1);
  consider({w.q, w.p, w.d2});
  w = PointSegment(b1, a0, a1);
  consider({w.q, w.p, w.d2});
  const Vec3 d1 = a1 - a0, d2 = b1 - b0, r = a0 - b0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), bb = d1.dot(d2);
  const double num = bb * d2.dot(r) - d1.dot(r) * e;
  const double denom = a * e - bb * bb;
  if (num > 0.0 && num < denom) {
    const double s = num / denom;
    consider(PointSegment((1.0 - s) * a0 + s * a1, b0, b1));
  }
  return best;
}

// Box frame helpers: local coordinates u = R^T (p - c); the box is |u_j| <= h_j.
Vec3 ClampToBox(const Vec3& u_local, const Vec3& h) {
  return u_local.cwiseMax(-h).cwiseMin(h);
}

Witness PointBox(const Vec3& p, const Vec3& c, const Mat3& R, const Vec3& h) {
  const Vec3 ul = R.transpose() * (p - c);
  const Vec3 cl = ClampToBox(ul, h);
  if (cl == ul) return {p, p, 0.0};  // inside (or on) the box
  const Vec3 q = c + R * cl;
  return {p, q, (p - q).squaredNorm()};
}

// Segment [a, b] against box (c, R, h). In the box frame the squared distance
// g(s) = sum_j dist(a'_j + s d'_j, [-h_j, h_j])^2 is convex and piecewise
// quadratic in s, with breaks where a coordinate crosses +-h_j (at most six).
// Its minimum over [0, 1] is at 0, 1, a break, or the stationary point of a
// piece: all of these are candidates.
Witness SegmentBox(const Vec3& a, const Vec3& b, const Vec3& c, const Mat3& R, const Vec3& h) {
  const Vec3 al = R.transpose() * (a - c);
  const Vec3 bl = R.transpose() * (b - c);
  const Vec3 dl = bl - al;

  std::array<double, 8> knots{};
  int nk = 0;
  knots[nk++] = 0.0;
  knots[nk++] = 1.0;
  for (int j = 0; j < 3; ++j) {
    if (dl[j] == 0.0) continue;
    for (double bound : {-h[j], h[j]}) {
      const double s = (bound - al[j]) / dl[j];
      if (s > 0.0 && s < 1.0) knots[nk++] = s;
    }
  }
  // Insertion sort: at most 8 values, no library call on a partial range.
  for (int i = 1; i < nk; ++i) {
    const double key = knots[i];
    int j = i - 1;
    for (; j >= 0 && knots[j] > key; --j) knots[j + 1] = knots[j];
    knots[j + 1] = key;
  }

  double best_s = 0.0;
  double best_d2 = std::numeric_limits<double>::infinity();
  const auto eval = [&](double s) {
    const Vec3 pl = al + s * dl;
    const double d2 = (pl - ClampToBox(pl, h)).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_s = s;
    }
  };
  for (int k = 0; k < nk; ++k) eval(knots[k]);
  for (int k = 0; k + 1 < nk; ++k) {
    const double s0 = knots[k], s1 = knots[k + 1];
    if (!(s1 > s0)) continue;
    const double sm = 0.5 * (s0 + s1);
    double A = 0.0, B = 0.0;
    for (int j = 0; j < 3; ++j) {
      const double x = al[j] + sm * dl[j];
      double target;
      if (x < -h[j]) target = -h[j];
      else if (x > h[j]) target = h[j];
      else continue;
      A += dl[j] * dl[j];
      B += dl[j] * (al[j] - target);
    }
    if (A > 0.0) eval(std::clamp(-B / A, s0, s1));
  }
  const Vec3 p = a + best_s * (b - a);
  Witness w = PointBox(p, c, R, h);
  return w;
}

// The 8 vertices of a box, index bit j set means +h_j.
std::array<Vec3, 8> BoxVertices(const Vec3& c, const Mat3& R, const Vec3& h) {
  std::array<Vec3, 8> v;
  for (int i = 0; i < 8; ++i) {
    const Vec3 s((i & 1) ? h[0] : -h[0], (i & 2) ? h[1] : -h[1], (i & 4) ? h[2] : -h[2]);
    v[i] = c + R * s;
  }
  return v;
}

// The 12 edges as vertex index pairs (differing in one bit); their number and
// length are deduced. `const`, not `constexpr`: its entries are then run-time
// values the mutation schema can switch; it is constant-initialized either way.
const std::array kBoxEdges = {
    std::array{0, 1}, std::array{2, 3}, std::array{4, 5}, std::array{6, 7},  // along x
    std::array{0, 2}, std::array{1, 3}, std::array{4, 6}, std::array{5, 7},  // along y
    std::array{0, 4}, std::array{1, 5}, std::array{2, 6}, std::array{3, 7},  // along z
};

// Two boxes: if they meet, an edge of one meets the other (a vertex of their
// intersection lies on an edge of one of them); if not, the closest pair is a
// vertex-face or edge-edge pair, and each such pair lies on an edge of one box
// against the other box. So the minimum over 24 segment-box distances is the
// box-box distance.
Witness BoxBox(const Primitive& A, const Primitive& B) {
  Witness best{A.a, B.a, std::numeric_limits<double>::infinity()};
  const auto va = BoxVertices(A.a, A.R, A.half);
  for (const auto& e : kBoxEdges) {
    const Witness w = SegmentBox(va[e[0]], va[e[1]], B.a, B.R, B.half);
    if (w.d2 < best.d2) best = w;
    if (best.d2 == 0.0) return best;
  }
  const auto vb = BoxVertices(B.a, B.R, B.half);
  for (const auto& e : kBoxEdges) {
    const Witness w = SegmentBox(vb[e[0]], vb[e[1]], A.a, A.R, A.half);
    if (w.d2 < best.d2) best = {w.q, w.p, w.d2};
    if (best.d2 == 0.0) return best;
  }
  return best;
}

// --- Certificate: support functions with rounding magnitudes ----------------

// max_{x in core} n.x and min_{x in core} n.x, and M >= the sum of absolute
// values of every product in them (so that the rounding error of each is at
// most gamma_7 * M; see proofs/distance-bounds.md).
struct Support {
  double max, min, mag;
};

Support SupportOf(const Primitive& p, const Vec3& n) {
  const Vec3 an = n.cwiseAbs();
  switch (p.kind) {
    case CoreKind::kPoint: {
      const double s = n.dot(p.a);
      return {s, s, an.dot(p.a.cwiseAbs())};
    }
    case CoreKind::kSegment: {
      const double s0 = n.dot(p.a), s1 = n.dot(p.b);
      return {std::max(s0, s1), std::min(s0, s1),
              an.dot(p.a.cwiseAbs()) + an.dot(p.b.cwiseAbs())};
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
  // No other kind is made by the factories; should one arrive (a cast, a
  // corrupted record), the support is unbounded, so the lower bound is 0:
  // "may be close", the fail-safe answer.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  return {kInf, -kInf, kInf};
}

// Sum of the magnitudes of every coordinate that defines the core, an upper
// bound of the rounding scale of any point computed on it.
double Scale(const Primitive& p) {
  double s = p.a.cwiseAbs().sum();
  if (p.kind == CoreKind::kSegment) s += p.b.cwiseAbs().sum();
  if (p.kind == CoreKind::kBox) s += (p.R.cwiseAbs() * p.half).sum();
  return s;
}

Witness Search(const Primitive& A, const Primitive& B) {
  using K = CoreKind;
  const auto swap = [](Witness w) { return Witness{w.q, w.p, w.d2}; };
  switch (A.kind) {
    case K::kPoint:
      switch (B.kind) {
        case K::kPoint: return PointPoint(A.a, B.a);
        case K::kSegment: return PointSegment(A.a, B.a, B.b);
        case K::kBox: return PointBox(A.a, B.a, B.R, B.half);
      }
      break;
    case K::kSegment:
      switch (B.kind) {
        case K::kPoint: return swap(PointSegment(B.a, A.a, A.b));
        case K::kSegment: return SegmentSegment(A.a, A.b, B.a, B.b);
        case K::kBox: return SegmentBox(A.a, A.b, B.a, B.R, B.half);
      }
      break;
    case K::kBox:
      switch (B.kind) {
        case K::kPoint: return swap(PointBox(B.a, A.a, A.R, A.half));
        case K::kSegment: return swap(SegmentBox(B.a, B.b, A.a, A.R, A.half));
        case K::kBox: return BoxBox(A, B);
      }
      break;
  }
  return PointPoint(A.a, B.a);
}

}  // namespace

DistanceResult CoreDistance(const Primitive& A, const Primitive& B) noexcept {
  // Canonical order makes the answer exactly symmetric (G1): the same
  // arithmetic runs for (A, B) and (B, A). The key is lexicographic in what
  // can make the two orders differ: the start a, the box's half-extents and
  // rotation, and the radius (two equal cores give one witness, which must
  // be swapped, not returned as it is, when the radii differ). Two things
  // are left out because the answer is symmetric without them: the kind
  // (for two kinds Search calls one function with the same arguments in
  // either order) and the end b (two segments with one start answer that
  // start at distance 0 in either order; a point's and a box's b is its a).
  // unit:"G1 when two primitives differ in one key entry only..." builds a
  // pair for every entry.
  const auto key = [](const Primitive& p) {
    std::array<double, 16> k{};
    k[15] = p.radius;
    for (int i = 0; i < 3; ++i) {
      k[i] = p.a[i];
      k[3 + i] = p.half[i];
    }
    for (int i = 0; i < 9; ++i) k[6 + i] = p.R.data()[i];
    return k;
  };
  if (key(B) < key(A)) {
    DistanceResult r = CoreDistance(B, A);
    std::swap(r.p_WA, r.p_WB);
    return r;
  }

  const Witness w = Search(A, B);
  DistanceResult r;
  r.p_WA = w.p;
  r.p_WB = w.q;
  r.distance = std::sqrt(w.d2);

  // Upper bound: the witnesses are points of A and B up to rounding of at
  // most 16u * scale each; sqrt and the sum add at most 4u relative.
  const double scale = Scale(A) + Scale(B);
  r.upper = r.distance * (1.0 + 8.0 * u) + 32.0 * u * scale + kUnderflowAllowance;

  // Lower bound: support gap along the witness direction.
  if (w.d2 == 0.0) {
    r.lower = 0.0;
  } else {
    const Vec3 n = (w.q - w.p) / r.distance;  // |n| <= 1 + 8u
    const Support sa = SupportOf(A, n);
    const Support sb = SupportOf(B, n);
    const double gap = sb.min - sa.max;
    const double err = 16.0 * u * (sa.mag + sb.mag) + kUnderflowAllowance;
    const double lo = (gap - err) * (1.0 - 16.0 * u);
    r.lower = lo > 0.0 ? std::min(lo, r.distance) : 0.0;
  }
  return r;
}

double Distance(const Primitive& a, const Primitive& b) noexcept {
  return CoreDistance(a, b).distance - a.radius - b.radius;
}

Proximity ProximityOf(const Primitive& a, const Primitive& b, double threshold_m, bool bbox_prefilter) noexcept {
  // The exact sum ra + rb + t is at most the rounded sum times (1 + 4u).
  const double reach = (a.radius + b.radius + threshold_m) * (1.0 + 4.0 * u);
  // Cheap certified rejection first: the conservative bounds are apart by
  // more than the threshold along an axis. The axis gap is a lower bound of
  // the distance; its computed value is within relative u of the exact one.
  if (bbox_prefilter) {
    const Aabb ba = BoundsOf(a), bb = BoundsOf(b);
    const double gap = (ba.lo - bb.hi).cwiseMax(bb.lo - ba.hi).maxCoeff();
    if (gap * (1.0 - 2.0 * u) > threshold_m) return {false, gap};
  }
  const DistanceResult d = CoreDistance(a, b);
  return {d.lower <= reach, d.distance - a.radius - b.radius};
}

bool MayBeWithin(const Primitive& a, const Primitive& b, double threshold_m, bool bbox_prefilter) noexcept {
  return ProximityOf(a, b, threshold_m, bbox_prefilter).may_be_within;
}

double Displacement(const Primitive& from, const Primitive& to) noexcept {
  // Rounding of the norms and vertices is below 1e-12 relative; the guard
  // that uses this value keeps a relative margin for it.
  return CoreDisplacement(from, to) + std::abs(to.radius - from.radius);
}

double CoreDisplacement(const Primitive& from, const Primitive& to) noexcept {
  if (from.kind != to.kind) return std::numeric_limits<double>::infinity();
  double core = 0.0;
  switch (from.kind) {
    case CoreKind::kPoint: core = (to.a - from.a).norm(); break;
    case CoreKind::kSegment: core = std::max((to.a - from.a).norm(), (to.b - from.b).norm()); break;
    case CoreKind::kBox: {
      const auto vf = BoxVertices(from.a, from.R, from.half);
      const auto vt = BoxVertices(to.a, to.R, to.half);
      for (int i = 0; i < 8; ++i) core = std::max(core, (vt[i] - vf[i]).norm());
      break;
    }
  }
  return core;
}

bool MayIntersectCell(const Primitive& p, const Cell& cell, bool bbox_prefilter) noexcept {
  if (bbox_prefilter) {
    const Aabb bp = BoundsOf(p);
    const Vec3 chi = cell.hi();
    if ((bp.hi.array() < cell.lo.array()).any() || (bp.lo.array() > chi.array()).any()) {
      return false;  // conservative bounds miss the closed cell
    }
    if (AabbInsideCell(bp, cell)) return true;
  }
  // Exact early accept: a stored core vertex (point, segment end, box centre)
  // inside the closed cell is a core point in it, at distance 0 <= r. The
  // comparisons are exact (dyadic cell faces), and the certified test below
  // would answer the same.
  const Vec3 hi = cell.hi();
  const auto inside = [&](const Vec3& q) {
    return (q.array() >= cell.lo.array()).all() && (q.array() <= hi.array()).all();
  };
  if (inside(p.a) || (p.kind == CoreKind::kSegment && inside(p.b))) return true;
  // Cheap decisions for a sphere or capsule against the axis-aligned cell.
  // Each has a margin (relative 1e-9 on r^2, or 1e-9 m) that dwarfs its
  // rounding (coordinates of a few metres, errors near 1e-15 m), so each is
  // certain: an accept is a meet, a reject a miss, of the exact geometry.
  // (Where the certified lower bound below is loose, near touching, a cheap
  // reject is the sharper answer.) On the paper's tasks they decide all but
  // about 0.1 % of the cell tests.
  const auto to_cell2 = [&](const Vec3& q) { return (q - q.cwiseMax(cell.lo).cwiseMin(hi)).squaredNorm(); };
  const double r2_in = p.radius * p.radius * (1.0 - 1e-9);
  if (p.kind == CoreKind::kPoint) {
    const double d2 = to_cell2(p.a);
    if (d2 <= r2_in) return true;
    const double r_out = p.radius * (1.0 + 1e-9) + 1e-9;
    if (d2 > r_out * r_out) return false;
  }
  if (p.kind == CoreKind::kSegment) {
    //  - an end of the core within r of the cell: the capsule holds the cell
    //    point nearest to it -> meets;
    if (to_cell2(p.a) <= r2_in || to_cell2(p.b) <= r2_in) return true;
    const double h = 0.5 * cell.edge;
    const Vec3 c = cell.lo + Vec3::Constant(h);
    const Vec3 dir = p.b - p.a, w = c - p.a;
    const double dd = dir.squaredNorm();
    if (dd > 0) {
      constexpr double kMargin = 1e-9;
      const double t = std::clamp(w.dot(dir) / dd, 0.0, 1.0);
      const Vec3 q = p.a + t * dir;  // the core point nearest the centre
      const double dc = (c - q).norm();
      //  - beyond r + h sqrt(3) from the centre: the cell lies in the
      //    circumscribed ball -> not;
      if (dc > p.radius + h * 1.7320508075688772 + kMargin) return false;
      //  - the core point nearest the centre within r of the cell -> meets;
      if (to_cell2(q) <= r2_in) return true;
      //  - a separating axis among core x face normal (the face normals
      //    themselves are the bounding-box test) -> not.
      for (int k = 0; k < 3; ++k) {
        const Vec3 nk = dir.cross(Vec3::Unit(k));  // exactly (0, d_z, -d_y), (-d_z, 0, d_x), (d_y, -d_x, 0)
        const double len = nk.norm();
        if (len == 0) continue;
        const double reach = h * nk.cwiseAbs().sum() + p.radius * len;  // cell and capsule half-widths along nk
        if (std::abs(nk.dot(w)) > reach + kMargin * len) return false;
      }
    }
  }
  const DistanceResult d = CoreDistance(p, CellAsBox(cell));
  return d.lower <= p.radius * (1.0 + 2.0 * u);
}

}  // namespace octoguard
