// Swept-sphere primitives (paper: cylspheres, rectangular solids, spheres) and
// their conservative proximity tests.
//
// Every primitive is a CORE swept by a sphere of radius r >= 0:
//   sphere  = point core,
//   capsule = segment core (the paper's cylsphere),
//   box     = parallelepiped core {c + R u : |u_j| <= h_j} (r = 0 for the
//             paper's rectangular solid; r > 0 is a rounded box, which is what
//             a box becomes when it is extended by a safety buffer).
// Units: metres. All points are in one frame, the world W, unless named.
//
// The distance between two primitives is the distance between their cores
// minus both radii. Distances are never negative at core level: overlapping
// cores have core distance 0.
//
// Contracts (numbered; each has a property test with the number in its name,
// see properties/geometry_properties.cpp and proofs/distance-bounds.md):
//   G1  CoreDistance is symmetric: swapping a and b swaps the witnesses and
//       gives the same interval.
//   G2  lower <= exact core distance <= upper (certified, rounding included).
//   G3  0 <= lower <= distance <= upper.
//   G4  Invariant under a rigid motion of both primitives (within the band).
//   G5  A zero-length capsule is a sphere; a box with two zero half-extents
//       is a segment.
//   G6  MayBeWithin never answers false when the exact distance is <= the
//       threshold (conservative), and answers true only if the exact distance
//       is <= threshold + (upper - lower).
//   G7  MayIntersectCell never answers false when the primitive meets the
//       cell (conservative); AabbInsideCell answers true only when the
//       primitive is wholly inside the cell.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "octoguard/core/result.h"

namespace octoguard {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Unit roundoff of IEEE double (2^-53).
inline constexpr double kUnitRoundoff = 1.1102230246251565e-16;

enum class CoreKind : std::uint8_t { kPoint = 0, kSegment = 1, kBox = 2 };

/// A rotation matrix: finite, orthonormal to 1e-9 (every entry of
/// R^T R - I at most 1e-9 in magnitude) and of determinant > 0.
[[nodiscard]] bool IsRotation(const Mat3& R) noexcept;

const char* ToString(CoreKind kind) noexcept;

/// A swept-sphere primitive in the world frame W.
///
/// Create one with the factory functions, which reject NaN, infinities,
/// negative radii and extents, and a rotation that is not a rotation.
/// The fields are public so that the per-cycle path can move a primitive
/// without re-validating (the monitor validates its inputs instead); code
/// that writes them directly takes over the factory's preconditions.
struct Primitive {
  CoreKind kind = CoreKind::kPoint;
  Vec3 a = Vec3::Zero();       ///< point; segment start; box centre (p_WC)
  Vec3 b = Vec3::Zero();       ///< segment end (equal to a for point and box)
  Mat3 R = Mat3::Identity();   ///< R_WB: box orientation (identity otherwise)
  Vec3 half = Vec3::Zero();    ///< box half-extents, metres (zero otherwise)
  double radius = 0.0;         ///< sweep radius, metres

  static Result<Primitive> Sphere(const Vec3& p_W_centre, double radius_m);
  static Result<Primitive> Capsule(const Vec3& p_W_a, const Vec3& p_W_b,
                                   double radius_m);
  static Result<Primitive> Box(const Vec3& p_W_centre, const Mat3& R_WB,
                               const Vec3& half_extents_m,
                               double radius_m = 0.0);

  /// The same core with radius + buffer, rounded up so the result contains
  /// the exactly extended primitive. @pre buffer_m >= 0 and finite.
  [[nodiscard]] Primitive Inflated(double buffer_m) const noexcept;

  /// Checks the factory preconditions; used by Validate() and tests.
  [[nodiscard]] bool IsWellFormed() const noexcept;
};

/// Axis-aligned bounding box in W.
struct Aabb {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();
  [[nodiscard]] bool Overlaps(const Aabb& o) const noexcept {
    return (lo.array() <= o.hi.array()).all() &&
           (o.lo.array() <= hi.array()).all();
  }
};

/// An axis-aligned cube (an octree node): [lo, lo + edge]^3.
/// @pre lo and lo + edge are exactly representable (dyadic), as the octree
/// guarantees; then every boundary comparison below is exact.
struct Cell {
  Vec3 lo = Vec3::Zero();
  double edge = 1.0;
  [[nodiscard]] Vec3 hi() const noexcept {
    return lo + Vec3::Constant(edge);
  }
};

/// Conservative bounds of the whole primitive (core and radius): the exact
/// primitive lies inside, rounding included.
[[nodiscard]] Aabb BoundsOf(const Primitive& p) noexcept;

/// The distance between the cores of a and b, as a certified interval with
/// the witness points that realize `distance`.
struct DistanceResult {
  double distance = 0.0;  ///< |p_WA - p_WB| as computed, >= 0
  double lower = 0.0;     ///< exact core distance >= lower (certified)
  double upper = 0.0;     ///< exact core distance <= upper (certified)
  Vec3 p_WA = Vec3::Zero();  ///< witness on a's core
  Vec3 p_WB = Vec3::Zero();  ///< witness on b's core
};

[[nodiscard]] DistanceResult CoreDistance(const Primitive& a,
                                          const Primitive& b) noexcept;

/// Signed-by-radius distance: core distance minus both radii (negative when
/// the swept volumes overlap). An estimate; use MayBeWithin to decide.
[[nodiscard]] double Distance(const Primitive& a, const Primitive& b) noexcept;

/// Conservative proximity: false only if the exact distance between the
/// primitives is certainly greater than threshold_m (G6).
/// @pre threshold_m >= 0 and finite.
/// With bbox_prefilter false the bounding-box shortcut is skipped (same
/// answer, more work: for the benchmarks' ablation).
[[nodiscard]] bool MayBeWithin(const Primitive& a, const Primitive& b,
                               double threshold_m, bool bbox_prefilter = true) noexcept;

/// MayBeWithin's answer together with the estimated distance between the
/// primitives (core distance minus both radii), from one distance query.
struct Proximity {
  bool may_be_within = false;
  double distance_m = 0.0;
};
[[nodiscard]] Proximity ProximityOf(const Primitive& a, const Primitive& b, double threshold_m,
                                    bool bbox_prefilter = true) noexcept;

/// How far any point of `to` can be from its corresponding point of `from`
/// (same core parameters, the affine correspondence of a rigid or scaled
/// motion): the largest displacement of a core vertex plus the change of
/// radius. Infinite when the kinds differ. By convexity of the displacement
/// norm over an affine map, the vertices bound every point (see
/// proofs/octree-completeness.md).
[[nodiscard]] double Displacement(const Primitive& from, const Primitive& to) noexcept;
/// The core part of Displacement: the largest displacement of a core vertex
/// (every point of `to`'s core is within it of `from`'s core). Infinite
/// when the kinds differ. Its rounding is that of Displacement.
[[nodiscard]] double CoreDisplacement(const Primitive& from, const Primitive& to) noexcept;
/// The rounding of `Displacement` for shapes whose coordinates are at most L
/// in magnitude: at most 1e-15 of the value plus kDisplacementAbsError * L
/// (64 units of 2^-53: the box vertices are rounded absolutely, and the
/// roundings of two poses do not cancel). Checked by unit:A-DISP ...; used by
/// the speed guard (GuardBound, proofs/guard_margin.smt2).
inline constexpr double kDisplacementAbsError = 64.0 * 0x1p-53;

/// Conservative primitive-versus-cell test: false only if the primitive
/// (core swept by its radius) certainly does not meet the closed cell (G7).
[[nodiscard]] bool MayIntersectCell(const Primitive& p, const Cell& cell,
                                    bool bbox_prefilter = true) noexcept;

/// Quick test used by the update: is the box wholly inside the closed cell?
[[nodiscard]] bool AabbInsideCell(const Aabb& box, const Cell& cell) noexcept;

/// The cell as a box primitive (radius 0), exact for a dyadic cell.
[[nodiscard]] Primitive CellAsBox(const Cell& cell) noexcept;

}  // namespace octoguard
