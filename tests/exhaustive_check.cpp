// Bounded exhaustive check of the real octree (proofs/README.md, "The bounded
// exhaustive check"): the small-scope hypothesis. For a root of 4 x 4 x 4
// minimum cells, every world of k primitives drawn from a lattice of shapes
// (points, short segments, small boxes, balls; with and without the buffer)
// is built, and the last primitive is moved to every lattice pose within the
// speed bound (|v| < minimum edge), to those at |v| = e (flagged by the
// guard's margin) and to poses one step beyond, and
// back, under every combination of the five optimization switches and each
// split threshold of the bound. After every step the octree must
//   - pass Validate() (every leaf holds each primitive that certainly meets it),
//   - report exactly the pairs of the naive index run in lockstep,
//   - report a speed-bound event for the mover exactly when |v| >= min edge.
// The enumeration runs from small worlds to larger ones, so the first
// failure is a smallest one: it is printed and written as a case file that
// `octoguard reproduce` replays.
//
//   octoguard_exhaustive [--bound quick|large|deep] [--shard I/N] [--planted] [--case-out FILE] [--minutes M]
// Bounds: quick (the default ctest run, about 30 s), large (2 primitives of
// every kind, every combination: about an hour on one core), deep (3
// primitives: hours; shard it). --shard I/N checks the worlds whose number
// is I modulo N (0 <= I < N), so N machines or cores cover the bound together.
// --planted: the negative control: the octree's update skips edge and corner
//   neighbours (IndexConfig::planted_skip_diagonal_neighbours); exit 0 only
//   when the check catches it (and the case file is written).
// --minutes: a time budget for the large bound; the report then says how far
//   it got and the run is "incomplete" (exit 3), never "passed".
// Exit: 0 passed (or, with --planted, caught), 1 a failure (or, with
// --planted, not caught), 2 usage, 3 time budget reached.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <tuple>
#include <string>
#include <unordered_set>
#include <vector>

#include "octoguard/core/geometry.h"
#include "octoguard/core/index.h"
#ifdef OCTOGUARD_HAVE_ORACLE
#include "replay.h"
#endif

namespace {

using octoguard::Index;
using octoguard::IndexConfig;
using octoguard::Mat3;
using octoguard::Mobility;
using octoguard::Move;
using octoguard::Primitive;
using octoguard::PrimId;
using octoguard::Vec3;

constexpr double kRoot = 1.0;          // m: the root cube [0, 1]^3
constexpr double kE = kRoot / 4;       // the minimum edge: 4 x 4 x 4 minimum cells
constexpr int kLattice = 2;            // lattice points per minimum edge: step e/2
constexpr double kH = kE / kLattice;   // the lattice step

enum Kind : int { kPoint, kBall, kSegX, kSegY, kSegZ, kBox, kNumKinds };
const char* const kKindName[kNumKinds] = {"point", "ball", "segment-x", "segment-y", "segment-z", "box"};

Primitive Shape(int kind, const Vec3& p) {
  const double q = kE / 4;
  switch (kind) {
    case kPoint: return Primitive::Sphere(p, 0).value();
    case kBall: return Primitive::Sphere(p, q).value();
    case kSegX: return Primitive::Capsule(p - Vec3(q, 0, 0), p + Vec3(q, 0, 0), 0).value();
    case kSegY: return Primitive::Capsule(p - Vec3(0, q, 0), p + Vec3(0, q, 0), 0).value();
    case kSegZ: return Primitive::Capsule(p - Vec3(0, 0, q), p + Vec3(0, 0, q), 0).value();
    default: return Primitive::Box(p, Mat3::Identity(), Vec3(q, q / 2, q / 2), 0).value();
  }
}

// The shape's bounds, extended by `buffer`, lie inside the root, by the
// index's own test (its bounds are rounded outwards: a point on the root's
// face is outside).
bool InsideRoot(int kind, const Vec3& p, double buffer) {
  return octoguard::AabbInsideCell(octoguard::BoundsOf(Shape(kind, p).Inflated(buffer)), octoguard::Cell{Vec3::Zero(), kRoot});
}

struct Placed {
  int kind;
  int i, j, k;  // lattice coordinates (units of kH)
  [[nodiscard]] Vec3 At() const { return Vec3(i * kH, j * kH, k * kH); }
};

struct Bound {
  const char* name;
  int prims;                       // k: primitives per world (all moving; the last one moves)
  std::vector<int> first_kinds;    // kinds of the other primitives
  int first_step;                  // their lattice step (units of kH)
  std::vector<int> mover_kinds;
  std::vector<int> thresholds;     // N
  std::vector<double> buffers;
  std::vector<int> combos;         // optimization combinations (bit set: that switch off)
  const char* combos_text;
};

Bound MakeBound(const std::string& name) {
  std::vector<int> all(32);
  for (int i = 0; i < 32; ++i) all[i] = i;
  all.push_back(32);  // the default switches with the paying split rule on
  if (name == "large")
    return {"large", 2, {kPoint, kBall, kBox}, 2, {kPoint, kSegX, kSegZ, kBox}, {1, 2}, {0.0, kE / 8},
            all, "all 32 combinations of the five switches, and split_must_pay on"};
  if (name == "deep")
    return {"deep", 3, {kPoint, kBox}, 2, {kPoint, kSegX, kBox}, {1, 2}, {0.0, kE / 8},
            all, "all 32 combinations of the five switches, and split_must_pay on"};
  // quick: every switch on, and each of the five off on its own.
  return {"quick", 2, {kPoint}, 2, {kPoint, kBox}, {1}, {0.0, kE / 8}, {0, 1, 2, 4, 8, 16, 32},
          "all on, each of the five off alone, and split_must_pay on (7 combinations)"};
}

// Moves in lattice units: within the bound (|v| < e), at it (|v| = e: the 6
// axis moves of 2 steps) and one step beyond (each of the 26 directions at 3
// lattice steps: 1.5 e to 2.6 e).
struct LatticeMove {
  int a, b, c;
  bool beyond;
};
std::vector<LatticeMove> Moves() {
  std::vector<LatticeMove> out;
  for (int a = -kLattice; a <= kLattice; ++a)
    for (int b = -kLattice; b <= kLattice; ++b)
      for (int c = -kLattice; c <= kLattice; ++c)
        if ((a || b || c) && a * a + b * b + c * c <= kLattice * kLattice)
          // |v| = e exactly is flagged: the guard's margin (delta > e (1 - 1e-12),
          // proofs/octree-completeness.md) counts the bound itself as beyond.
          out.push_back({a, b, c, a * a + b * b + c * c == kLattice * kLattice});
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c)
        if (a || b || c) out.push_back({3 * a, 3 * b, 3 * c, true});
  return out;
}

octoguard::Optimizations Combo(int bits) {  // bit set: that switch off; 0 = all on
  octoguard::Optimizations o;
  o.redundant_test_elimination = !(bits & 1);
  o.direction_filter = !(bits & 2);
  o.inside_node_check = !(bits & 4);
  o.bbox_prefilter = !(bits & 8);
  o.carry_unchanged = !(bits & 16);
  o.split_must_pay = (bits & 32) != 0;  // bit set: rule (d) (the index's default); clear: the rule without it
  return o;
}
std::string ComboText(int bits) {
  if (bits == 0) return "all optimizations on";
  static const char* names[5] = {"redundant_test_elimination", "direction_filter", "inside_node_check", "bbox_prefilter",
                                 "carry_unchanged"};
  std::string s;
  for (int b = 0; b < 5; ++b)
    if (bits & (1 << b)) s += (s.empty() ? "" : ", ") + std::string(names[b]);
  if (bits == 32) return "split_must_pay on";
  return s + " off" + ((bits & 32) ? ", split_must_pay on" : "");
}

std::uint64_t Mix(std::uint64_t h, std::uint64_t x) {
  h ^= x + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  return h;
}
// The octree's state: its leaves (cell, members).
std::uint64_t Signature(const Index& ix) {
  std::uint64_t h = 0;
  for (const auto& [cell, members] : ix.Leaves()) {
    h = Mix(h, static_cast<std::uint64_t>(std::llround(cell.lo.x() / kH)));
    h = Mix(h, static_cast<std::uint64_t>(std::llround(cell.lo.y() / kH)));
    h = Mix(h, static_cast<std::uint64_t>(std::llround(cell.lo.z() / kH)));
    h = Mix(h, static_cast<std::uint64_t>(std::llround(cell.edge / kH)));
    for (const PrimId m : members) h = Mix(h, static_cast<std::uint64_t>(m) + 1000);
    h = Mix(h, 77);
  }
  return h;
}

struct Failure {
  std::string what;
  IndexConfig config;
  int combo = 0;  // the optimization combination (Combo's bits)
  std::vector<Placed> world;
  Placed to{};
  bool back = false;  // the failing step was the return move
};

struct Stats {
  std::uint64_t worlds = 0, configs = 0, moves_within = 0, moves_beyond = 0, steps = 0;
  std::unordered_set<std::uint64_t> states;
};

class Checker {
 public:
  Checker(const Bound& b, bool planted, int shard, int shards)
      : b_(b), planted_(planted), shard_(shard), shards_(shards), moves_(Moves()) {}

  // Runs the bound; false at the first failure (in failure_) or when the
  // deadline passes (timed_out_). Worlds run from fewer primitives to more,
  // and each world under every threshold, buffer and optimization
  // combination before the next: the first failure is at a smallest world.
  bool Run(std::chrono::steady_clock::time_point deadline) {
    deadline_ = deadline;
    for (int k = 2; k <= b_.prims; ++k) {
      std::vector<Placed> world;
      if (!Worlds(k, &world)) return false;
    }
    return true;
  }

  const Stats& stats() const { return stats_; }
  const std::optional<Failure>& failure() const { return failure_; }
  bool timed_out() const { return timed_out_; }
  int combos() const { return __builtin_popcountll(combos_seen_); }

 private:
  // Every world of k primitives: the first k-1 in non-decreasing order (no
  // permutation twice), the mover last.
  bool Worlds(int k, std::vector<Placed>* world) {
    const double buffer = *std::max_element(b_.buffers.begin(), b_.buffers.end());
    const int lim = kLattice * 4;  // lattice coordinates 0..8
    if (static_cast<int>(world->size()) == k - 1) {
      for (const int kind : b_.mover_kinds)
        for (int i = 0; i <= lim; ++i)
          for (int j = 0; j <= lim; ++j)
            for (int l = 0; l <= lim; ++l) {
              const Placed m{kind, i, j, l};
              if (!InsideRoot(kind, m.At(), buffer)) continue;
              world->push_back(m);
              const bool ok = EachConfig(*world);
              world->pop_back();
              if (!ok) return false;
            }
      return true;
    }
    for (const int kind : b_.first_kinds)
      for (int i = 0; i <= lim; i += b_.first_step)
        for (int j = 0; j <= lim; j += b_.first_step)
          for (int l = 0; l <= lim; l += b_.first_step) {
            const Placed p{kind, i, j, l};
            if (!world->empty()) {
              const Placed& q = world->back();
              if (std::tie(p.kind, p.i, p.j, p.k) < std::tie(q.kind, q.i, q.j, q.k)) continue;
            }
            if (!InsideRoot(kind, p.At(), buffer)) continue;
            world->push_back(p);
            const bool ok = Worlds(k, world);
            world->pop_back();
            if (!ok) return false;
          }
    return true;
  }

  bool EachConfig(const std::vector<Placed>& world) {
    if (world_no_++ % shards_ != static_cast<std::uint64_t>(shard_)) return true;  // another shard's
    if ((++stats_.worlds & 255) == 0 && std::chrono::steady_clock::now() > deadline_) {
      timed_out_ = true;
      return false;
    }
    for (const int n : b_.thresholds)
      for (const double buffer : b_.buffers)
        for (const int combo : b_.combos) {
          IndexConfig cfg;
          cfg.origin_m = Vec3::Zero();
          cfg.root_edge_m = kRoot;
          cfg.min_edge_m = kE;
          cfg.split_threshold = n;
          cfg.buffer_m = buffer;
          cfg.optimizations = Combo(combo);
          cfg.planted_skip_diagonal_neighbours = planted_;
          cfg.reserve_primitives = 8;
          cfg.reserve_nodes = 1024;
          cfg.reserve_entries = 1024;
          combos_seen_ |= std::uint64_t{1} << combo;
          ++stats_.configs;
          combo_ = combo;
          if (!World(cfg, world)) return false;
        }
    return true;
  }

  bool World(const IndexConfig& cfg, const std::vector<Placed>& world) {
    IndexConfig naive_cfg = cfg;
    naive_cfg.strategy = octoguard::Strategy::kNaive;
    naive_cfg.planted_skip_diagonal_neighbours = false;
    Index oct = Index::Create(cfg).value();
    Index naive = Index::Create(naive_cfg).value();
    for (const Placed& p : world) {
      const Primitive s = Shape(p.kind, p.At());
      if (!oct.Add(s, Mobility::kMoving) || !naive.Add(s, Mobility::kMoving)) return Fail(cfg, world, p, false, "Add failed");
    }
    std::string why;
    if (!oct.Validate(&why)) return Fail(cfg, world, world.back(), false, "after set-up: " + why);
    stats_.states.insert(Signature(oct));
    const Placed home = world.back();
    const auto mover = static_cast<PrimId>(world.size() - 1);
    std::vector<Move> step;
    for (std::size_t i = 0; i < world.size(); ++i) step.push_back({static_cast<PrimId>(i), Shape(world[i].kind, world[i].At())});
    for (const LatticeMove& v : moves_) {
      const Placed to{home.kind, home.i + v.a, home.j + v.b, home.k + v.c};
      if (!InsideRoot(to.kind, to.At(), cfg.buffer_m)) continue;
      ++(v.beyond ? stats_.moves_beyond : stats_.moves_within);
      for (int leg = 0; leg < 2; ++leg) {  // there and back
        const Placed& at = leg == 0 ? to : home;
        step[mover].shape = Shape(at.kind, at.At());
        const auto ro = oct.Step(step);
        const auto rn = naive.Step(step);
        ++stats_.steps;
        if (!oct.Validate(&why)) return Fail(cfg, world, to, leg == 1, "Validate: " + why);
        if (!std::equal(ro.pairs.begin(), ro.pairs.end(), rn.pairs.begin(), rn.pairs.end(),
                        [](const auto& x, const auto& y) { return x.a == y.a && x.b == y.b; }))
          return Fail(cfg, world, to, leg == 1,
                      "pairs differ from naive's: octree " + std::to_string(ro.pairs.size()) + ", naive " +
                          std::to_string(rn.pairs.size()));
        const bool flagged = std::any_of(ro.events.begin(), ro.events.end(), [&](const auto& e) {
          return e.kind == octoguard::EventKind::kSpeedBound && e.id == mover;
        });
        if (flagged != v.beyond)
          return Fail(cfg, world, to, leg == 1,
                      v.beyond ? "a move beyond the speed bound was not reported" : "a move within the bound was reported");
        if (leg == 0) stats_.states.insert(Signature(oct));
      }
    }
    return true;
  }

  bool Fail(const IndexConfig& cfg, const std::vector<Placed>& world, const Placed& to, bool back, const std::string& what) {
    failure_ = Failure{what, cfg, combo_, world, to, back};
    return false;
  }

  const Bound& b_;
  bool planted_;
  int shard_, shards_;
  std::uint64_t world_no_ = 0;
  int combo_ = 0;  // the combination of the run in progress
  std::vector<LatticeMove> moves_;
  Stats stats_;
  std::optional<Failure> failure_;
  bool timed_out_ = false;
  std::uint64_t combos_seen_ = 0;
  std::chrono::steady_clock::time_point deadline_;
};

std::string PlacedText(const Placed& p) {
  char b[160];
  std::snprintf(b, sizeof b, "%s at (%g, %g, %g) m", kKindName[p.kind], p.At().x(), p.At().y(), p.At().z());
  return b;
}

void PrintFailure(const Failure& f) {
  std::printf("exhaustive: FAILED: %s\n", f.what.c_str());
  std::printf("  world (root [0, 1]^3 m, minimum edge %g m, N = %d, buffer %g m, %s):\n", kE, f.config.split_threshold,
              f.config.buffer_m, ComboText(f.combo).c_str());
  for (std::size_t i = 0; i < f.world.size(); ++i)
    std::printf("    primitive %zu: %s%s\n", i, PlacedText(f.world[i]).c_str(), i + 1 == f.world.size() ? " (the mover)" : "");
  std::printf("  move: primitive %zu to %s%s\n", f.world.size() - 1, PlacedText(f.to).c_str(), f.back ? ", then back (the return failed)" : "");
}

bool WriteCaseFile(const Failure& f, const std::string& path) {
#ifdef OCTOGUARD_HAVE_ORACLE
  octoguard::oracle::Case c;
  c.property = "P6";
  c.config = f.config;
  for (const Placed& p : f.world) c.prims.emplace_back(Shape(p.kind, p.At()), true);
  const auto mover = static_cast<PrimId>(f.world.size() - 1);
  c.steps.push_back({{mover, Shape(f.to.kind, f.to.At())}});
  if (f.back) c.steps.push_back({{mover, Shape(f.world.back().kind, f.world.back().At())}});
  std::ofstream out(path);
  out << octoguard::oracle::WriteCase(c);
  out.close();
  if (!out) {
    std::fprintf(stderr, "exhaustive: cannot write %s\n", path.c_str());
    return false;
  }
  std::printf("exhaustive: case file %s (replay: octoguard reproduce %s)\n", path.c_str(), path.c_str());
  return true;
#else
  (void)f;
  std::fprintf(stderr, "exhaustive: built without the oracle: no case file for %s\n", path.c_str());
  return false;
#endif
}

}  // namespace

int main(int argc, char** argv) {
  std::string bound = "quick", case_out;
  bool planted = false;
  double minutes = 0;
  int shard = 0, shards = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--bound" && i + 1 < argc) bound = argv[++i];
    else if (a == "--planted") planted = true;
    else if (a == "--case-out" && i + 1 < argc) case_out = argv[++i];
    else if (a == "--minutes" && i + 1 < argc) minutes = std::atof(argv[++i]);
    else if (a == "--shard" && i + 1 < argc && std::sscanf(argv[i + 1], "%d/%d", &shard, &shards) == 2 && shards >= 1 &&
             shard >= 0 && shard < shards)
      ++i;
    else {
      std::fprintf(stderr, "usage: octoguard_exhaustive [--bound quick|large|deep] [--shard I/N] [--planted] [--case-out FILE] [--minutes M]\n");
      return 2;
    }
  }
  if (bound != "quick" && bound != "large" && bound != "deep") {
    std::fprintf(stderr, "exhaustive: unknown bound '%s' (quick, large or deep)\n", bound.c_str());
    return 2;
  }
  const Bound b = MakeBound(bound);
  std::printf("exhaustive: bound %s: root 4 x 4 x 4 minimum cells (e = %g m), lattice step e/%d, up to %d primitives, "
              "N in {", b.name, kE, kLattice, b.prims);
  for (std::size_t i = 0; i < b.thresholds.size(); ++i) std::printf("%s%d", i ? ", " : "", b.thresholds[i]);
  std::printf("}, buffer in {");
  for (std::size_t i = 0; i < b.buffers.size(); ++i) std::printf("%s%g", i ? ", " : "", b.buffers[i]);
  std::printf("} m, optimizations: %s%s\n", b.combos_text, planted ? "; PLANTED BUG: diagonal neighbours skipped" : "");
  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = minutes > 0 ? t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                               std::chrono::duration<double>(minutes * 60))
                                    : std::chrono::steady_clock::time_point::max();
  if (shards > 1) std::printf("exhaustive: shard %d of %d (worlds numbered %d modulo %d)\n", shard, shards, shard, shards);
  Checker c(b, planted, shard, shards);
  const bool ok = c.Run(deadline);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Stats& s = c.stats();
  std::printf("exhaustive: %llu worlds x %zu configurations = %llu runs, %zu distinct octree states, %llu moves within the "
              "bound and %llu at or beyond it (%llu steps, there and back), %d optimization combinations, %.1f s\n",
              static_cast<unsigned long long>(s.worlds), b.thresholds.size() * b.buffers.size() * b.combos.size(),
              static_cast<unsigned long long>(s.configs), s.states.size(), static_cast<unsigned long long>(s.moves_within),
              static_cast<unsigned long long>(s.moves_beyond), static_cast<unsigned long long>(s.steps), c.combos(), secs);
  if (c.timed_out()) {
    std::printf("exhaustive: INCOMPLETE: the time budget of %g min ran out before the bound was covered\n", minutes);
    return 3;
  }
  if (ok) {
    if (planted) {
      std::printf("exhaustive: negative control NOT caught: the planted bug survived the whole bound\n");
      return 1;
    }
    std::printf("exhaustive: passed: every step valid, pairs identical to naive's, speed-bound events exactly at and beyond the bound\n");
    return 0;
  }
  PrintFailure(*c.failure());
  const bool written = case_out.empty() || WriteCaseFile(*c.failure(), case_out);
  if (planted) {
    std::printf("exhaustive: negative control caught: the planted bug fails the check at the smallest world above\n");
    return written ? 0 : 1;
  }
  return 1;
}
