// The N-objects octree (paper, Section III): node pool, insertion
// (InsertObj/SplitInsert), deletion with merging, and the incremental update
// (UpdateObj/UpdateNbr/UpdateSplitInsert) with Samet-style neighbour finding
// and visit marks. Internal to the core; the public face is octoguard::Index.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "membership.h"
#include "table.h"

namespace octoguard::detail {

class Octree {
 public:
  struct Node {
    Vec3 lo = Vec3::Zero();
    double edge = 0.0;
    std::int32_t parent = kNull;
    std::int32_t first_child = kNull;  ///< children are first_child + 0..7
    std::uint64_t last_check = 0;      ///< visit mark (paper: lastCheckNo)
    std::uint32_t ix = 0, iy = 0, iz = 0;  ///< integer position at its depth
    std::uint8_t depth = 0;
    std::uint8_t child_no = 0;
    bool in_use = false;
    /// A leaf above N that was left whole because its children would
    /// separate no pair of its members (or the node budget was used up).
    bool dense = false;
    /// Deferred mode: the member count at which it was last found dense; it
    /// is decided again only once it holds more (a member leaving and
    /// coming back asks nothing new).
    std::int32_t dense_count = 0;
    /// In the restructuring queue (deferred mode): its split or merge
    /// decision waits for a step's allowance. Kept across a slot's reuse, so
    /// that a slot is in the queue at most once.
    bool pending = false;
    bool want_split = false;  ///< pending: it gained a member while above N
    bool want_merge = false;  ///< pending: it lost a member, or was made by a merge
    [[nodiscard]] bool IsSplit() const { return first_child != kNull; }
    [[nodiscard]] Cell cell() const { return Cell{lo, edge}; }
  };

  /// node_budget caps the node pool (0: unlimited), entry_budget the
  /// memberships (0: unlimited); see SplitRule in octree.cpp.
  void Init(Table* table, const Vec3& origin, double root_edge, int max_depth, int n, int reserve_nodes,
            int reserve_entries, int reserve_prims, int node_budget = 0, int entry_budget = 0);
  void EnsurePrims(int n);
  void SetSplitThreshold(int n) { n_ = n; }
  /// Deferred mode: a split or merge decision the updates call for is put
  /// in the restructuring queue instead of being made at once, and
  /// Restructure makes them, a bounded number per call. Off: made at once,
  /// and a split cascades (set-up, and every strategy but the octree's).
  void SetDeferred(bool on) { defer_ = on; }
  /// Makes up to `allowance` queued decisions (one level each: a split
  /// queues its children that are above N, a merge queues the merged
  /// node), oldest first. Stale entries (a slot freed, or split since) are
  /// dropped without counting. @return the decisions made.
  int Restructure(int allowance);
  /// Makes every queued decision (and those they queue) until none is left.
  void RestructureAll();
  [[nodiscard]] int PendingDecisions() const { return queue_count_; }
  [[nodiscard]] int QueueCapacity() const { return static_cast<int>(queue_.size()); }
  /// Nodes in use: the root and eight per block handed out.
  [[nodiscard]] std::int64_t NodesInUse() const { return 1 + 8 * blocks_in_use_; }

  /// Removes every primitive and every node below the root.
  void Clear();
  /// InsertObj from the root.
  void Insert(std::int32_t id);
  /// Deletes the primitive from every leaf, then merges.
  void Remove(std::int32_t id);
  /// UpdateObj: the primitive's shape in the table has changed by at most the
  /// minimum edge since its last insertion or update.
  void Update(std::int32_t id);

  [[nodiscard]] const Membership& links() const { return m_; }
  [[nodiscard]] const Node& node(std::int32_t i) const { return nodes_[i]; }
  [[nodiscard]] int NumNodeSlots() const { return static_cast<int>(nodes_.size()); }
  [[nodiscard]] bool Validate(std::string* why) const;
  [[nodiscard]] TreeStats Stats() const;
  void SetCheckCounter(std::uint64_t v) { check_no_ = v; }
  /// A split was refused because the node budget was used up (since Clear).
  [[nodiscard]] bool Saturated() const { return saturated_; }
  /// Node slots in use or free-listed (the pool's size; never above the budget).
  [[nodiscard]] int PoolSize() const { return static_cast<int>(nodes_.size()); }
  /// Samet-style neighbour at direction d (components -1, 0, +1): the
  /// equal-size neighbour, or the larger leaf that contains it; kNull outside.
  std::int32_t Neighbour(std::int32_t node, const Dir& d) const;
  [[nodiscard]] std::uint64_t CheckCounter() const { return check_no_; }

 private:
  /// Defined only in tests/index_test.cpp, which corrupts a tree through it
  /// to show that each of Validate's checks can fail; no production code
  /// names it.
  friend struct OctreeTestAccess;
  bool AtMinSize(const Node& n) const { return n.depth >= max_depth_; }
  void AddToLeaf(std::int32_t node, std::int32_t id);
  /// Erases one membership (counted).
  void EraseEntry(std::int32_t e);
  /// Adds id to the leaf, then refines the leaf if it is above N.
  void AddAndRefine(std::int32_t node, std::int32_t id);
  /// SplitRule: splits a leaf above N (and its children, recursively) when
  /// its children would separate a pair of its members; else marks it dense.
  void Refine(std::int32_t node);
  void InsertAt(std::int32_t id, std::int32_t node);
  bool Split(std::int32_t node);
  void TryMergeUpFrom(std::int32_t node);
  /// One merge decision: the node's parent and its siblings, if every
  /// sibling is a leaf. @return the merged parent, or kNull.
  std::int32_t MergeOnce(std::int32_t node);
  /// Queues the node's decision (deferred mode); no-op if already queued.
  void Enqueue(std::int32_t node, bool split, bool merge);
  /// A leaf lost members: merges now (immediate) or queues it (deferred).
  void MembersLeft(std::int32_t leaf);
  std::int32_t AllocBlock();
  void FreeBlock(std::int32_t first);
  void UpdateNbr(std::int32_t id, std::int32_t nbr);
  bool Meets(std::int32_t id, std::int32_t node) { return detail::Meets(*t_, id, nodes_[node].cell()); }
  void PushMember(std::int32_t prim, std::uint8_t mask);
  /// The split rule's test over members_ / masks_ (see octree.cpp).
  [[nodiscard]] bool WouldSplit(const Cell& cell) const;

  Table* t_ = nullptr;
  Node root_;
  Membership m_;
  std::vector<Node> nodes_;
  std::int32_t free_block_ = kNull;
  std::int64_t blocks_in_use_ = 0;
  int node_budget_ = 0;
  bool saturated_ = false;
  int n_ = 10;
  int max_depth_ = 0;
  Vec3 origin_ = Vec3::Zero();  ///< the root's low corner
  double min_edge_ = 1.0;       ///< root edge / 2^max_depth (exact)
  std::uint64_t check_no_ = 0;  ///< paper: ThisCheckNo (64-bit: no wrap in practice)
  std::uint64_t count_no_ = 0;
  std::vector<std::int32_t> left_;     ///< scratch: entries a moving primitive left
  std::vector<std::int32_t> touched_;  ///< scratch: leaves to try merging from
  std::vector<std::int32_t> members_;  ///< scratch: a leaf's members (Refine, merges)
  std::vector<std::uint8_t> masks_;    ///< scratch: the children each member meets
  bool defer_ = false;
  std::vector<std::int32_t> queue_;    ///< ring of pending nodes: capacity the node budget, never grows
  int queue_head_ = 0, queue_count_ = 0;
};

}  // namespace octoguard::detail
