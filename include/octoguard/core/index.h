// The spatial index over extended primitives (paper, Section III): the
// N-objects octree with its incremental update, and the paper's rivals behind
// one interface, all with the same narrow phase and the same results.
//
// Extension rule (paper, Section III): a moving primitive is indexed extended
// by the full safety buffer, a static one unextended. Two primitives are an
// imminent collision when their extended shapes may overlap (MayBeWithin with
// threshold 0) and they are not compatible. Static-static pairs never warn.
//
// Contracts (numbered; tests and properties carry the number):
//   X1  Every strategy reports the same pairs as kNaive on the same input.
//   X2  After every Step, Validate() holds: each primitive's shape lies
//       inside its membership shape (the shape itself, or for the octree
//       the shape enlarged when last refitted: Optimizations::
//       fat_margin_edges); each leaf holds every primitive whose membership
//       shape certainly meets it (except primitives on the budget fallback,
//       X7) and only primitives the conservative cell test accepts; no leaf
//       above N unless at the minimum edge or dense (its children separated
//       no pair of its members when it was last decided, or the node budget
//       refused the split: the split rule, src/core/index/octree.cpp); no internal
//       node whose subtree holds <= N distinct primitives; children tile
//       their parent; location links and leaf lists agree.
//   X3  Completeness: when no primitive is displaced by more than the minimum
//       node edge in a step, the incremental update finds every leaf the
//       primitive entered (proofs/octree-completeness.md).
//   X4  A displacement beyond the minimum edge is reported as a speed-bound
//       event and the primitive is fully re-inserted, so X1-X2 still hold.
//   X5  Deterministic: the same inputs give the same report, in the same order
//       (pairs sorted by (a, b)).
//   X6  A steady-state Step performs no heap allocation (capacity is reserved
//       at set-up; growth is counted in Counters::capacity_growths).
//   X7  Bounded resources: the node pool never exceeds node_budget and the
//       memberships never exceed entry_budget. A split the budget cannot pay
//       for is refused (the leaf stays whole: still complete, X3 does not
//       depend on the split rule); a primitive whose memberships the budget
//       cannot hold is put on the fallback: every mover tests it, and it
//       tests every primitive (naive), until a re-insertion succeeds. Both
//       are reported as kBudget events; the report stays complete (X1).
//   X8  Bounded work (octree, Optimizations::restructure_allowance >= 1):
//       each Step's counted operations stay within BoundWork of its own
//       inputs (LastStepWork), and those within the scene's (SceneWork):
//       no step makes more than the allowance of split and merge decisions
//       (proofs/work-bound.md).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "octoguard/core/geometry.h"
#include "octoguard/core/result.h"

namespace octoguard {

using PrimId = std::int32_t;

enum class Strategy : std::uint8_t {
  kOctree,    ///< the paper's incremental update (UpdateObj / UpdateNbr)
  kRebuild,   ///< rebuild the octree from scratch every step
  kReinsert,  ///< delete and re-insert each moving primitive
  kNaive,     ///< each moving primitive against every other primitive
  kGrid,      ///< uniform G x G x G grid with the 26-neighbour rule
};
inline constexpr Strategy kAllStrategies[] = {Strategy::kOctree, Strategy::kRebuild, Strategy::kReinsert,
                                              Strategy::kNaive, Strategy::kGrid};
const char* ToString(Strategy s) noexcept;
Result<Strategy> ParseStrategy(std::string_view name);

enum class Mobility : std::uint8_t { kStatic, kMoving };

/// Switches for the paper's optimizations (all on by default; the ablation
/// in the benchmarks turns each off in turn). None changes the result.
struct Optimizations {
  bool redundant_test_elimination = true;  ///< each pair tested at most once per step
  bool direction_filter = true;            ///< only neighbours the primitive reaches towards
  bool inside_node_check = true;           ///< no neighbour search when inside one leaf
  bool bbox_prefilter = true;              ///< bounding-box rejection before exact tests
  /// A listed primitive whose extended shape is bit-for-bit the one of the
  /// previous step (it was listed then too) is neither updated nor retested:
  /// its pairs with other unchanged primitives are carried from that step's
  /// report, which held them. Same report, less work when arms stand still.
  bool carry_unchanged = true;
  /// The split rule also asks that a split pay (docs/architecture.md, rule
  /// (d)): its cost after, summed over the children, below the leaf's before,
  /// where a leaf's cost is its candidate pairs plus its memberships, a moving
  /// primitive's membership weighing `moving_membership_weight` (it is
  /// updated every cycle; a static one's is not). A split in which every
  /// member meets one and the same child costs nothing and passes the
  /// decision down. So a large moving primitive among small ones is not
  /// copied into every child down to the minimum edge. On by default since
  /// the family of users' cells was measured (docs/benchmarks.md).
  bool split_must_pay = true;
  /// The weight of a moving membership against one candidate pair in rule
  /// (d), chosen by the sweep in docs/benchmarks.md ("The paying split
  /// rule's weight"). A positive whole number; 1 weighs every membership
  /// alike. Never changes a report, only the tree's shape.
  int moving_membership_weight = 20;
  /// Enlarged memberships (octree only): a moving primitive is held in the
  /// leaves of its extended shape enlarged by this many minimum edges, and
  /// while its shape stays inside that enlarged one (one displacement test)
  /// it costs no update at all. Its leaves then hold a superset of the exact
  /// memberships, so the pair search, which tests the tight shapes, reports
  /// the same pairs. A shape that leaves it is refitted: the enlarged shape
  /// moves to the new one, by the incremental update when that move is
  /// within the minimum edge, else by re-insertion. In [0, 1); 0 turns it
  /// off (the membership shape is then the shape itself, as for every other
  /// strategy). Never changes a report, only the work.
  double fat_margin_edges = 0.25;
  /// Each moving primitive keeps the list of its candidates (the distinct,
  /// incompatible primitives of its leaves), made again only when one of its
  /// leaves, or its own set of leaves, has changed (the membership lists'
  /// versions). The pair search then tests each candidate once, with no
  /// compatibility look-up. Octree only. Never changes a report.
  bool candidate_cache = true;
  /// Deferred restructuring (octree only): the split and merge decisions a
  /// step's updates call for are queued, and each step makes at most this
  /// many of them (one level each, oldest first), after its updates and
  /// before its pair search. A leaf waiting for its split is still exact,
  /// only slower to search; so the work of one step no longer holds a
  /// cascade of splits (proofs/work-bound.md). 0 makes every decision at
  /// once, cascading, as the paper does. Set-up (Add, Remove, a new N)
  /// always decides at once. Never changes a report, only the work.
  int restructure_allowance = 1;
};

struct IndexConfig {
  Strategy strategy = Strategy::kOctree;
  Vec3 origin_m = Vec3::Constant(-4.0);  ///< root cube's low corner (dyadic)
  double root_edge_m = 8.0;              ///< a power of two
  double min_edge_m = 1.0 / 32.0;        ///< root_edge_m / 2^k; >= the largest displacement per step
  int split_threshold = 10;              ///< N: a leaf holding more than N splits
  int grid_cells = 16;                   ///< G, for Strategy::kGrid
  double buffer_m = 0.0;                 ///< safety buffer added to moving primitives
  Optimizations optimizations;
  /// Test-only: with the guard off a displacement beyond the bound is neither
  /// reported nor repaired (negative controls show completeness then fails).
  bool speed_guard = true;
  /// Test-only: with the fallback off, a primitive whose memberships the
  /// budget could not hold is not tested against everything (X7's negative
  /// control: completeness then fails).
  bool budget_fallback = true;
  /// Test-only, a planted bug: the octree's update visits the 6 face
  /// neighbours only and skips the 20 edge and corner directions. The
  /// negative control of the bounded exhaustive check (proofs/README.md)
  /// shows that the check catches it. Never set outside that control.
  bool planted_skip_diagonal_neighbours = false;
  /// Test-only, a planted bug: the octree's containment test forgets the
  /// shape's own radius (it asks only that the core stay within the
  /// enlarged radius), so a shape may leave its membership shape unseen.
  /// The negative control of the state-machine property (P2) shows that
  /// it is caught. Never set outside that control.
  bool planted_fat_ignores_radius = false;
  /// Test-only, a planted bug: each step makes every queued restructuring
  /// decision (and those they queue), ignoring the allowance. Reports stay
  /// the same; the work bound's counting test (tests/work_bound_test.cpp)
  /// shows that it catches the extra splits and merges. Never set outside
  /// that control.
  bool planted_ignore_allowance = false;
  /// Capacities reserved at set-up, so that a steady-state step allocates nothing.
  int reserve_primitives = 256;
  int reserve_nodes = 4096;
  int reserve_entries = 16384;
  int reserve_pairs = 4096;
  /// Resource budget (X7): the most node slots and memberships the index may
  /// hold; 0 means the reservation above, or 1 where that is 0 (so the pools
  /// never grow).
  int node_budget = 0;
  int entry_budget = 0;
};

/// Work done, per step and in total.
struct Counters {
  std::uint64_t prim_node_tests = 0;   ///< primitive-versus-cell tests
  std::uint64_t prim_prim_tests = 0;   ///< candidate pairs tested (bounding boxes, compatibility, narrow phase)
  std::uint64_t bbox_rejections = 0;   ///< pair or cell tests rejected by bounding boxes
  std::uint64_t neighbours = 0;        ///< neighbours retrieved
  std::uint64_t splits = 0;
  std::uint64_t merges = 0;
  std::uint64_t reinsertions = 0;      ///< full re-insertions (guard, strategy)
  std::uint64_t unchanged = 0;         ///< listed but unchanged: pairs carried (carry_unchanged)
  std::uint64_t capacity_growths = 0;  ///< slow path: a reserved pool had to grow
  std::uint64_t budget_refusals = 0;   ///< splits refused by the node or membership budget (X7)
  std::uint64_t fallback_prims = 0;    ///< primitives on the naive fallback at the end of the step (X7)
  std::uint64_t refits = 0;            ///< membership shapes refitted (the shape left its enlarged one)
  std::uint64_t queue_pops = 0;        ///< restructuring queue entries taken (deferred decisions and stale entries)
  std::uint64_t node_visits = 0;       ///< nodes reached by insertion, the neighbour walk and UpdateNbr
  std::uint64_t membership_changes = 0;  ///< memberships added or erased
  std::uint64_t decision_tests = 0;    ///< narrow-phase tests inside split and merge decisions (rule (c))
  std::uint64_t entry_reads = 0;       ///< memberships read by the pair search (candidate lists made, leaves walked)
  void Add(const Counters& o) noexcept;
};

/// The quantities of one step that the work bound is a formula of
/// (proofs/work-bound.md). Index::LastStepWork() gives those of the last
/// step; Index::SceneWork() their largest values for the scene.
struct WorkInputs {
  std::int64_t primitives = 0;          ///< P: active primitives
  std::int64_t movers = 0;              ///< M: primitives whose shape changed (tested in the pair search)
  std::int64_t updated = 0;             ///< |U|: movers, and primitives re-inserted from the fallback (X7)
  std::int64_t memberships_before = 0;  ///< the sum over U of memberships when the step began
  std::int64_t memberships_after = 0;   ///< the sum over U of memberships after their updates
  std::int64_t nodes = 0;               ///< T: nodes in use when the step began
  std::int64_t depth = 0;               ///< D: levels below the root at the minimum edge
  std::int64_t allowance = 0;           ///< A: restructuring decisions per step
  std::int64_t queue_capacity = 0;      ///< Q: the restructuring queue's slots
  /// Optimizations::redundant_test_elimination: each pair tested once per
  /// step; without it a mover tests each member of each of its leaves.
  bool each_pair_once = true;
};

/// The most work of one step (octree with a restructuring allowance A >= 1),
/// per counted operation; each field bounds the Counters field of the same
/// name (restructurings bounds splits + merges).
struct WorkBound {
  std::uint64_t prim_node_tests = 0;
  std::uint64_t prim_prim_tests = 0;
  std::uint64_t decision_tests = 0;
  std::uint64_t neighbours = 0;
  std::uint64_t node_visits = 0;
  std::uint64_t restructurings = 0;
  std::uint64_t membership_changes = 0;
  std::uint64_t queue_pops = 0;
  std::uint64_t entry_reads = 0;
  /// Every field summed: the work units the cost model multiplies.
  [[nodiscard]] std::uint64_t Total() const noexcept;
};

/// The bound's formula (proofs/work-bound.md, checked by
/// proofs/work_bound.smt2), with
///   cell tests      <= sum_U l + |U| T + 8 A P
///   pair tests      <= M (P - 1), or without redundant-test
///                      elimination (l'' + M) P, l'' = sum_U l' + 7 A P
///                      (the memberships after the restructuring)
///   decision tests  <= A P (P - 1) / 2
///   neighbours      <= 26 sum_U l
///   node visits     <= 52 D sum_U l + |U| T
///   restructurings  <= A
///   memberships     <= sum_U l + sum_U l' + 9 A P
///   queue pops      <= Q
///   entry reads     <= l'' (2 P + 1)
[[nodiscard]] WorkBound BoundWork(const WorkInputs& in) noexcept;

/// The first operation whose count exceeds its bound, or null when none does.
[[nodiscard]] const char* ExceedsBound(const Counters& c, const WorkBound& b) noexcept;

struct TreeStats {
  int nodes = 0;
  int leaves = 0;
  int depth = 0;  ///< levels below the root
  int empty_leaves = 0;
  double mean_prims_per_nonempty_leaf = 0.0;
  double mean_leaves_per_prim = 0.0;
};

/// An imminent collision: the extended shapes of a and b may overlap.
struct PairHit {
  PrimId a = -1, b = -1;     ///< a < b
  double distance_m = 0.0;   ///< estimated distance between the extended shapes (<= 0 overlapping)
  friend bool operator==(const PairHit&, const PairHit&) = default;
};

enum class EventKind : std::uint8_t {
  kSpeedBound,        ///< displaced farther than the minimum node edge in one step
  kOutsideWorkspace,  ///< not inside the root cube: the index cannot vouch for it
  kBadInput,          ///< unknown id, non-finite or malformed shape (ignored, shape kept)
  kBudget,            ///< the resource budget was reached (X7): id -1 a refused split, else a primitive on the fallback
};
const char* ToString(EventKind k) noexcept;

struct IndexEvent {
  EventKind kind = EventKind::kBadInput;
  PrimId id = -1;
  double value_m = 0.0;  ///< the displacement (speed-bound); 0 for the other kinds
  double bound_m = 0.0;  ///< the bound it broke: min_edge_m (speed-bound), root_edge_m (outside-workspace); else 0
};

/// The speed guard's bound on a computed displacement (X4): the minimum edge
/// less a relative 1e-12 and kDisplacementAbsError * L. A computed value at
/// or below it means the exact displacement is at most the minimum edge
/// (proofs/guard_margin.smt2).
[[nodiscard]] double GuardBound(const IndexConfig& config) noexcept;

/// A new shape for a moving primitive (unextended; the index extends it).
struct Move {
  PrimId id = -1;
  Primitive shape;
};

/// The report of one step; the spans stay valid until the next Step.
struct StepReport {
  std::span<const PairHit> pairs;   ///< sorted by (a, b), no duplicates
  std::span<const IndexEvent> events;
  Counters counters;
};

class Index {
 public:
  /// @return the index or an error naming the bad configuration field.
  static Result<Index> Create(const IndexConfig& config);
  /// The check Create makes first: no value when the configuration is
  /// valid, else the error naming its bad field. Allocates nothing (Create
  /// then reserves the pools, and the grid's G^3 cells: a gigabyte or more
  /// at G = 512).
  static std::optional<Error> Check(const IndexConfig& config);
  Index(Index&&) noexcept;
  Index& operator=(Index&&) noexcept;
  ~Index();

  /// Set-up: adds a primitive (unextended). Rejects malformed shapes.
  Result<PrimId> Add(const Primitive& shape, Mobility mobility);
  /// Set-up: the pair never warns (e.g. consecutive links of one arm).
  Result<bool> SetCompatible(PrimId a, PrimId b);
  /// Set-up: the pair warns again (e.g. a gripper lets go of what it held);
  /// a pair that was not compatible stays as it is.
  Result<bool> ClearCompatible(PrimId a, PrimId b);
  /// Removes a primitive from the index (its id is not reused).
  Result<bool> Remove(PrimId id);
  /// Set-up: changes N and rebuilds the structure.
  Result<bool> SetSplitThreshold(int n);

  /// One cycle: moves the given primitives, updates the index, and reports
  /// every incompatible pair involving a moved primitive whose extended
  /// shapes may overlap. Never throws; bad input becomes an event.
  StepReport Step(std::span<const Move> moves) noexcept;

  /// Expensive check of every invariant (X2); `why` gets the first failure.
  [[nodiscard]] bool Validate(std::string* why = nullptr) const;

  [[nodiscard]] TreeStats Stats() const;
  /// A split was refused by the budget since the structure was last built,
  /// or a primitive is on the fallback (X7).
  [[nodiscard]] bool BudgetReached() const noexcept;
  /// The primitive is on the budget fallback (X7): its location links are
  /// incomplete and it is tested against every primitive.
  [[nodiscard]] bool OnFallback(PrimId id) const;
  /// Node slots the octree's pool holds now (<= the node budget).
  [[nodiscard]] int NodePoolSize() const noexcept;
  /// The work bound's inputs measured in the last step (octree; zero for
  /// the other strategies and before the first step).
  [[nodiscard]] const WorkInputs& LastStepWork() const noexcept;
  /// The bound's inputs at their largest for this index as it is set up:
  /// every moving primitive moves, T at the node budget, and each mover's
  /// memberships at most the minimum-edge cells its membership shape's
  /// diameter can meet, (floor(d / e) + 3)^3, the sum at most the membership
  /// budget. `fallback`: the budget was reached, and every primitive may be
  /// re-inserted from the fallback. Holds while each primitive keeps its
  /// size (rigid motion: the monitor's links and objects).
  [[nodiscard]] WorkInputs SceneWork(bool fallback = false) const;
  /// Decisions waiting in the restructuring queue.
  [[nodiscard]] int PendingDecisions() const noexcept;
  [[nodiscard]] const Counters& Totals() const noexcept;
  [[nodiscard]] const IndexConfig& Config() const noexcept;
  [[nodiscard]] int NumPrimitives() const noexcept;
  /// The displacement of the primitive's extended shape in the last step,
  /// as the speed-bound guard measured it (Displacement: the core's and the
  /// radius change; 0 for a move that left the shape as it was). NaN when
  /// the last step did not list the primitive, or refused its move.
  [[nodiscard]] double StepDisplacement(PrimId id) const noexcept;
  /// The indexed (extended) shape.
  [[nodiscard]] const Primitive& Shape(PrimId id) const;
  /// The shape the structure holds the primitive by (X2): Shape(id) itself,
  /// or for the octree with Optimizations::fat_margin_edges > 0 a moving
  /// primitive's shape enlarged when it was last refitted. Shape(id) lies
  /// inside it; its leaves are those this shape meets.
  [[nodiscard]] const Primitive& MembershipShape(PrimId id) const;
  [[nodiscard]] bool IsCompatible(PrimId a, PrimId b) const;
  /// False once removed (ids are not reused).
  [[nodiscard]] bool IsActive(PrimId id) const;
  /// The cells (leaves or grid cells) holding the primitive: its location links.
  [[nodiscard]] std::vector<Cell> LocationsOf(PrimId id) const;
  /// Every leaf (or grid cell) with its members, for tests and the oracle.
  [[nodiscard]] std::vector<std::pair<Cell, std::vector<PrimId>>> Leaves() const;

  /// Test-only: the visit-mark counter, to exercise its wrap (the paper's
  /// 32-bit counter wraps after 2^32 updates; ours is 64-bit).
  void SetCheckCounterForTest(std::uint64_t value);

 private:
  struct Impl;
  explicit Index(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// The number of leaves a region octree over the same primitives would need
/// at the given resolution (paper, Section V: about 30 000 at 1.2 in). A cell
/// is full when inside one primitive, empty when it meets none, else split.
std::int64_t RegionOctreeLeafCount(std::span<const Primitive> primitives, const Vec3& origin_m,
                                   double root_edge_m, double resolution_m);

}  // namespace octoguard
