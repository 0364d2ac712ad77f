// The paper's region octree, counted rather than stored (Section V): split a
// cell until it is empty, full (inside one primitive) or at the resolution.
#include <cstdint>
#include <vector>

#include "octoguard/core/index.h"

namespace octoguard {
namespace {

bool PointInside(const Vec3& p, const Primitive& prim) {
  const Primitive pt = Primitive::Sphere(p, 0).value();
  return CoreDistance(pt, prim).distance <= prim.radius;
}

bool CellInside(const Cell& c, const Primitive& prim) {
  // Primitives are convex: the cell is inside when its eight corners are.
  for (int i = 0; i < 8; ++i) {
    const Vec3 corner = c.lo + c.edge * Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    if (!PointInside(corner, prim)) return false;
  }
  return true;
}

std::int64_t Count(std::span<const Primitive> prims, const std::vector<int>& cand, const Cell& cell,
                   double resolution) {
  std::vector<int> here;
  for (int i : cand)
    if (MayIntersectCell(prims[i], cell)) here.push_back(i);
  if (here.empty()) return 1;  // empty leaf
  for (int i : here)
    if (CellInside(cell, prims[i])) return 1;  // full leaf
  if (cell.edge <= resolution) return 1;  // mixed leaf at the resolution
  std::int64_t n = 0;
  const double h = 0.5 * cell.edge;
  for (int c = 0; c < 8; ++c)
    n += Count(prims, here, Cell{cell.lo + h * Vec3(c & 1, (c >> 1) & 1, (c >> 2) & 1), h}, resolution);
  return n;
}

}  // namespace

std::int64_t RegionOctreeLeafCount(std::span<const Primitive> primitives, const Vec3& origin_m, double root_edge_m,
                                   double resolution_m) {
  std::vector<int> all(primitives.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  return Count(primitives, all, Cell{origin_m, root_edge_m}, resolution_m);
}

}  // namespace octoguard
