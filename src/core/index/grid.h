// The paper's grid rival (Section V): a fixed G x G x G array of cells, each
// with its object list, updated like the octree but with the 26 surrounding
// cells as neighbours and no splitting or merging.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "membership.h"
#include "table.h"

namespace octoguard::detail {

class Grid {
 public:
  /// cell_edge must be dyadic with few bits so that every boundary is exact.
  void Init(Table* table, const Vec3& origin, double cell_edge, int g, int reserve_entries, int reserve_prims,
            int entry_budget = 0);
  void EnsurePrims(int n);
  void Insert(std::int32_t id);
  void Remove(std::int32_t id);
  /// The 26-neighbour update; the shape moved by at most one cell edge.
  void Update(std::int32_t id);
  [[nodiscard]] const Membership& links() const { return m_; }
  [[nodiscard]] Cell CellOf(std::int32_t c) const;
  [[nodiscard]] int NumCells() const { return g_ * g_ * g_; }
  [[nodiscard]] double cell_edge() const { return e_; }
  [[nodiscard]] bool Validate(std::string* why) const;

 private:
  std::int32_t Index(int i, int j, int k) const { return (k * g_ + j) * g_ + i; }
  bool Meets(std::int32_t id, std::int32_t c) { return detail::Meets(*t_, id, CellOf(c)); }
  void Add(std::int32_t c, std::int32_t id);

  Table* t_ = nullptr;
  Membership m_;
  Vec3 origin_ = Vec3::Zero();
  double e_ = 1.0;
  int g_ = 1;
  std::vector<std::uint64_t> last_check_;
  std::uint64_t check_no_ = 0;
  std::vector<std::int32_t> left_;
};

}  // namespace octoguard::detail
