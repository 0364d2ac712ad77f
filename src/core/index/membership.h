// Location links (paper, Section III): each (primitive, container) membership
// is one entry of a pool, threaded on two intrusive lists: the container's
// object list and the primitive's location list. Indices, not pointers; a free
// list through the entries; O(1) insert and erase; no allocation once reserved.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace octoguard::detail {

inline constexpr std::int32_t kNull = -1;

/// Reserves capacity and touches it once, so that a steady-state cycle
/// neither allocates (X6) nor takes the page faults of a first touch (a
/// fresh reservation is mapped lazily: its first use in a cycle would cost
/// microseconds per page, and the worst cycle with it).
template <typename V>
void ReserveTouched(V& v, std::size_t n) {
  v.reserve(n);
  const std::size_t size = v.size();
  v.resize(v.capacity());
  v.resize(size);
}

class Membership {
 public:
  struct Entry {
    std::int32_t prim = kNull, container = kNull;
    std::int32_t next_c = kNull, prev_c = kNull;  // container's list
    std::int32_t next_p = kNull, prev_p = kNull;  // primitive's list
  };

  void Reserve(int containers, int prims, int entries) {
    ReserveTouched(c_, static_cast<std::size_t>(containers));
    ReserveTouched(p_, static_cast<std::size_t>(prims));
    ReserveTouched(e_, static_cast<std::size_t>(entries));
  }
  /// The entry budget: Add fails (returns kNull) rather than hold more
  /// memberships than this. 0: unlimited.
  void SetBudget(int entries) { budget_ = entries; }
  /// Entries that can still be added without exceeding the budget.
  [[nodiscard]] std::int64_t Available() const {
    if (budget_ <= 0) return std::numeric_limits<std::int32_t>::max();
    return std::int64_t{budget_} - static_cast<std::int64_t>(e_.size()) + free_count_;
  }
  /// Grows the heads; returns true if that allocated (slow path).
  bool EnsureContainers(int n) { return Ensure(c_, n); }
  bool EnsurePrims(int n) { return Ensure(p_, n); }

  /// Appends the membership at the tail of both lists. Sets `grew` when the
  /// entry pool had to grow. Returns kNull, changing nothing, when the entry
  /// budget is used up.
  std::int32_t Add(std::int32_t container, std::int32_t prim, bool* grew) {
    std::int32_t e = free_;  // the free list's head, else (kNull) a new entry
    if (e != kNull) {
      free_ = e_[e].next_c;
      --free_count_;
    } else {
      if (budget_ > 0 && static_cast<std::int64_t>(e_.size()) >= budget_) return kNull;
      if (e_.size() == e_.capacity() && grew) *grew = true;
      e = static_cast<std::int32_t>(e_.size());
      e_.emplace_back();
    }
    Entry& x = e_[e];
    x = Entry{prim, container, kNull, c_[container].tail, kNull, p_[prim].tail};
    Link(c_[container], e, true);
    Link(p_[prim], e, false);
    return e;
  }

  void Erase(std::int32_t e) {
    Entry& x = e_[e];
    Unlink(c_[x.container], x.prev_c, x.next_c, true);
    Unlink(p_[x.prim], x.prev_p, x.next_p, false);
    x.prim = x.container = kNull;
    x.next_c = free_;
    free_ = e;
    ++free_count_;
  }

  std::int32_t FirstIn(std::int32_t container) const { return c_[container].head; }
  std::int32_t FirstOf(std::int32_t prim) const { return p_[prim].head; }
  std::int32_t CountIn(std::int32_t container) const { return c_[container].count; }
  std::int32_t CountOf(std::int32_t prim) const { return p_[prim].count; }
  /// Rises by one at every membership a container's list gains or loses (and
  /// at ClearAll), and never falls: two equal readings, or equal sums over
  /// one set of containers, mean no list in between changed.
  std::uint64_t VersionIn(std::int32_t container) const { return c_[container].version; }
  /// The same for a primitive's location list.
  std::uint64_t VersionOf(std::int32_t prim) const { return p_[prim].version; }
  const Entry& At(std::int32_t e) const { return e_[e]; }

  void ClearAll() {
    for (auto& h : c_) h = Head{kNull, kNull, 0, h.version + 1};
    for (auto& h : p_) h = Head{kNull, kNull, 0, h.version + 1};
    e_.clear();
    free_ = kNull;
    free_count_ = 0;
  }

 private:
  friend struct MembershipTestAccess;  ///< tests/index_test.cpp only (see OctreeTestAccess)
  struct Head {
    std::int32_t head = kNull, tail = kNull, count = 0;
    std::uint64_t version = 0;
  };
  template <typename V>
  static bool Ensure(V& v, int n) {
    if (static_cast<int>(v.size()) >= n) return false;
    const bool grew = static_cast<std::size_t>(n) > v.capacity();
    v.resize(n);
    return grew;
  }
  void Link(Head& h, std::int32_t e, bool container_list) {
    if (h.tail != kNull) {
      if (container_list) e_[h.tail].next_c = e;
      else e_[h.tail].next_p = e;
    } else {
      h.head = e;
    }
    h.tail = e;
    ++h.count;
    ++h.version;
  }
  void Unlink(Head& h, std::int32_t prev, std::int32_t next, bool container_list) {
    if (prev != kNull) {
      if (container_list) e_[prev].next_c = next;
      else e_[prev].next_p = next;
    } else {
      h.head = next;
    }
    if (next != kNull) {
      if (container_list) e_[next].prev_c = prev;
      else e_[next].prev_p = prev;
    } else {
      h.tail = prev;
    }
    --h.count;
    ++h.version;
  }

  std::vector<Head> c_, p_;
  std::vector<Entry> e_;
  std::int32_t free_ = kNull;
  std::int64_t free_count_ = 0;
  int budget_ = 0;
};

}  // namespace octoguard::detail
