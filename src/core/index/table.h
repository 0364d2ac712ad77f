// The primitive table shared by every strategy: extended shapes, bounds and
// per-step marks, addressed by PrimId.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "octoguard/core/geometry.h"
#include "octoguard/core/index.h"

namespace octoguard::detail {

/// The fields the pair search reads for every candidate come first, within
/// one 64-byte cache line; the shape follows.
struct PrimRecord {
  Aabb box;               ///< conservative bounds of `shape`
  std::uint64_t moved_step = 0;    ///< step in which it last moved (changed)
  std::uint64_t tested_mark = 0;   ///< redundant-test elimination
  bool moving = false;
  bool active = false;    ///< false once removed
  std::uint64_t count_mark = 0;    ///< distinct counting (merges, validation)
  std::uint64_t listed_step = 0;   ///< step in which it was last listed in the moves
  double input_radius = -1;        ///< the unextended radius last inflated...
  double inflated_radius = 0;      ///< ...and its inflation (Primitive::Inflated), reused while it is the same
  /// The membership budget ran out while this primitive was being located:
  /// its location links are incomplete, so the pair search tests it against
  /// everything (the naive fallback) until a full re-insertion succeeds.
  bool overflow = false;
  std::int32_t slot = 0;           ///< scratch: position in a member list (merges)
  Primitive shape;        ///< extended shape (moving: + buffer)
  /// The membership shape: what the structure's cell tests, split rule and
  /// update read. For a moving primitive of the octree with a margin
  /// (Optimizations::fat_margin_edges) the axis-aligned box `fat_box`: the
  /// bounds of `shape` when it was last refitted, widened by the margin on
  /// every side (`box_member`; `fat` is that box as a primitive, enclosing
  /// it). Else `shape` itself, with `fat_box` its bounds (a static
  /// primitive, and every strategy but the octree). It contains `shape`
  /// after every step (X2), so the leaves that hold it hold every leaf
  /// `shape` meets: the pair search stays complete, the narrow phase reads
  /// `shape` and `box`, and a move that stays inside costs no update.
  Primitive fat;
  Aabb fat_box;           ///< the membership box (box_member), else conservative bounds of `fat`
  bool box_member = false;  ///< the membership shape is the box `fat_box`: cell tests are box overlaps
};

struct Table {
  std::vector<PrimRecord> prims;
  Counters* counters = nullptr;  ///< the current step's counters
  Optimizations opt;
  bool planted_skip_diagonal = false;  ///< IndexConfig::planted_skip_diagonal_neighbours (test-only)
  /// The primitives with overflow set (capacity reserved for every primitive).
  std::vector<std::int32_t> overflowed;
  void MarkOverflow(std::int32_t id) {
    if (prims[id].overflow) return;
    prims[id].overflow = true;
    if (overflowed.size() == overflowed.capacity()) ++counters->capacity_growths;
    overflowed.push_back(id);
  }
};

/// The cell test with the bounding-box prefilter as configured (uncounted).
/// Sets *rejected when the bounding boxes decided "outside".
/// The structure's cell tests read the membership shape (`fat`).
inline bool MeetsQuiet(const PrimRecord& r, const Cell& cell, bool prefilter, bool* rejected = nullptr) {
  if (r.box_member) {  // the closed box against the closed cell: exact (no rounding in the comparisons), no prefilter
    const Vec3 hi = cell.hi();
    return (r.fat_box.hi.array() >= cell.lo.array()).all() && (r.fat_box.lo.array() <= hi.array()).all();
  }
  if (prefilter) {
    const Vec3 hi = cell.hi();
    if ((r.fat_box.hi.array() < cell.lo.array()).any() || (r.fat_box.lo.array() > hi.array()).any()) {
      if (rejected) *rejected = true;
      return false;
    }
    if (AabbInsideCell(r.fat_box, cell)) return true;
  }
  return MayIntersectCell(r.fat, cell, false);
}

/// The cell test, counted.
inline bool Meets(const Table& t, std::int32_t id, const Cell& cell) {
  ++t.counters->prim_node_tests;
  bool rejected = false;
  const bool meets = MeetsQuiet(t.prims[id], cell, t.opt.bbox_prefilter, &rejected);
  if (rejected) ++t.counters->bbox_rejections;
  return meets;
}

/// Certainly meets (used by Validate only): the certified upper bound of the
/// core-to-cell distance is within the radius.
inline bool CertainlyMeets(const PrimRecord& r, const Cell& cell) {
  const Vec3 hi = cell.hi();
  if ((r.fat_box.hi.array() < cell.lo.array()).any() || (r.fat_box.lo.array() > hi.array()).any()) return false;
  if (r.box_member) return true;  // the membership box meets the closed cell
  return CoreDistance(r.fat, CellAsBox(cell)).upper <= r.fat.radius;
}

/// A neighbour direction, each component -1, 0 or +1. A std::array, not a
/// C array: an index past its end aborts under _GLIBCXX_ASSERTIONS (the
/// mutation build's flags) instead of reading what lies beyond.
using Dir = std::array<int, 3>;

/// Strictly inside the open cell: then the primitive meets no other closed cell.
inline bool StrictlyInside(const Aabb& box, const Cell& cell) {
  return (box.lo.array() > cell.lo.array()).all() && (box.hi.array() < cell.hi().array()).all();
}

/// Calls f(d) for the neighbour directions d (components -1, 0, +1) in a
/// fixed order (z, then y, then x, each from -1 to +1): all 26, or with the
/// direction filter only those the box reaches across the cell's boundary
/// towards (per axis: -1 if it reaches the low face, +1 the high face). A
/// neighbour beyond a boundary can only be met if the box reaches it;
/// enumerating the reached directions spares testing the other ones.
template <typename F>
void ForEachReachedDirection(const Aabb& box, const Cell& cell, bool filter, F&& f) {
  int from[3] = {-1, -1, -1}, to[3] = {1, 1, 1};
  if (filter) {
    const Vec3 hi = cell.hi();
    for (int k = 0; k < 3; ++k) {
      from[k] = box.lo[k] <= cell.lo[k] ? -1 : 0;
      to[k] = box.hi[k] >= hi[k] ? 1 : 0;
    }
  }
  for (int z = from[2]; z <= to[2]; ++z)
    for (int y = from[1]; y <= to[1]; ++y)
      for (int x = from[0]; x <= to[0]; ++x) {
        if (x == 0 && y == 0 && z == 0) continue;
        const Dir d{x, y, z};
        f(d);
      }
}

}  // namespace octoguard::detail
