// The uniform grid rival: see grid.h.
#include "grid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace octoguard::detail {

void Grid::Init(Table* table, const Vec3& origin, double cell_edge, int g, int reserve_entries, int reserve_prims,
                int entry_budget) {
  t_ = table;
  origin_ = origin;
  e_ = cell_edge;
  g_ = g;
  m_.Reserve(NumCells(), reserve_prims, reserve_entries);
  m_.SetBudget(entry_budget);
  m_.EnsureContainers(NumCells());
  last_check_.assign(NumCells(), 0);
  left_.reserve(1024);
}

void Grid::EnsurePrims(int n) {
  if (m_.EnsurePrims(n)) ++t_->counters->capacity_growths;
}

Cell Grid::CellOf(std::int32_t c) const {
  const int i = c % g_, j = (c / g_) % g_, k = c / (g_ * g_);
  return Cell{origin_ + Vec3(i * e_, j * e_, k * e_), e_};  // exact: few-bit dyadic products
}

void Grid::Add(std::int32_t c, std::int32_t id) {
  bool grew = false;
  if (m_.Add(c, id, &grew) == kNull) t_->MarkOverflow(id);
  if (grew) ++t_->counters->capacity_growths;
}

void Grid::Insert(std::int32_t id) {
  // Every cell the bounds overlap; each is then decided by the cell test.
  // A boundary origin + k e is an exact double, and rounding is monotone, so
  // a bound at or above it gives a computed quotient >= k: the upper index
  // is never too low. A bound just below it can round up to k, so the lower
  // index is widened by one cell (tests/index_test.cpp, "grid: a primitive
  // is in every cell it meets ...").
  const Aabb& box = t_->prims[id].fat_box;
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const double l = std::floor((box.lo[a] - origin_[a]) / e_) - 1;
    const double h = std::floor((box.hi[a] - origin_[a]) / e_);
    lo[a] = static_cast<int>(std::clamp(l, 0.0, double(g_ - 1)));
    hi[a] = static_cast<int>(std::clamp(h, 0.0, double(g_ - 1)));
  }
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i)
        if (Meets(id, Index(i, j, k))) Add(Index(i, j, k), id);
}

void Grid::Remove(std::int32_t id) {
  for (std::int32_t e = m_.FirstOf(id); e != kNull;) {
    const std::int32_t next = m_.At(e).next_p;
    m_.Erase(e);
    e = next;
  }
}

void Grid::Update(std::int32_t id) {
  ++check_no_;
  const int old = m_.CountOf(id);
  if (old == 0) {
    Insert(id);
    return;
  }
  const PrimRecord& rec = t_->prims[id];
  const Optimizations& opt = t_->opt;
  std::int32_t e = m_.FirstOf(id);
  for (int n = 0; n < old; ++n, e = m_.At(e).next_p) last_check_[m_.At(e).container] = check_no_;
  left_.clear();
  e = m_.FirstOf(id);
  for (int n = 0; n < old; ++n) {
    const std::int32_t next = m_.At(e).next_p;
    const std::int32_t c = m_.At(e).container;
    const Cell cell = CellOf(c);
    if (!(opt.inside_node_check && StrictlyInside(rec.fat_box, cell))) {
      const int i = c % g_, j = (c / g_) % g_, k = c / (g_ * g_);
      ForEachReachedDirection(rec.fat_box, cell, opt.direction_filter, [&](const Dir& d) {
        const int ni = i + d[0], nj = j + d[1], nk = k + d[2];
        if (ni < 0 || nj < 0 || nk < 0 || ni >= g_ || nj >= g_ || nk >= g_) return;
        ++t_->counters->neighbours;
        const std::int32_t nb = Index(ni, nj, nk);
        if (last_check_[nb] == check_no_) return;
        last_check_[nb] = check_no_;
        if (Meets(id, nb)) Add(nb, id);
      });
    }
    if (!Meets(id, c)) {
      if (left_.size() == left_.capacity()) ++t_->counters->capacity_growths;
      left_.push_back(e);
    }
    e = next;
  }
  for (const std::int32_t x : left_) m_.Erase(x);
}

bool Grid::Validate(std::string* why) const {
  const int np = static_cast<int>(t_->prims.size());
  std::vector<char> in(np);
  for (int c = 0; c < NumCells(); ++c) {
    std::fill(in.begin(), in.end(), 0);
    for (std::int32_t e = m_.FirstIn(c); e != kNull; e = m_.At(e).next_c) {
      const int p = m_.At(e).prim;
      if (in[p] || !t_->prims[p].active || !MeetsQuiet(t_->prims[p], CellOf(c), t_->opt.bbox_prefilter)) {
        if (why) *why = "grid cell " + std::to_string(c) + " holds primitive " + std::to_string(p) + " wrongly";
        return false;
      }
      in[p] = 1;
    }
    for (int p = 0; p < np; ++p) {
      if (t_->prims[p].active && !t_->prims[p].overflow && !in[p] && CertainlyMeets(t_->prims[p], CellOf(c))) {
        if (why) *why = "primitive " + std::to_string(p) + " meets grid cell " + std::to_string(c) + " but is not in it";
        return false;
      }
    }
  }
  return true;
}

}  // namespace octoguard::detail
