// octoguard::Index: the strategies behind one interface, the shared narrow
// phase, the speed-bound guard and the step report.
#include "octoguard/core/index.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "grid.h"
#include "octree.h"
#include "table.h"

namespace octoguard {

const char* ToString(Strategy s) noexcept {
  switch (s) {
    case Strategy::kOctree: return "octree";
    case Strategy::kRebuild: return "rebuild";
    case Strategy::kReinsert: return "reinsert";
    case Strategy::kNaive: return "naive";
    case Strategy::kGrid: return "grid";
  }
  return "?";
}

Result<Strategy> ParseStrategy(std::string_view name) {
  for (Strategy s : kAllStrategies)
    if (name == ToString(s)) return s;
  return Error{"unknown index strategy '" + std::string(name) +
               "': expected one of octree, rebuild, reinsert, naive, grid"};
}

const char* ToString(EventKind k) noexcept {
  switch (k) {
    case EventKind::kSpeedBound: return "speed-bound";
    case EventKind::kOutsideWorkspace: return "outside-workspace";
    case EventKind::kBadInput: return "bad-input";
    case EventKind::kBudget: return "budget";
  }
  return "?";
}

void Counters::Add(const Counters& o) noexcept {
  prim_node_tests += o.prim_node_tests;
  prim_prim_tests += o.prim_prim_tests;
  bbox_rejections += o.bbox_rejections;
  neighbours += o.neighbours;
  splits += o.splits;
  merges += o.merges;
  reinsertions += o.reinsertions;
  unchanged += o.unchanged;
  capacity_growths += o.capacity_growths;
  budget_refusals += o.budget_refusals;
  fallback_prims += o.fallback_prims;
  refits += o.refits;
  queue_pops += o.queue_pops;
  node_visits += o.node_visits;
  membership_changes += o.membership_changes;
  decision_tests += o.decision_tests;
  entry_reads += o.entry_reads;
}

std::uint64_t WorkBound::Total() const noexcept {
  return prim_node_tests + prim_prim_tests + decision_tests + neighbours + node_visits + restructurings +
         membership_changes + queue_pops + entry_reads;
}

// The formula of proofs/work-bound.md; every term is non-negative, so the
// unsigned arithmetic does not wrap for the scene sizes the index accepts
// (P, T, l below 2^31).
WorkBound BoundWork(const WorkInputs& in) noexcept {
  const auto u = [](std::int64_t x) { return static_cast<std::uint64_t>(std::max<std::int64_t>(0, x)); };
  const std::uint64_t P = u(in.primitives), M = u(in.movers), U = u(in.updated), l = u(in.memberships_before),
                      l2 = u(in.memberships_after), T = u(in.nodes), D = u(in.depth), A = u(in.allowance);
  const std::uint64_t others = P > 0 ? P - 1 : 0;
  WorkBound b;
  b.prim_node_tests = l + U * T + 8 * A * P;
  // The memberships the pair search reads: those after the updates, plus at
  // most 7 per member of each leaf split by the restructuring.
  const std::uint64_t l3 = l2 + 7 * A * P;
  b.prim_prim_tests = in.each_pair_once ? M * others : (l3 + M) * P;
  b.decision_tests = A * P * others / 2;
  b.neighbours = 26 * l;
  b.node_visits = 52 * D * l + U * T;
  b.restructurings = A;
  b.membership_changes = l + l2 + 9 * A * P;
  b.queue_pops = u(in.queue_capacity);
  b.entry_reads = l3 * (2 * P + 1);
  return b;
}

const char* ExceedsBound(const Counters& c, const WorkBound& b) noexcept {
  if (c.prim_node_tests > b.prim_node_tests) return "cell tests";
  if (c.prim_prim_tests > b.prim_prim_tests) return "pair tests";
  if (c.decision_tests > b.decision_tests) return "decision tests";
  if (c.neighbours > b.neighbours) return "neighbours";
  if (c.node_visits > b.node_visits) return "node visits";
  if (c.splits + c.merges > b.restructurings) return "splits and merges";
  if (c.membership_changes > b.membership_changes) return "membership changes";
  if (c.queue_pops > b.queue_pops) return "queue pops";
  if (c.entry_reads > b.entry_reads) return "entry reads";
  return nullptr;
}

namespace {

// Bit-for-bit the same primitive (a carried primitive must not have moved at all).
bool SameShape(const Primitive& x, const Primitive& y) {
  return x.kind == y.kind && x.a == y.a && x.b == y.b && x.R == y.R && x.half == y.half && x.radius == y.radius;
}

// The same core, bit for bit (the radius aside).
bool SameCore(const Primitive& x, const Primitive& y) {
  return x.kind == y.kind && x.a == y.a && x.b == y.b && x.R == y.R && x.half == y.half;
}

bool IsPowerOfTwo(double x) {
  int e = 0;
  return x > 0 && std::isfinite(x) && std::frexp(x, &e) == 0.5;
}


}  // namespace

/// Compatible pairs as each primitive's short list of partners: a lookup scans
/// the shorter of the two lists (a link has two or three partners), memory in
/// proportion to the pairs named (scales to many thousands of primitives,
/// unlike the paper's dense matrix).
class CompatibleSet {
 public:
  void Add(PrimId a, PrimId b) {
    if (Contains(a, b)) return;
    const auto need = static_cast<std::size_t>(std::max(a, b)) + 1;
    if (partners_.size() < need) partners_.resize(need);
    partners_[a].push_back(b);
    partners_[b].push_back(a);
  }
  void Remove(PrimId a, PrimId b) {
    if (!Contains(a, b)) return;
    auto& pa = partners_[a];
    auto& pb = partners_[b];
    pa.erase(std::find(pa.begin(), pa.end(), b));
    pb.erase(std::find(pb.begin(), pb.end(), a));
  }
  [[nodiscard]] bool Contains(PrimId a, PrimId b) const {
    const auto n = static_cast<PrimId>(partners_.size());
    if (a < 0 || b < 0 || a >= n || b >= n) return false;
    const auto& pa = partners_[a];
    const auto& pb = partners_[b];
    const auto& shorter = pa.size() <= pb.size() ? pa : pb;
    const PrimId other = pa.size() <= pb.size() ? b : a;
    return std::find(shorter.begin(), shorter.end(), other) != shorter.end();
  }

 private:
  std::vector<std::vector<PrimId>> partners_;
};

struct Index::Impl {
  IndexConfig cfg;
  detail::Table table;
  detail::Octree tree;
  detail::Grid grid;
  CompatibleSet compatible;
  Cell root;
  int max_depth = 0;
  double guard_bound = 0.0;         // GuardBound(cfg): the octree's and rebuild's speed guard, fixed at set-up
  double grid_guard_bound = 0.0;    // the same for the grid's cell edge
  double fat_margin_m = 0.0;        // the octree's membership margin (0: memberships of the shape itself)
  int entry_budget = 0;             // the membership budget in force (cfg's, or the reservation, at least 1)
  int node_budget = 0;              // the node budget in force (likewise)
  std::vector<PairHit> pairs;       // this step's report
  std::vector<PairHit> prev_pairs;  // the previous step's report (carry_unchanged)
  std::vector<PairHit> merged;      // scratch for merging carried and fresh pairs
  std::uint64_t invalidated_at = 0; // step_no when the set-up last changed (no carry across it)
  std::vector<IndexEvent> events;
  // A validated move, committed to the table only when its own structure
  // update runs, so that each update sees every other primitive where the
  // structure has it (the paper's sequential UpdateObj). With box
  // memberships (the octree with a margin) the structure reads only the
  // membership boxes, so the shape is committed at once and `pending`
  // stays empty; else pending[k] holds movers[k]'s new shape.
  struct Mover {
    PrimId id;
    double displacement;
  };
  struct Pending {
    Primitive shape;  // extended
    Aabb box;         // BoundsOf(shape)
  };
  std::vector<Mover> movers;
  std::vector<Pending> pending;
  Counters step, totals;
  WorkInputs work;         // the work bound's inputs measured in this step (octree)
  std::int64_t active = 0; // active primitives
  std::uint64_t step_no = 0;
  std::uint64_t test_mark = 0;
  // The candidate lists (Optimizations::candidate_cache): per primitive a
  // slot of `pool`, valid while the set-up epoch, the primitive's location
  // list's version and the sum of its leaves' versions are those it was made
  // at. A list that the pool cannot hold is not kept (the walk serves).
  struct Candidates {
    std::uint64_t epoch = 0, own = 0, leaves = 0;
    std::int32_t offset = 0, count = 0, capacity = 0;
    bool valid = false;
  };
  std::vector<Candidates> candidates;
  std::vector<PrimId> pool;      // capacity reserved at Create; never grows
  std::vector<PrimId> scratch;   // one list while it is made
  std::vector<double> step_disp;  // per primitive: its displacement in step listed_step (kept apart: the record's size is the pair search's stride)
  std::uint64_t setup_epoch = 1; // raised by every set-up change (compatibility, Add, Remove, N)

  bool UsesTree() const {
    return cfg.strategy == Strategy::kOctree || cfg.strategy == Strategy::kRebuild ||
           cfg.strategy == Strategy::kReinsert;
  }

  template <typename T>
  void Push(std::vector<T>& v, const T& x) {
    if (v.size() == v.capacity()) ++step.capacity_growths;
    v.push_back(x);
  }

  // The membership shape (X2): the shape enlarged by the margin for a
  // moving primitive of the octree, else the shape itself.
  // (An if, not a conditional operator: clang 19 records no MC/DC test
  // vector for a decision that is the condition of a ?:.)
  void Refit(detail::PrimRecord& r) {
    if (fat_margin_m > 0) {
      // The shape's bounds, widened by the margin for a moving primitive
      // (rounded outward: each computed side lies at or beyond the bounds'
      // side, since the margin is not negative), and that box as a
      // primitive, its half-extents rounded up so that it encloses the box
      // (for MembershipShape and the displacement of a refit). A static
      // primitive is held by its bounds too: every cell test of the octree
      // is then a box overlap.
      const double margin = r.moving ? fat_margin_m : 0.0;
      r.box_member = true;
      r.fat_box.lo = r.box.lo.array() - margin;
      r.fat_box.hi = r.box.hi.array() + margin;
      r.fat.kind = CoreKind::kBox;
      r.fat.a = 0.5 * (r.fat_box.lo + r.fat_box.hi);
      r.fat.b = r.fat.a;
      r.fat.R = Mat3::Identity();
      // The centre's rounding is relative to the coordinates, not to the
      // half-extent: the cushion is 2^-50 of the largest coordinate.
      const Vec3 scale = r.fat_box.lo.cwiseAbs().cwiseMax(r.fat_box.hi.cwiseAbs());
      r.fat.half = ((r.fat_box.hi - r.fat_box.lo) * 0.5).array() * (1.0 + 1e-15) + scale.array() * 0x1p-50 + 1e-300;
      r.fat.radius = 0.0;
    } else {
      r.box_member = false;
      r.fat = r.shape;
      r.fat_box = r.box;
    }
  }
  // The shape lies inside the membership shape: for a box member, the
  // shape's conservative bounds inside the membership box (exact
  // comparisons, proofs/fat_containment.smt2); for any other the membership
  // shape is the shape. `planted`: IndexConfig::planted_fat_ignores_radius,
  // the test-only bug (the bounds of the core alone, without the radius;
  // Validate always asks the correct question).
  [[nodiscard]] bool FatHolds(const detail::PrimRecord& r, bool planted = false) const {
    if (!r.box_member) return SameShape(r.fat, r.shape);
    const double inner = planted ? r.shape.radius : 0.0;
    return (r.box.lo.array() + inner >= r.fat_box.lo.array()).all() &&
           (r.box.hi.array() - inner <= r.fat_box.hi.array()).all();
  }
  // A mover of the octree after its shape was committed: nothing while the
  // shape is inside its membership shape; else a refit, and the membership
  // shape moved by the incremental update when that move is within the
  // guard's bound, by re-insertion otherwise.
  void MoveMembership(PrimId id) {
    detail::PrimRecord& r = table.prims[id];
    if (FatHolds(r, cfg.planted_fat_ignores_radius)) return;
    const Primitive before = r.fat;
    Refit(r);
    ++step.refits;
    if (Displacement(before, r.fat) > guard_bound && cfg.speed_guard) {
      tree.Remove(id);
      tree.Insert(id);
      ++step.reinsertions;
    } else {
      tree.Update(id);
    }
  }

  void InsertIntoStructure(PrimId id) {
    if (UsesTree()) tree.Insert(id);
    else if (cfg.strategy == Strategy::kGrid) grid.Insert(id);
  }
  void RemoveFromStructure(PrimId id) {
    if (UsesTree()) tree.Remove(id);
    else if (cfg.strategy == Strategy::kGrid) grid.Remove(id);
  }

  // The shared narrow phase: one incompatible pair, at most once per mover
  // turn (and once per step for two movers) with redundant-test elimination.
  void TestCandidate(PrimId m, PrimId o, std::uint64_t mark) {
    if (o == m) return;
    detail::PrimRecord& ro = table.prims[o];
    const detail::PrimRecord& rm = table.prims[m];
    const bool elim = cfg.optimizations.redundant_test_elimination;
    if (elim) {
      if (ro.moved_step == step_no && o < m) return;  // tested in o's turn
      if (ro.tested_mark == mark) return;
      ro.tested_mark = mark;
    }
    // The bounding boxes first (a few compares), then compatibility.
    ++step.prim_prim_tests;
    const bool prefilter = cfg.optimizations.bbox_prefilter;
    if (prefilter && !rm.box.Overlaps(ro.box)) {
      ++step.bbox_rejections;
      return;
    }
    if (compatible.Contains(m, o)) return;
    const Proximity p = ProximityOf(rm.shape, ro.shape, 0.0, prefilter);
    if (p.may_be_within) Push(pairs, PairHit{std::min(m, o), std::max(m, o), p.distance_m});
  }

  // X7: a primitive on the fallback has incomplete location links; it is
  // re-inserted from scratch (which may put it on the fallback again).
  void Reinsert(PrimId id) {
    table.prims[id].overflow = false;
    if (!FatHolds(table.prims[id], cfg.planted_fat_ignores_radius)) Refit(table.prims[id]);
    RemoveFromStructure(id);
    InsertIntoStructure(id);
  }
  // Drops the ids whose re-insertion succeeded, and duplicates (an id that
  // failed again was listed again), in place.
  void CompactOverflowed() {
    auto& v = table.overflowed;
    v.erase(std::remove_if(v.begin(), v.end(), [this](PrimId id) { return !table.prims[id].overflow; }), v.end());
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }

  // The candidate list of m, current (made again if a leaf changed), or
  // null when the pool cannot hold it.
  const Candidates* CurrentCandidates(PrimId m) {
    const detail::Membership& links = tree.links();
    Candidates& c = candidates[static_cast<std::size_t>(m)];
    std::uint64_t sum = 0;
    for (std::int32_t e = links.FirstOf(m); e != detail::kNull; e = links.At(e).next_p)
      sum += links.VersionIn(links.At(e).container);
    step.entry_reads += static_cast<std::uint64_t>(links.CountOf(m));  // the location list just read
    const std::uint64_t own = links.VersionOf(m);
    if (c.valid && c.epoch == setup_epoch && c.own == own && c.leaves == sum) return &c;
    // Made again: the distinct primitives of m's leaves, less m and its compatible partners.
    const std::uint64_t mark = ++test_mark;
    scratch.clear();
    for (std::int32_t e = links.FirstOf(m); e != detail::kNull; e = links.At(e).next_p)
      for (std::int32_t f = links.FirstIn(links.At(e).container); f != detail::kNull; f = links.At(f).next_c) {
        ++step.entry_reads;
        const PrimId o = links.At(f).prim;
        detail::PrimRecord& ro = table.prims[o];
        if (o == m || ro.tested_mark == mark) continue;
        ro.tested_mark = mark;
        if (!compatible.Contains(m, o)) Push(scratch, o);
      }
    const auto n = static_cast<std::int32_t>(scratch.size());
    if (n > c.capacity) {  // a new slot at the pool's end; when full, the pool starts again
      if (pool.size() + scratch.size() > pool.capacity()) {
        for (Candidates& x : candidates) {
          x.valid = false;
          x.capacity = 0;
        }
        pool.clear();
        if (scratch.size() > pool.capacity()) return nullptr;
      }
      c.offset = static_cast<std::int32_t>(pool.size());
      c.capacity = n;
      pool.resize(pool.size() + scratch.size());  // within the reserved capacity: no allocation
    }
    std::copy(scratch.begin(), scratch.end(), pool.begin() + c.offset);
    c.count = n;
    c.epoch = setup_epoch;
    c.own = own;
    c.leaves = sum;
    c.valid = true;
    return &c;
  }

  // A candidate of m's list: incompatible, distinct, not m. The same narrow
  // phase as TestCandidate.
  void TestListed(PrimId m, PrimId o) {
    const detail::PrimRecord& ro = table.prims[o];
    if (ro.moved_step == step_no && o < m) return;  // tested in o's turn
    const detail::PrimRecord& rm = table.prims[m];
    ++step.prim_prim_tests;
    const bool prefilter = cfg.optimizations.bbox_prefilter;
    if (prefilter && !rm.box.Overlaps(ro.box)) {
      ++step.bbox_rejections;
      return;
    }
    const Proximity p = ProximityOf(rm.shape, ro.shape, 0.0, prefilter);
    if (p.may_be_within) Push(pairs, PairHit{std::min(m, o), std::max(m, o), p.distance_m});
  }

  void CollectPairs() {
    // The lists serve while no primitive is on the fallback (whose links are incomplete).
    const bool cached = cfg.strategy == Strategy::kOctree && cfg.optimizations.candidate_cache &&
                        cfg.optimizations.redundant_test_elimination && table.overflowed.empty();
    for (const Mover& mv : movers) {
      const PrimId m = mv.id;
      if (cached) {
        if (const Candidates* c = CurrentCandidates(m)) {
          const PrimId* list = pool.data() + c->offset;
          for (std::int32_t i = 0; i < c->count; ++i) TestListed(m, list[i]);
          continue;
        }
      }
      const std::uint64_t mark = ++test_mark;
      const bool fallback = cfg.budget_fallback;
      if (cfg.strategy == Strategy::kNaive || (fallback && table.prims[m].overflow)) {
        for (PrimId o = 0; o < static_cast<PrimId>(table.prims.size()); ++o)
          if (table.prims[o].active) TestCandidate(m, o, mark);
        continue;
      }
      const detail::Membership& links = UsesTree() ? tree.links() : grid.links();
      for (std::int32_t e = links.FirstOf(m); e != detail::kNull; e = links.At(e).next_p)
        for (std::int32_t f = links.FirstIn(links.At(e).container); f != detail::kNull; f = links.At(f).next_c) {
          ++step.entry_reads;
          TestCandidate(m, links.At(f).prim, mark);
        }
      if (fallback)
        for (const PrimId o : table.overflowed) TestCandidate(m, o, mark);
    }
    std::sort(pairs.begin(), pairs.end(),
              [](const PairHit& x, const PairHit& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
    pairs.erase(std::unique(pairs.begin(), pairs.end(),
                            [](const PairHit& x, const PairHit& y) { return x.a == y.a && x.b == y.b; }),
                pairs.end());
  }
};

Index::Index(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Index::Index(Index&&) noexcept = default;
Index& Index::operator=(Index&&) noexcept = default;
Index::~Index() = default;

namespace {
// L: the largest coordinate magnitude in the root cube.
double LargestCoordinate(const IndexConfig& c) noexcept {
  double L = 0.0;
  for (int k = 0; k < 3; ++k) L = std::max({L, std::abs(c.origin_m[k]), std::abs(c.origin_m[k] + c.root_edge_m)});
  return L;
}
// The guard's bound for cells of `edge` (the octree's minimum edge, the grid's cell).
double GuardBoundFor(double edge, const IndexConfig& c) noexcept {
  // The computed displacement is within 1e-15 of the exact one relative to
  // itself plus kDisplacementAbsError * L absolute, L the largest coordinate
  // magnitude in the root (the rounding of the box vertices does not cancel
  // between the two poses). Passing this bound implies an exact displacement
  // of at most the minimum edge (proofs/guard_margin.smt2).
  return edge * (1.0 - 1e-12) - kDisplacementAbsError * LargestCoordinate(c);
}
}  // namespace

double GuardBound(const IndexConfig& c) noexcept { return GuardBoundFor(c.min_edge_m, c); }

std::optional<Error> Index::Check(const IndexConfig& c) {
  if (!c.origin_m.allFinite()) return Error{"index origin_m must be finite"};
  if (!IsPowerOfTwo(c.root_edge_m)) return Error{"index root_edge_m must be a power of two (m), got " + std::to_string(c.root_edge_m)};
  if (!(c.min_edge_m > 0) || !std::isfinite(c.min_edge_m) || c.min_edge_m > c.root_edge_m)
    return Error{"index min_edge_m must be in (0, root_edge_m]"};
  const double ratio = c.root_edge_m / c.min_edge_m;
  if (!IsPowerOfTwo(ratio) || ratio > double(1 << 24))
    return Error{"index min_edge_m must be root_edge_m / 2^k with k <= 24, got " + std::to_string(c.min_edge_m)};
  for (int a = 0; a < 3; ++a) {
    const double q = c.origin_m[a] / c.min_edge_m;
    if (q != std::floor(q) || std::abs(q) > 9.0e15)
      return Error{"index origin_m must be a multiple of min_edge_m (so every cell boundary is exact)"};
  }
  if (c.split_threshold < 1) return Error{"index split_threshold (N) must be >= 1"};
  if (c.grid_cells < 1 || c.grid_cells > 512) return Error{"index grid_cells (G) must be in [1, 512]"};
  if (!(c.buffer_m >= 0) || !std::isfinite(c.buffer_m)) return Error{"index buffer_m must be finite and >= 0"};
  if (c.reserve_primitives < 0 || c.reserve_nodes < 0 || c.reserve_entries < 0 || c.reserve_pairs < 0)
    return Error{"index reserve_* must be >= 0"};
  if (c.node_budget < 0 || c.entry_budget < 0) return Error{"index node_budget and entry_budget must be >= 0"};
  if (!(c.optimizations.fat_margin_edges >= 0 && c.optimizations.fat_margin_edges < 1))
    return Error{"index optimizations.fat_margin_edges must be in [0, 1)"};
  if (c.optimizations.restructure_allowance < 0)
    return Error{"index optimizations.restructure_allowance must be >= 0"};
  return std::nullopt;
}

Result<Index> Index::Create(const IndexConfig& c) {
  if (auto bad = Check(c)) return std::move(*bad);
  const double ratio = c.root_edge_m / c.min_edge_m;
  const int node_budget = c.node_budget > 0 ? c.node_budget : std::max(c.reserve_nodes, 1);
  const int entry_budget = c.entry_budget > 0 ? c.entry_budget : std::max(c.reserve_entries, 1);

  auto impl = std::make_unique<Impl>();
  impl->cfg = c;
  impl->root = Cell{c.origin_m, c.root_edge_m};
  impl->max_depth = static_cast<int>(std::lround(std::log2(ratio)));
  impl->entry_budget = entry_budget;
  impl->node_budget = node_budget;
  impl->table.counters = &impl->step;
  impl->table.opt = c.optimizations;
  impl->table.planted_skip_diagonal = c.planted_skip_diagonal_neighbours;
  detail::ReserveTouched(impl->table.prims, static_cast<std::size_t>(c.reserve_primitives));
  detail::ReserveTouched(impl->pairs, static_cast<std::size_t>(c.reserve_pairs));
  detail::ReserveTouched(impl->prev_pairs, static_cast<std::size_t>(c.reserve_pairs));
  detail::ReserveTouched(impl->merged, static_cast<std::size_t>(c.reserve_pairs));
  // A step's events: per primitive at most three (a bad move alone; or a
  // speed-bound and an outside-workspace event; and a budget event), and one
  // for the node budget. Reserved so that even the worst step does not
  // allocate (unit:M1 "the cycle with the most events...").
  impl->events.reserve(3 * static_cast<std::size_t>(c.reserve_primitives) + 16);
  detail::ReserveTouched(impl->movers, static_cast<std::size_t>(c.reserve_primitives));
  detail::ReserveTouched(impl->pending, static_cast<std::size_t>(c.reserve_primitives));
  detail::ReserveTouched(impl->candidates, static_cast<std::size_t>(c.reserve_primitives));
  impl->scratch.reserve(c.reserve_primitives);
  detail::ReserveTouched(impl->step_disp, static_cast<std::size_t>(c.reserve_primitives));
  detail::ReserveTouched(impl->pool, 2 * static_cast<std::size_t>(std::min(c.reserve_entries, entry_budget)) + 64);
  impl->table.overflowed.reserve(static_cast<std::size_t>(c.reserve_primitives));
  impl->tree.Init(&impl->table, c.origin_m, c.root_edge_m, impl->max_depth, c.split_threshold,
                  std::min(c.reserve_nodes, node_budget), std::min(c.reserve_entries, entry_budget), c.reserve_primitives,
                  node_budget, entry_budget);
  // Grid cells: root / G rounded up to a multiple of 2^-20 m, so that every
  // boundary origin + i * edge is an exact double.
  const double ge = std::ldexp(std::ceil(std::ldexp(c.root_edge_m / c.grid_cells, 20)), -20);
  impl->grid.Init(&impl->table, c.origin_m, ge, c.grid_cells, std::min(c.reserve_entries, entry_budget),
                  c.reserve_primitives, entry_budget);
  impl->guard_bound = GuardBound(c);
  impl->grid_guard_bound = GuardBoundFor(ge, c);
  if (c.strategy == Strategy::kOctree && c.optimizations.fat_margin_edges > 0)
    impl->fat_margin_m = c.optimizations.fat_margin_edges * c.min_edge_m;
  return Index(std::move(impl));
}

Result<PrimId> Index::Add(const Primitive& shape, Mobility mobility) {
  Impl& s = *impl_;
  if (!shape.IsWellFormed()) return Error{"primitive is malformed (use the Primitive factories)"};
  detail::PrimRecord r;
  r.moving = mobility == Mobility::kMoving;
  r.shape = r.moving ? shape.Inflated(s.cfg.buffer_m) : shape;
  r.input_radius = shape.radius;
  r.inflated_radius = r.shape.radius;
  r.box = BoundsOf(r.shape);
  r.active = true;
  s.Refit(r);
  if (!std::isfinite(r.shape.radius))
    return Error{"primitive's radius overflows when the safety buffer inflates it (to infinity)"};
  if (!AabbInsideCell(r.box, s.root))
    return Error{"primitive (extended) is not inside the workspace cube: enlarge root_edge_m or move origin_m"};
  const auto id = static_cast<PrimId>(s.table.prims.size());
  s.invalidated_at = s.step_no;
  s.step = Counters{};
  s.table.prims.push_back(r);
  if (s.step_disp.size() == s.step_disp.capacity()) ++s.step.capacity_growths;
  s.step_disp.push_back(0.0);
  if (s.candidates.size() == s.candidates.capacity()) ++s.step.capacity_growths;
  s.candidates.emplace_back();
  ++s.setup_epoch;
  s.tree.EnsurePrims(id + 1);
  s.grid.EnsurePrims(id + 1);
  s.InsertIntoStructure(id);
  ++s.active;
  if (s.table.prims[id].overflow) {  // X7 at set-up: refuse rather than monitor on the fallback
    s.RemoveFromStructure(id);
    s.table.prims[id].overflow = false;
    s.table.prims[id].active = false;
    --s.active;
    s.CompactOverflowed();
    s.totals.Add(s.step);
    return Error{"the index's membership budget (entry_budget " + std::to_string(s.entry_budget) +
                 ") cannot hold primitive " + std::to_string(id) + ": raise the budget or the minimum edge",
                 true};
  }
  s.totals.Add(s.step);
  return id;
}

Result<bool> Index::SetCompatible(PrimId a, PrimId b) {
  const int n = NumPrimitives();
  if (a < 0 || b < 0 || a >= n || b >= n || a == b) return Error{"compatible pair names an unknown primitive"};
  impl_->compatible.Add(a, b);
  impl_->invalidated_at = impl_->step_no;
  ++impl_->setup_epoch;
  return true;
}

Result<bool> Index::ClearCompatible(PrimId a, PrimId b) {
  const int n = NumPrimitives();
  if (a < 0 || b < 0 || a >= n || b >= n || a == b) return Error{"compatible pair names an unknown primitive"};
  impl_->compatible.Remove(a, b);
  impl_->invalidated_at = impl_->step_no;  // the carried pairs did not list it
  ++impl_->setup_epoch;
  return true;
}

Result<bool> Index::Remove(PrimId id) {
  Impl& s = *impl_;
  if (id < 0 || id >= static_cast<PrimId>(s.table.prims.size()) || !s.table.prims[id].active) return Error{"no such primitive to remove"};
  s.invalidated_at = s.step_no;
  ++s.setup_epoch;
  s.step = Counters{};
  s.RemoveFromStructure(id);
  s.table.prims[id].active = false;
  --s.active;
  // Off the fallback too (X7): a removed primitive is no longer tested
  // against the movers nor reported as on the fallback (index_ops finding,
  // docs/fuzzing.md).
  if (s.table.prims[id].overflow) {
    s.table.prims[id].overflow = false;
    s.CompactOverflowed();
  }
  s.totals.Add(s.step);
  return true;
}

Result<bool> Index::SetSplitThreshold(int n) {
  Impl& s = *impl_;
  if (n < 1) return Error{"split_threshold (N) must be >= 1"};
  s.cfg.split_threshold = n;
  s.invalidated_at = s.step_no;
  ++s.setup_epoch;
  s.tree.SetSplitThreshold(n);
  if (s.UsesTree()) {
    s.tree.Clear();
    for (PrimId id = 0; id < NumPrimitives(); ++id)
      if (s.table.prims[id].active) s.tree.Insert(id);
  }
  return true;
}


StepReport Index::Step(std::span<const Move> moves) noexcept {
  Impl& s = *impl_;
  ++s.step_no;
  s.step = Counters{};
  std::swap(s.pairs, s.prev_pairs);  // keep the previous report for carried pairs
  s.pairs.clear();
  const bool may_carry = s.cfg.optimizations.carry_unchanged && s.step_no - 1 > s.invalidated_at;
  s.events.clear();
  s.movers.clear();
  s.pending.clear();
  const double bound = s.guard_bound;
  const bool fat = s.fat_margin_m > 0;  // box memberships: shapes are committed at once

  // 1. New shapes, with the input checks and the speed-bound guard.
  for (const Move& mv : moves) {
    const PrimId id = mv.id;
    if (id < 0 || id >= static_cast<PrimId>(s.table.prims.size()) || !s.table.prims[id].active || !s.table.prims[id].moving ||
        s.table.prims[id].listed_step == s.step_no || !mv.shape.IsWellFormed() ||
        mv.shape.kind != s.table.prims[id].shape.kind) {
      s.Push(s.events, IndexEvent{EventKind::kBadInput, id, 0.0, 0.0});
      continue;
    }
    detail::PrimRecord& r = s.table.prims[id];
    // Extended: the radius inflated as Primitive::Inflated does, cached per primitive.
    if (mv.shape.radius != r.input_radius) {
      r.input_radius = mv.shape.radius;
      r.inflated_radius = mv.shape.Inflated(s.cfg.buffer_m).radius;
    }
    const double ext_radius = r.inflated_radius;
    if (!std::isfinite(ext_radius)) {  // a finite radius the buffer inflated past the largest double
      s.Push(s.events, IndexEvent{EventKind::kBadInput, id, 0.0, 0.0});
      continue;
    }
    const bool listed_before = r.listed_step + 1 == s.step_no;
    r.listed_step = s.step_no;
    if (may_carry && listed_before && SameCore(mv.shape, r.shape) && ext_radius == r.shape.radius) {
      ++s.step.unchanged;
      s.step_disp[static_cast<std::size_t>(id)] = 0.0;
      if (!AabbInsideCell(r.box, s.root))
        s.Push(s.events, IndexEvent{EventKind::kOutsideWorkspace, id, 0.0, s.cfg.root_edge_m});
      continue;
    }
    // Displacement(r.shape, extended), term by term: the core's (which reads
    // no radius) and the radius change.
    const double disp = CoreDisplacement(r.shape, mv.shape) + std::abs(ext_radius - r.shape.radius);
    r.moved_step = s.step_no;
    s.step_disp[static_cast<std::size_t>(id)] = disp;
    if (disp > bound && s.cfg.speed_guard)
      s.Push(s.events, IndexEvent{EventKind::kSpeedBound, id, disp, s.cfg.min_edge_m});
    const Aabb* box = nullptr;
    if (fat) {
      r.shape = mv.shape;
      r.shape.radius = ext_radius;
      r.box = BoundsOf(r.shape);
      box = &r.box;
    } else {
      s.Push(s.pending, Impl::Pending{mv.shape, Aabb{}});
      Impl::Pending& p = s.pending.back();
      p.shape.radius = ext_radius;
      p.box = BoundsOf(p.shape);
      box = &p.box;
    }
    if (!AabbInsideCell(*box, s.root))
      s.Push(s.events, IndexEvent{EventKind::kOutsideWorkspace, id, 0.0, s.cfg.root_edge_m});
    s.Push(s.movers, Impl::Mover{id, disp});
  }
  // The shape and its bounds (already committed with box memberships);
  // without a margin the membership shape with them, for a strategy that
  // holds a structure (naive holds none).
  const bool membership = !fat && s.cfg.strategy != Strategy::kNaive;
  const auto commit = [&s, membership, fat](std::size_t k) {
    if (fat) return;
    detail::PrimRecord& r = s.table.prims[s.movers[k].id];
    const Impl::Pending& p = s.pending[k];
    r.shape = p.shape;
    r.box = p.box;
    if (membership) {
      r.fat = p.shape;
      r.fat_box = p.box;
    }
  };

  // 2. The structure. The incremental update where a move stays within the
  // structure's bound; beyond it (guard on), removal and re-insertion.
  // X7 recovery: primitives on the fallback that do not move this step are
  // re-inserted first (a mover is re-inserted in its own update).
  // The octree defers its split and merge decisions from here to the
  // Restructure after the updates (Optimizations::restructure_allowance).
  const bool deferred = s.cfg.strategy == Strategy::kOctree && s.cfg.optimizations.restructure_allowance > 0;
  s.tree.SetDeferred(deferred);
  s.work = WorkInputs{};
  s.work.primitives = s.active;
  s.work.movers = static_cast<std::int64_t>(s.movers.size());
  s.work.nodes = s.UsesTree() ? s.tree.NodesInUse() : 0;
  s.work.depth = s.max_depth;
  s.work.allowance = s.cfg.optimizations.restructure_allowance;
  s.work.queue_capacity = s.tree.QueueCapacity();
  s.work.each_pair_once = s.cfg.optimizations.redundant_test_elimination;
  if (!s.table.overflowed.empty() && s.cfg.strategy != Strategy::kRebuild) {
    for (std::size_t i = 0, n = s.table.overflowed.size(); i < n; ++i) {
      const PrimId id = s.table.overflowed[i];
      if (s.table.prims[id].overflow && s.table.prims[id].moved_step != s.step_no && s.table.prims[id].active) {
        s.work.memberships_before += s.tree.links().CountOf(id);
        s.Reinsert(id);
        s.work.memberships_after += s.tree.links().CountOf(id);
        ++s.work.updated;
      }
    }
  }
  // With a margin (the octree), a shape still inside its membership shape
  // needs no update; one that left it is refitted, and the membership shape
  // moves by the incremental update when that move is within the bound,
  // else by re-insertion (X3, X4 for the membership shape).
  const auto incremental = [&s, &commit, fat](auto& structure, double limit) {
    for (std::size_t k = 0; k < s.movers.size(); ++k) {
      const Impl::Mover& mv = s.movers[k];
      commit(k);
      detail::PrimRecord& r = s.table.prims[mv.id];
      s.work.memberships_before += structure.links().CountOf(mv.id);
      if (r.overflow) {
        s.Reinsert(mv.id);
        ++s.step.reinsertions;
      } else if (mv.displacement > limit && s.cfg.speed_guard) {
        structure.Remove(mv.id);
        if (fat) s.Refit(r);
        structure.Insert(mv.id);
        ++s.step.reinsertions;
      } else if (fat) {
        s.MoveMembership(mv.id);  // the octree only: fat needs a margin, which only the octree has
      } else {
        structure.Update(mv.id);
      }
      s.work.memberships_after += structure.links().CountOf(mv.id);
    }
    s.work.updated += static_cast<std::int64_t>(s.movers.size());
  };
  switch (s.cfg.strategy) {
    case Strategy::kOctree:
      incremental(s.tree, bound);
      if (s.cfg.planted_ignore_allowance) s.tree.RestructureAll();  // test-only bug
      else s.tree.Restructure(s.cfg.optimizations.restructure_allowance);
      break;
    case Strategy::kRebuild:
      for (std::size_t k = 0; k < s.movers.size(); ++k) commit(k);
      s.tree.Clear();
      for (PrimId id = 0; id < NumPrimitives(); ++id)
        if (s.table.prims[id].active) s.tree.Insert(id);
      break;
    case Strategy::kReinsert:
      for (std::size_t k = 0; k < s.movers.size(); ++k) {
        s.tree.Remove(s.movers[k].id);  // removal walks the old shape's leaves
        commit(k);
        s.tree.Insert(s.movers[k].id);
        ++s.step.reinsertions;
      }
      break;
    case Strategy::kNaive:
      for (std::size_t k = 0; k < s.movers.size(); ++k) commit(k);
      break;
    case Strategy::kGrid: incremental(s.grid, s.grid_guard_bound); break;
  }
  s.tree.SetDeferred(false);
  if (!s.table.overflowed.empty()) s.CompactOverflowed();
  s.step.fallback_prims = s.table.overflowed.size();
  for (const PrimId id : s.table.overflowed) s.Push(s.events, IndexEvent{EventKind::kBudget, id, 0.0, 0.0});
  if (s.step.budget_refusals > 0) s.Push(s.events, IndexEvent{EventKind::kBudget, -1, 0.0, 0.0});

  // 3. The pairs: fresh ones for the changed primitives; carried ones (both
  // members unchanged, one of them listed) from the previous report, which
  // held every pair of a primitive listed then. The two sets are disjoint.
  s.CollectPairs();
  if (s.step.unchanged > 0) {
    s.merged.clear();
    auto fresh = s.pairs.begin();
    const auto& prims = s.table.prims;
    for (const PairHit& h : s.prev_pairs) {
      const detail::PrimRecord &ra = prims[h.a], &rb = prims[h.b];
      if (ra.moved_step == s.step_no || rb.moved_step == s.step_no || !ra.active || !rb.active) continue;
      if (ra.listed_step != s.step_no && rb.listed_step != s.step_no) continue;
      for (; fresh != s.pairs.end() && (fresh->a < h.a || (fresh->a == h.a && fresh->b < h.b)); ++fresh) s.Push(s.merged, *fresh);
      s.Push(s.merged, h);
    }
    for (; fresh != s.pairs.end(); ++fresh) s.Push(s.merged, *fresh);
    std::swap(s.pairs, s.merged);
  }
  s.totals.Add(s.step);
  return StepReport{std::span<const PairHit>(s.pairs), std::span<const IndexEvent>(s.events), s.step};
}

bool Index::Validate(std::string* why) const {
  const Impl& s = *impl_;
  for (PrimId id = 0; id < NumPrimitives(); ++id) {
    const auto& r = s.table.prims[id];
    if (r.active && !r.shape.IsWellFormed()) {
      if (why) *why = "primitive " + std::to_string(id) + " is malformed";
      return false;
    }
    // X2: the shape lies inside the membership shape.
    if (r.active && !r.overflow && s.UsesTree() && !s.FatHolds(r)) {
      if (why) *why = "primitive " + std::to_string(id) + " is not inside its membership shape";
      return false;
    }
  }
  if (s.UsesTree()) return s.tree.Validate(why);
  if (s.cfg.strategy == Strategy::kGrid) return s.grid.Validate(why);
  return true;
}

TreeStats Index::Stats() const {
  const Impl& s = *impl_;
  if (s.UsesTree()) return s.tree.Stats();
  TreeStats t;
  if (s.cfg.strategy == Strategy::kGrid) {
    long members = 0;
    int nonempty = 0;
    t.nodes = t.leaves = s.grid.NumCells();
    for (int c = 0; c < s.grid.NumCells(); ++c) {
      const int k = s.grid.links().CountIn(c);
      members += k;
      if (k) ++nonempty;
      else ++t.empty_leaves;
    }
    int active = 0;
    for (const auto& r : s.table.prims) active += r.active;
    t.mean_prims_per_nonempty_leaf = nonempty ? double(members) / nonempty : 0;
    t.mean_leaves_per_prim = active ? double(members) / active : 0;
  }
  return t;
}

bool Index::BudgetReached() const noexcept {
  return !impl_->table.overflowed.empty() || (impl_->UsesTree() && impl_->tree.Saturated());
}
bool Index::OnFallback(PrimId id) const {
  return id >= 0 && id < NumPrimitives() && impl_->table.prims[id].overflow;
}
const WorkInputs& Index::LastStepWork() const noexcept { return impl_->work; }
int Index::PendingDecisions() const noexcept { return impl_->tree.PendingDecisions(); }

WorkInputs Index::SceneWork(bool fallback) const {
  const Impl& s = *impl_;
  WorkInputs w;
  const double e = s.cfg.min_edge_m;
  std::int64_t moving = 0, cells = 0;
  for (const auto& r : s.table.prims) {
    if (!r.active) continue;
    ++w.primitives;
    if (!r.moving) continue;
    ++moving;
    // The membership shape's extent along an axis: at most the shape's
    // diameter (the core's length plus twice the radius, in any
    // orientation), plus the margin on both sides for a membership box.
    const Primitive& f = r.shape;
    const double core = f.kind == CoreKind::kBox ? 2.0 * f.half.norm() : (f.b - f.a).norm();
    const double d = core + 2.0 * f.radius + 2.0 * s.fat_margin_m;
    const double per_axis = std::floor(d / e) + 3.0;
    const double g = std::min(per_axis * per_axis * per_axis, static_cast<double>(s.entry_budget));
    cells = std::min<std::int64_t>(s.entry_budget, cells + static_cast<std::int64_t>(g));
  }
  const std::int64_t budget = s.entry_budget;
  w.movers = moving;
  w.updated = fallback ? w.primitives : moving;
  w.memberships_before = fallback ? budget : std::min(budget, cells);
  w.memberships_after = w.memberships_before;
  w.nodes = 1 + 8 * ((s.node_budget - 1) / 8);  // the root and whole blocks of eight within the budget
  w.depth = s.max_depth;
  w.allowance = s.cfg.optimizations.restructure_allowance;
  w.queue_capacity = s.tree.QueueCapacity();
  w.each_pair_once = s.cfg.optimizations.redundant_test_elimination;
  return w;
}

int Index::NodePoolSize() const noexcept { return impl_->UsesTree() ? impl_->tree.PoolSize() : 0; }
const Counters& Index::Totals() const noexcept { return impl_->totals; }
const IndexConfig& Index::Config() const noexcept { return impl_->cfg; }
int Index::NumPrimitives() const noexcept { return static_cast<int>(impl_->table.prims.size()); }
double Index::StepDisplacement(PrimId id) const noexcept {
  const Impl& s = *impl_;
  const auto i = static_cast<std::size_t>(id);
  if (id < 0 || i >= s.table.prims.size() || s.step_no == 0 || s.table.prims[i].listed_step != s.step_no)
    return std::numeric_limits<double>::quiet_NaN();
  return s.step_disp[i];
}
const Primitive& Index::Shape(PrimId id) const { return impl_->table.prims.at(id).shape; }
const Primitive& Index::MembershipShape(PrimId id) const {
  const detail::PrimRecord& r = impl_->table.prims.at(id);
  return impl_->cfg.strategy == Strategy::kNaive ? r.shape : r.fat;  // naive holds no structure
}
bool Index::IsCompatible(PrimId a, PrimId b) const { return impl_->compatible.Contains(a, b); }
bool Index::IsActive(PrimId id) const {
  return id >= 0 && id < NumPrimitives() && impl_->table.prims[id].active;
}

std::vector<Cell> Index::LocationsOf(PrimId id) const {
  const Impl& s = *impl_;
  std::vector<Cell> out;
  if (s.cfg.strategy == Strategy::kNaive) return out;
  const detail::Membership& links = s.UsesTree() ? s.tree.links() : s.grid.links();
  for (std::int32_t e = links.FirstOf(id); e != detail::kNull; e = links.At(e).next_p) {
    const std::int32_t c = links.At(e).container;
    out.push_back(s.UsesTree() ? s.tree.node(c).cell() : s.grid.CellOf(c));
  }
  return out;
}

std::vector<std::pair<Cell, std::vector<PrimId>>> Index::Leaves() const {
  const Impl& s = *impl_;
  std::vector<std::pair<Cell, std::vector<PrimId>>> out;
  const auto members = [](const detail::Membership& links, std::int32_t c) {
    std::vector<PrimId> v;
    for (std::int32_t e = links.FirstIn(c); e != detail::kNull; e = links.At(e).next_c) v.push_back(links.At(e).prim);
    std::sort(v.begin(), v.end());
    return v;
  };
  if (s.UsesTree()) {
    for (int i = 0; i < s.tree.NumNodeSlots(); ++i)
      if (s.tree.node(i).in_use && !s.tree.node(i).IsSplit())
        out.emplace_back(s.tree.node(i).cell(), members(s.tree.links(), i));
  } else if (s.cfg.strategy == Strategy::kGrid) {
    for (int c = 0; c < s.grid.NumCells(); ++c) out.emplace_back(s.grid.CellOf(c), members(s.grid.links(), c));
  }
  return out;
}

void Index::SetCheckCounterForTest(std::uint64_t value) { impl_->tree.SetCheckCounter(value); }

}  // namespace octoguard
