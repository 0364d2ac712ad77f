// The N-objects octree: see octree.h and docs/architecture.md.
#include "octree.h"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <limits>

namespace octoguard::detail {

// Exact volumes in minimum cells (GCC and clang on 64-bit targets).
__extension__ typedef unsigned __int128 Uint128;
namespace {

void Note(std::string* why, const char* fmt, long a, long b) {
  if (why && why->empty()) {
    char buf[200];
    std::snprintf(buf, sizeof buf, fmt, a, b);
    *why = buf;
  }
}

}  // namespace

void Octree::Init(Table* table, const Vec3& origin, double root_edge, int max_depth, int n, int reserve_nodes,
                  int reserve_entries, int reserve_prims, int node_budget, int entry_budget) {
  t_ = table;
  node_budget_ = node_budget;
  m_.SetBudget(entry_budget);
  max_depth_ = max_depth;
  origin_ = origin;
  min_edge_ = std::ldexp(root_edge, -max_depth);
  n_ = n;
  ReserveTouched(nodes_, static_cast<std::size_t>(reserve_nodes) + 8);
  m_.Reserve(reserve_nodes + 8, reserve_prims, reserve_entries);
  left_.reserve(1024);
  touched_.reserve(1024);
  members_.reserve(static_cast<std::size_t>(reserve_prims) + 8);
  masks_.reserve(static_cast<std::size_t>(reserve_prims) + 8);
  // Each slot is queued at most once (Node::pending), and the pool never
  // holds more slots than the budget (or, unbudgeted, the reservation, past
  // which a growth of the ring is counted).
  queue_.assign(static_cast<std::size_t>(std::max(node_budget, reserve_nodes + 8)) + 1, kNull);
  Node root;
  root.lo = origin;
  root.edge = root_edge;
  root.in_use = true;
  root_ = root;
  Clear();
}

void Octree::EnsurePrims(int n) {
  if (m_.EnsurePrims(n)) ++t_->counters->capacity_growths;
}

void Octree::Clear() {
  nodes_.clear();
  free_block_ = kNull;
  blocks_in_use_ = 0;
  saturated_ = false;
  queue_head_ = 0;
  queue_count_ = 0;
  m_.ClearAll();
  for (PrimRecord& r : t_->prims) r.overflow = false;
  t_->overflowed.clear();
  nodes_.push_back(root_);
  m_.EnsureContainers(1);
}

std::int32_t Octree::AllocBlock() {
  if (free_block_ != kNull) {
    const std::int32_t first = free_block_;
    free_block_ = nodes_[first].parent;  // the free list runs through `parent`
    ++blocks_in_use_;
    return first;
  }
  if (node_budget_ > 0 && static_cast<std::int64_t>(nodes_.size()) + 8 > node_budget_) return kNull;
  if (nodes_.size() + 8 > nodes_.capacity()) ++t_->counters->capacity_growths;
  const auto first = static_cast<std::int32_t>(nodes_.size());
  nodes_.resize(nodes_.size() + 8);
  ++blocks_in_use_;
  if (m_.EnsureContainers(static_cast<int>(nodes_.size()))) ++t_->counters->capacity_growths;
  return first;
}

void Octree::FreeBlock(std::int32_t first) {
  for (int c = 0; c < 8; ++c) nodes_[first + c].in_use = false;
  --blocks_in_use_;
  nodes_[first].parent = free_block_;
  free_block_ = first;
}

bool Octree::Split(std::int32_t node) {
  const std::int32_t first = AllocBlock();
  if (first == kNull) return false;
  const Node p = nodes_[node];
  const double half = 0.5 * p.edge;  // exact: halving a dyadic
  for (int c = 0; c < 8; ++c) {
    Node& ch = nodes_[first + c];
    const int bx = c & 1, by = (c >> 1) & 1, bz = (c >> 2) & 1;
    const bool pending = ch.pending;
    ch = Node{};
    ch.pending = pending;  // a reused slot still in the queue stays there once
    ch.lo = p.lo + Vec3(bx * half, by * half, bz * half);  // exact for dyadic cells
    ch.edge = half;
    ch.parent = node;
    ch.ix = 2 * p.ix + bx;
    ch.iy = 2 * p.iy + by;
    ch.iz = 2 * p.iz + bz;
    ch.depth = static_cast<std::uint8_t>(p.depth + 1);
    ch.child_no = static_cast<std::uint8_t>(c);
    ch.in_use = true;
  }
  nodes_[node].first_child = first;
  nodes_[node].dense = false;
  ++t_->counters->splits;
  return true;
}

// The split rule's two scratch lists grow together; each growth is on the
// counted slow path (X6), so neither allocates unseen.
void Octree::PushMember(std::int32_t prim, std::uint8_t mask) {
  if (members_.size() == members_.capacity()) ++t_->counters->capacity_growths;
  if (masks_.size() == masks_.capacity()) ++t_->counters->capacity_growths;
  members_.push_back(prim);
  masks_.push_back(mask);
}

void Octree::EraseEntry(std::int32_t e) {
  ++t_->counters->membership_changes;
  m_.Erase(e);
}

void Octree::AddToLeaf(std::int32_t node, std::int32_t id) {
  ++t_->counters->membership_changes;
  bool grew = false;
  if (m_.Add(node, id, &grew) == kNull) t_->MarkOverflow(id);  // budget used up: the naive fallback
  if (grew) ++t_->counters->capacity_growths;
}

void Octree::AddAndRefine(std::int32_t node, std::int32_t id) {
  AddToLeaf(node, id);
  const Node& n = nodes_[node];
  const int count = m_.CountIn(node);
  if (count > n_ && !AtMinSize(n)) {
    if (!defer_) Refine(node);
    else if (!n.dense || count > n.dense_count) Enqueue(node, true, false);
  }
}

void Octree::Enqueue(std::int32_t node, bool split, bool merge) {
  Node& n = nodes_[node];
  n.want_split = n.want_split || split;
  n.want_merge = n.want_merge || merge;
  if (n.pending) return;
  const int cap = static_cast<int>(queue_.size());
  if (queue_count_ == cap) {  // unbudgeted pool grown past its reservation: make the decision now
    ++t_->counters->capacity_growths;
    n.want_split = n.want_merge = false;
    if (m_.CountIn(node) > n_) Refine(node);
    else TryMergeUpFrom(node);  // not MembersLeft: in deferred mode it would queue again
    return;
  }
  n.pending = true;
  queue_[static_cast<std::size_t>((queue_head_ + queue_count_) % cap)] = node;
  ++queue_count_;
}

void Octree::MembersLeft(std::int32_t leaf) {
  if (defer_) Enqueue(leaf, false, true);
  else TryMergeUpFrom(leaf);
}

int Octree::Restructure(int allowance) {
  int made = 0;
  const int cap = static_cast<int>(queue_.size());
  while (made < allowance && queue_count_ > 0) {
    const std::int32_t node = queue_[static_cast<std::size_t>(queue_head_)];
    queue_head_ = (queue_head_ + 1) % cap;
    --queue_count_;
    ++t_->counters->queue_pops;
    Node& n = nodes_[node];
    const bool split = n.want_split, merge = n.want_merge;
    n.pending = n.want_split = n.want_merge = false;
    if (!n.in_use || n.IsSplit()) continue;  // stale: freed, or split since
    if (split && m_.CountIn(node) > n_ && !AtMinSize(n)) {
      ++made;
      Refine(node);
    } else if (merge || m_.CountIn(node) <= n_) {
      ++made;
      if (m_.CountIn(node) <= n_) n.dense = false;  // at or below N: nothing to keep dense
      const std::int32_t p = MergeOnce(node);
      if (p != kNull) Enqueue(p, false, true);
    }
  }
  return made;
}

void Octree::RestructureAll() {
  while (queue_count_ > 0) Restructure(queue_count_);
}

// The split rule's test: would splitting a leaf (cell `cell`) holding
// members_ (masks_[i]: the children member i meets) separate anything? Yes
//  (a) when two members share no child (a member meeting no child is left
//      out by Refine: it would be in none of them);
//  (b) when the bounds of every member lie inside one and the same child
//      (the decision then belongs to that smaller cell);
//  (c) when two members whose shapes do not overlap (the narrow phase) are
//      both smaller than a child (their bounds' largest extent): a finer
//      level will separate them, and a member meets at most 8 cells per
//      level this large, so (c) adds O(levels) nodes per member.
// No otherwise: every pair shares a child, and each pair overlaps or is as
// large as the children. A split would copy the same set into smaller cells
// (a box on a table, links at a joint, things in near contact).
bool Octree::WouldSplit(const Cell& cell) const {
  const std::size_t k = members_.size();
  if (k < 2) return false;
  bool present[256] = {};
  for (const std::uint8_t m : masks_) present[m] = true;  // never 0: Refine leaves such a member out
  std::uint8_t distinct[256];
  int d = 0;
  for (int m = 1; m < 256; ++m)
    if (present[m]) distinct[d++] = static_cast<std::uint8_t>(m);
  // (d) With Optimizations::split_must_pay (the default), the split must
  // pay: its cost after, summed over the children, below the leaf's cost
  // before. A leaf's cost is W m + s + (m + s)(m + s - 1) / 2 for m moving
  // and s static members: a moving membership is updated every cycle (its
  // neighbour search, its cell tests), a static one is not; each pair is a
  // candidate test (static pairs are never tested, but they are counted, so
  // that the shape around static clutter does not depend on whether a mover
  // is near: no split and merge as an arm passes). Otherwise a large moving
  // primitive among small ones would be copied into every child, down to the
  // minimum edge, for a few pairs saved. A split in which every member meets
  // one and the same child costs nothing (the same sets, one level down) and
  // passes the decision to that child. Rule (b) follows a cluster down
  // whatever the cost.
  std::int64_t child_m[8] = {}, child_s[8] = {};
  std::int64_t km = 0;
  for (std::size_t i = 0; i < k; ++i) {
    const bool moving = t_->prims[members_[i]].moving;
    km += moving ? 1 : 0;
    for (int c = 0; c < 8; ++c)
      if ((masks_[i] >> c) & 1) ++(moving ? child_m : child_s)[c];
  }
  const std::int64_t w = std::max(1, t_->opt.moving_membership_weight);
  const auto cost = [w](std::int64_t m, std::int64_t s) { return w * m + s + (m + s) * (m + s - 1) / 2; };
  std::int64_t after = 0;
  for (int c = 0; c < 8; ++c) after += cost(child_m[c], child_s[c]);
  const bool one_child = d == 1 && std::popcount(distinct[0]) == 1;
  const bool pays = !t_->opt.split_must_pay || one_child || after < cost(km, static_cast<std::int64_t>(k) - km);
  for (int i = 0; i < d; ++i)  // (a)
    for (int j = i + 1; j < d; ++j)
      if ((distinct[i] & distinct[j]) == 0) return pays;
  const double half = 0.5 * cell.edge;
  if (one_child) {  // (b): one child meets all; do their bounds lie inside it?
    const int c = std::countr_zero(distinct[0]);
    const Cell child{cell.lo + Vec3((c & 1) * half, ((c >> 1) & 1) * half, ((c >> 2) & 1) * half), half};
    bool inside = true;
    for (std::size_t i = 0; i < k && inside; ++i) inside = AabbInsideCell(t_->prims[members_[i]].fat_box, child);
    if (inside) return true;
  }
  for (std::size_t i = 0; i < k; ++i) {  // (c)
    const PrimRecord& a = t_->prims[members_[i]];
    if ((a.fat_box.hi - a.fat_box.lo).maxCoeff() > half) continue;
    for (std::size_t j = i + 1; j < k; ++j) {
      const PrimRecord& b = t_->prims[members_[j]];
      if ((b.fat_box.hi - b.fat_box.lo).maxCoeff() > half) continue;
      ++t_->counters->decision_tests;
      if (!a.fat_box.Overlaps(b.fat_box)) return pays;
      if (a.box_member && b.box_member) continue;  // two membership boxes that overlap: their regions overlap
      if (!ProximityOf(a.fat, b.fat, 0.0, true).may_be_within) return pays;
    }
  }
  return false;
}

// SplitRule (docs/architecture.md, proofs/octree-completeness.md): a leaf
// holding more than N primitives is split only when the split separates
// something (WouldSplit). Where they all overlap (consecutive links at a
// joint, a box on a table) a split would only copy the same set into smaller
// cells, down to the minimum edge; such a leaf stays whole and is marked
// dense. Merges use the same test, so a merged leaf would not split again. The split is also refused,
// leaving the leaf dense, when the node or membership budget cannot pay for
// it. Completeness (X3) depends only on every leaf edge being at least the
// minimum edge and on exact membership, never on which leaves are split.
void Octree::Refine(std::int32_t node) {
  if (nodes_[node].IsSplit() || m_.CountIn(node) <= n_ || AtMinSize(nodes_[node])) return;
  members_.clear();
  masks_.clear();
  const Node& nd = nodes_[node];
  const double half = 0.5 * nd.edge;
  std::int64_t need = 0;
  for (std::int32_t e = m_.FirstIn(node); e != kNull; e = m_.At(e).next_c) {
    const std::int32_t p = m_.At(e).prim;
    std::uint8_t mask = 0;
    for (int c = 0; c < 8; ++c) {
      const Cell child{nd.lo + Vec3((c & 1) * half, ((c >> 1) & 1) * half, ((c >> 2) & 1) * half), half};
      if (detail::Meets(*t_, p, child)) mask = static_cast<std::uint8_t>(mask | (1u << c));
    }
    // A member that meets no child: the conservative cell test accepted the
    // leaf within its rounding (a core passing about 1e-9 m outside an edge
    // of a 1e5 m cell), not the geometry. It would be in no child, so it
    // separates nothing and is left out of the decision, as the merge rule,
    // which counts the children's members, leaves it out (the split it used
    // to make left the children holding N or fewer: a mergeable node).
    if (mask == 0) continue;
    PushMember(p, mask);
    need += std::popcount(mask);
  }
  if (static_cast<int>(members_.size()) <= n_ || !WouldSplit(nodes_[node].cell())) {
    nodes_[node].dense = true;
    nodes_[node].dense_count = m_.CountIn(node);
    return;
  }
  // The members leave the leaf (freeing their entries) before they enter the
  // children, so the split needs `need - k` more entries than there are.
  const auto k = static_cast<std::int64_t>(members_.size());
  if (m_.Available() + k < need || !Split(node)) {
    saturated_ = true;
    nodes_[node].dense = true;
    nodes_[node].dense_count = m_.CountIn(node);
    ++t_->counters->budget_refusals;
    return;
  }
  const std::int32_t first = nodes_[node].first_child;
  for (std::int32_t e = m_.FirstIn(node); e != kNull;) {
    const std::int32_t next = m_.At(e).next_c;
    EraseEntry(e);
    e = next;
  }
  for (std::size_t i = 0; i < members_.size(); ++i)
    for (int c = 0; c < 8; ++c)
      if (masks_[i] & (1u << c)) AddToLeaf(first + c, members_[i]);
  // The children are marked visited for the current update: the moving
  // primitive is already in each child it meets (harmless otherwise).
  for (int c = 0; c < 8; ++c) nodes_[first + c].last_check = check_no_;
  for (int c = 0; c < 8; ++c) {
    if (!defer_) Refine(first + c);
    else if (m_.CountIn(first + c) > n_ && !AtMinSize(nodes_[first + c])) Enqueue(first + c, true, false);
  }
}

void Octree::Insert(std::int32_t id) { InsertAt(id, 0); }

// InsertObj (paper): the leaves the primitive meets take it; a leaf that
// then holds more than N is refined (SplitRule).
void Octree::InsertAt(std::int32_t id, std::int32_t node) {
  ++t_->counters->node_visits;
  if (!Meets(id, node)) return;
  if (nodes_[node].IsSplit()) {
    const std::int32_t first = nodes_[node].first_child;
    for (int c = 0; c < 8; ++c) InsertAt(id, first + c);
  } else {
    AddAndRefine(node, id);
  }
}

void Octree::Remove(std::int32_t id) {
  touched_.clear();
  for (std::int32_t e = m_.FirstOf(id); e != kNull;) {
    const std::int32_t next = m_.At(e).next_p;
    if (touched_.size() == touched_.capacity()) ++t_->counters->capacity_growths;
    touched_.push_back(m_.At(e).container);
    EraseEntry(e);
    e = next;
  }
  for (const std::int32_t leaf : touched_) MembersLeft(leaf);
}

// Merge siblings whose union holds no more than N, or whose union the split
// rule would not split (it is then a dense leaf), as far up as it
// goes. The children's entries are freed before the parent's are made, so a
// merge never needs more memberships than there are.
void Octree::TryMergeUpFrom(std::int32_t node) {
  for (std::int32_t cur = node; cur != kNull;) cur = MergeOnce(cur);
}

std::int32_t Octree::MergeOnce(std::int32_t cur) {
  if (!nodes_[cur].in_use || nodes_[cur].parent == kNull) return kNull;
  const std::int32_t p = nodes_[cur].parent;
  const std::int32_t first = nodes_[p].first_child;
  if (first == kNull) return kNull;  // already merged by another walk
  const std::uint64_t mark = ++count_no_;
  members_.clear();
  masks_.clear();
  for (int c = 0; c < 8; ++c) {
    if (nodes_[first + c].IsSplit()) return kNull;  // a sibling subtree first
    for (std::int32_t e = m_.FirstIn(first + c); e != kNull; e = m_.At(e).next_c) {
      const std::int32_t prim = m_.At(e).prim;
      PrimRecord& r = t_->prims[prim];
      if (r.count_mark != mark) {
        r.count_mark = mark;
        r.slot = static_cast<std::int32_t>(members_.size());
        PushMember(prim, 0);
      }
      masks_[r.slot] = static_cast<std::uint8_t>(masks_[r.slot] | (1u << c));
    }
  }
  const bool dense = static_cast<int>(members_.size()) > n_;
  if (dense && WouldSplit(nodes_[p].cell())) return kNull;
  for (int c = 0; c < 8; ++c)
    for (std::int32_t e = m_.FirstIn(first + c); e != kNull;) {
      const std::int32_t next = m_.At(e).next_c;
      EraseEntry(e);
      e = next;
    }
  for (const std::int32_t prim : members_)
    if (Meets(prim, p)) AddToLeaf(p, prim);
  FreeBlock(first);
  nodes_[p].first_child = kNull;
  nodes_[p].dense = dense;
  nodes_[p].dense_count = m_.CountIn(p);
  ++t_->counters->merges;
  return p;
}

// Samet's neighbour finding in integer form: climb to the nearest common
// ancestor of the node and its equal-size neighbour at +d, then descend along
// the neighbour's path, stopping at a leaf. Returns the equal-size neighbour
// (leaf or split) or the larger leaf containing it; kNull outside the root.
std::int32_t Octree::Neighbour(std::int32_t node, const Dir& d) const {
  const Node& n = nodes_[node];
  const std::int64_t size = std::int64_t{1} << n.depth;
  const std::int64_t jx = std::int64_t{n.ix} + d[0], jy = std::int64_t{n.iy} + d[1], jz = std::int64_t{n.iz} + d[2];
  if (jx < 0 || jy < 0 || jz < 0 || jx >= size || jy >= size || jz >= size) return kNull;
  const auto ux = static_cast<std::uint32_t>(jx), uy = static_cast<std::uint32_t>(jy),
             uz = static_cast<std::uint32_t>(jz);
  const std::uint32_t diff = (n.ix ^ ux) | (n.iy ^ uy) | (n.iz ^ uz);
  const int up = std::bit_width(diff);
  std::int32_t cur = node;
  for (int i = 0; i < up; ++i) cur = nodes_[cur].parent;
  t_->counters->node_visits += static_cast<std::uint64_t>(up);
  for (int level = up - 1; level >= 0; --level) {
    if (!nodes_[cur].IsSplit()) break;
    ++t_->counters->node_visits;
    const int c = static_cast<int>(((ux >> level) & 1u) | (((uy >> level) & 1u) << 1) | (((uz >> level) & 1u) << 2));
    cur = nodes_[cur].first_child + c;
  }
  return cur;
}

// UpdateNbr (paper): enter a neighbour the primitive meets; where it is
// split, test its children. Every node tested in one update is marked, split
// or not, so that no node is tested twice (the work bound,
// proofs/work-bound.md); a split node is therefore entered once, and all
// eight of its children are tested (not only those on the face, edge or
// corner shared with the node it was reached from, which a later entry from
// another direction would have needed). Testing more children finds no leaf
// the shape does not meet, and misses none the paper's rule finds.
void Octree::UpdateNbr(std::int32_t id, std::int32_t nbr) {
  ++t_->counters->node_visits;
  nodes_[nbr].last_check = check_no_;
  if (nodes_[nbr].IsSplit()) {
    const std::int32_t first = nodes_[nbr].first_child;
    for (int c = 0; c < 8; ++c) {
      const std::int32_t child = first + c;
      if (nodes_[child].last_check == check_no_) continue;
      if (Meets(id, child)) UpdateNbr(id, child);
      else nodes_[child].last_check = check_no_;
    }
    return;
  }
  AddAndRefine(nbr, id);
}

// UpdateObj (paper), with deletions and merges deferred until every old
// location has been processed, so that no node is freed while it is visited.
void Octree::Update(std::int32_t id) {
  if (check_no_ == std::numeric_limits<std::uint64_t>::max()) {
    // The wrap the paper describes: reset every mark, then count again.
    for (Node& n : nodes_) n.last_check = 0;
    check_no_ = 0;
  }
  ++check_no_;
  const int old = m_.CountOf(id);
  if (old == 0) {  // nowhere before (e.g. it was outside the root): insert
    Insert(id);
    return;
  }
  const PrimRecord& rec = t_->prims[id];
  const Optimizations& opt = t_->opt;
  // Mark the old locations, and find the box U they span. When they tile U
  // exactly (their volumes add up to U's) and the new bounds lie strictly
  // inside U, every leaf the shape meets is an old location (a leaf meeting
  // an interior point of U shares interior points with one of the cells
  // tiling U, so it is that cell): no neighbour search is needed, only the
  // check that each old location is still met. With one location this is
  // the paper's inside-node check. The volumes are counted exactly, in
  // minimum cells (128-bit: up to 2^72 per cell), from the integer positions.
  std::int32_t e = m_.FirstOf(id);
  std::array<std::uint64_t, 3> u_lo{~0ull, ~0ull, ~0ull}, u_hi{0, 0, 0};  // std::array, as Dir
  Uint128 volume = 0;
  for (int i = 0; i < old; ++i, e = m_.At(e).next_p) {
    Node& n = nodes_[m_.At(e).container];
    n.last_check = check_no_;
    const int shift = max_depth_ - n.depth;
    const std::uint64_t size = std::uint64_t{1} << shift;
    const std::array<std::uint64_t, 3> at{std::uint64_t{n.ix} << shift, std::uint64_t{n.iy} << shift, std::uint64_t{n.iz} << shift};
    for (int k = 0; k < 3; ++k) {
      u_lo[k] = std::min(u_lo[k], at[k]);
      u_hi[k] = std::max(u_hi[k], at[k] + size);
    }
    volume += static_cast<Uint128>(size) * size * size;
  }
  bool inside_locations = false;
  if (opt.inside_node_check &&
      volume == static_cast<Uint128>(u_hi[0] - u_lo[0]) * (u_hi[1] - u_lo[1]) * (u_hi[2] - u_lo[2])) {
    inside_locations = true;  // U tiled; are the bounds strictly inside it? (exact: dyadic corners)
    for (int k = 0; k < 3; ++k)
      inside_locations = inside_locations && rec.fat_box.lo[k] > origin_[k] + static_cast<double>(u_lo[k]) * min_edge_ &&
                         rec.fat_box.hi[k] < origin_[k] + static_cast<double>(u_hi[k]) * min_edge_;
  }

  left_.clear();
  e = m_.FirstOf(id);
  for (int i = 0; i < old; ++i) {
    const std::int32_t next = m_.At(e).next_p;  // entries appended meanwhile come after the old ones
    const std::int32_t loc = m_.At(e).container;
    const Cell cell = nodes_[loc].cell();
    if (!inside_locations) {
      ForEachReachedDirection(rec.fat_box, cell, opt.direction_filter, [&](const Dir& d) {
        if (t_->planted_skip_diagonal && (d[0] != 0) + (d[1] != 0) + (d[2] != 0) > 1) return;  // test-only bug
        const std::int32_t nb = Neighbour(loc, d);
        if (nb == kNull) return;
        ++t_->counters->neighbours;
        if (nodes_[nb].last_check == check_no_) return;
        if (Meets(id, nb)) UpdateNbr(id, nb);
        else nodes_[nb].last_check = check_no_;
      });
    }
    if (!Meets(id, loc)) {
      if (left_.size() == left_.capacity()) ++t_->counters->capacity_growths;
      left_.push_back(e);
    }
    e = next;
  }
  if (left_.empty()) return;
  touched_.clear();
  for (const std::int32_t x : left_) {
    if (touched_.size() == touched_.capacity()) ++t_->counters->capacity_growths;
    touched_.push_back(m_.At(x).container);
    EraseEntry(x);
  }
  for (const std::int32_t leaf : touched_) MembersLeft(leaf);
}

bool Octree::Validate(std::string* why) const {
  const auto fail = [&](const char* fmt, long a, long b) {
    Note(why, fmt, a, b);
    return false;
  };
  const int np = static_cast<int>(t_->prims.size());
  if (!nodes_[0].in_use || nodes_[0].parent != kNull)
    return fail("the root is not in use or has a parent (in use %ld, parent %ld)", nodes_[0].in_use ? 1 : 0,
                nodes_[0].parent);
  std::vector<std::uint64_t> seen(np, 0);
  std::uint64_t stamp = 0;
  for (int i = 0; i < static_cast<int>(nodes_.size()); ++i) {
    const Node& n = nodes_[i];
    if (!n.in_use) continue;
    if (n.IsSplit()) {
      if (m_.CountIn(i) != 0) return fail("internal node %ld holds %ld primitives", i, m_.CountIn(i));
      const double half = 0.5 * n.edge;
      bool all_leaves = true;
      ++stamp;
      int distinct = 0;
      for (int c = 0; c < 8; ++c) {
        const Node& ch = nodes_[n.first_child + c];
        const Vec3 lo = n.lo + Vec3((c & 1) * half, ((c >> 1) & 1) * half, ((c >> 2) & 1) * half);
        if (!ch.in_use || ch.parent != i || ch.child_no != c || ch.depth != n.depth + 1 || ch.edge != half ||
            ch.lo != lo || ch.ix != 2 * n.ix + (c & 1) || ch.iy != 2 * n.iy + ((c >> 1) & 1) ||
            ch.iz != 2 * n.iz + ((c >> 2) & 1))
          return fail("children of node %ld do not tile it (child %ld)", i, c);
        if (ch.IsSplit()) all_leaves = false;
        for (std::int32_t e = m_.FirstIn(n.first_child + c); e != kNull; e = m_.At(e).next_c) {
          const int p = m_.At(e).prim;
          // An id the table no longer has is reported below, at its leaf.
          if (p >= 0 && p < np && seen[p] != stamp) {
            seen[p] = stamp;
            ++distinct;
          }
        }
      }
      bool child_pending = false;  // deferred: its merge decision is queued
      for (int c = 0; c < 8; ++c) child_pending = child_pending || nodes_[n.first_child + c].pending;
      if (all_leaves && distinct <= n_ && !child_pending)
        return fail("node %ld is mergeable: its children hold %ld", i, distinct);
    } else {
      if (m_.CountIn(i) > n_ && !AtMinSize(n) && !n.dense && !saturated_ && !n.pending)
        return fail("leaf %ld holds %ld > N primitives above the minimum edge and is not dense", i, m_.CountIn(i));
      ++stamp;
      int count = 0;
      for (std::int32_t e = m_.FirstIn(i); e != kNull; e = m_.At(e).next_c) {
        const int p = m_.At(e).prim;
        if (m_.At(e).container != i) return fail("entry %ld in the wrong leaf list %ld", e, i);
        if (p < 0 || p >= np || !t_->prims[p].active) return fail("leaf %ld holds a removed primitive %ld", i, p);
        if (seen[p] == stamp) return fail("leaf %ld holds primitive %ld twice", i, p);
        seen[p] = stamp;
        ++count;
        if (!MeetsQuiet(t_->prims[p], n.cell(), t_->opt.bbox_prefilter))
          return fail("leaf %ld holds primitive %ld that does not meet it", i, p);
      }
      if (count != m_.CountIn(i)) return fail("leaf %ld count mismatch %ld", i, count);
      for (int p = 0; p < np; ++p) {
        if (!t_->prims[p].active || t_->prims[p].overflow || seen[p] == stamp) continue;
        if (CertainlyMeets(t_->prims[p], n.cell()))
          return fail("primitive %ld meets leaf %ld but is not in it", p, i);
      }
    }
  }
  // Location links: each primitive's list names leaves whose lists hold it.
  for (int p = 0; p < np; ++p) {
    int count = 0;
    for (std::int32_t e = m_.FirstOf(p); e != kNull; e = m_.At(e).next_p) {
      const std::int32_t c = m_.At(e).container;
      if (m_.At(e).prim != p) return fail("location link of %ld names another primitive (%ld)", p, e);
      if (c < 0 || c >= static_cast<int>(nodes_.size()) || !nodes_[c].in_use || nodes_[c].IsSplit())
        return fail("location link of %ld names a node %ld that is not a leaf", p, c);
      ++count;
    }
    if (count != m_.CountOf(p)) return fail("location count of %ld is wrong (%ld)", p, count);
  }
  return true;
}

TreeStats Octree::Stats() const {
  TreeStats s;
  long members = 0;
  int nonempty = 0;
  for (int i = 0; i < static_cast<int>(nodes_.size()); ++i) {
    const Node& n = nodes_[i];
    if (!n.in_use) continue;
    ++s.nodes;
    s.depth = std::max(s.depth, static_cast<int>(n.depth));
    if (n.IsSplit()) continue;
    ++s.leaves;
    const int k = m_.CountIn(i);
    if (k == 0) ++s.empty_leaves;
    else ++nonempty;
    members += k;
  }
  int active = 0;
  for (const auto& r : t_->prims) active += r.active ? 1 : 0;
  s.mean_prims_per_nonempty_leaf = nonempty ? double(members) / nonempty : 0.0;
  s.mean_leaves_per_prim = active ? double(members) / active : 0.0;
  return s;
}

}  // namespace octoguard::detail
