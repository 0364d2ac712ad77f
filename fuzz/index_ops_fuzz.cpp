// libFuzzer target: the index's operation sequences. The bytes choose a
// configuration (minimum edge, N, every optimization switch, and in one run
// in two tight node and membership budgets, X7) and a sequence of
// operations: add, remove, move within the speed bound, move beyond it, set
// a compatible pair or clear it (a pair already set is cleared), change N,
// step. Every strategy runs side by side with a
// reference (naive, every optimization off, no budget); after every step the
// pairs must be identical (X1) and Validate() must hold (X2). A divergence
// aborts with the step and the strategy and, where the exact oracle is built,
// writes the sequence as a case file (property X1: the failing strategy beside
// the reference; OCTOGUARD_FUZZ_CASE_OUT, default index_ops-finding.case.json)
// that `octoguard reproduce` replays and `--shrink` minimizes.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "fuzz_bytes.h"
#include "fuzz_check.h"
#include "octoguard/core/index.h"
#ifdef OCTOGUARD_FUZZ_HAVE_ORACLE
#include "replay.h"
#endif

using namespace octoguard;

namespace {

using fuzzing::Bytes;

Primitive RandomShape(Bytes& b) {
  const int kind = b.Int(0, 2);
  const Vec3 c = b.Point256(3.0);
  const double r = b.Int(0, 64) / 256.0;
  if (kind == 0) return Primitive::Sphere(c, r).value();
  if (kind == 1) return Primitive::Capsule(c, c + b.Point256(0.75), r).value();
  // Reads sequenced (z, y, x: the order GCC gave the committed corpus); the
  // order of a call's arguments is unspecified, and clang's differs.
  const double hz = b.Int(0, 96) / 256.0, hy = b.Int(0, 96) / 256.0, hx = b.Int(0, 96) / 256.0;
  const Vec3 h(hx, hy, hz);
  return Primitive::Box(c, Mat3::Identity(), h, r).value();
}

// The shape moved by d (every point moves by |d|).
Primitive Moved(const Primitive& p, const Vec3& d) {
  Primitive q = p;
  q.a += d;
  q.b += d;
  return q;
}

std::vector<std::pair<PrimId, PrimId>> Pairs(const StepReport& r) {
  std::vector<std::pair<PrimId, PrimId>> out;
  for (const PairHit& h : r.pairs) out.emplace_back(h.a, h.b);
  return out;
}

// The negative control (docs/fuzzing.md): with OCTOGUARD_FUZZ_PLANTED set,
// every index but the reference has the planted bug of the octree's update
// (edge and corner neighbours skipped); the target must find it.
bool Planted() {
  static const bool planted = std::getenv("OCTOGUARD_FUZZ_PLANTED") != nullptr;
  return planted;
}

// The operations so far, as a case file's cycles: each step's moves, with
// the operations since the step before.
struct OpLog {
#ifdef OCTOGUARD_FUZZ_HAVE_ORACLE
  std::vector<std::vector<oracle::CaseOp>> ops;
  std::vector<std::vector<Move>> steps;
  std::vector<oracle::CaseOp> pending;
  void Add(const Primitive& p, bool moving) { pending.push_back({oracle::CaseOp::Kind::kAdd, p, moving, -1, -1, 0}); }
  void Remove(int id) { pending.push_back({oracle::CaseOp::Kind::kRemove, Primitive{}, false, id, -1, 0}); }
  void Compatible(int a, int b, bool set) {
    pending.push_back({set ? oracle::CaseOp::Kind::kCompatible : oracle::CaseOp::Kind::kClearCompatible, Primitive{}, false, a, b, 0});
  }
  void SplitThreshold(int n) { pending.push_back({oracle::CaseOp::Kind::kSplitThreshold, Primitive{}, false, -1, -1, n}); }
  void Step(const std::vector<Move>& moves) {
    ops.push_back(std::move(pending));
    pending.clear();
    steps.push_back(moves);
  }
#else
  void Add(const Primitive&, bool) {}
  void Remove(int) {}
  void Compatible(int, int, bool) {}
  void SplitThreshold(int) {}
  void Step(const std::vector<Move>&) {}
#endif
};

// A finding in the index configured as `cfg`: the sequence as a case file
// (operations not yet followed by a step end in a cycle with no moves).
[[noreturn]] void Found(const std::string& what, const OpLog& log, const IndexConfig& cfg) {
#ifdef OCTOGUARD_FUZZ_HAVE_ORACLE
  oracle::Case c;
  c.property = "X1";
  c.config = cfg;
  c.ops = log.ops;
  c.steps = log.steps;
  if (!log.pending.empty()) {
    c.ops.push_back(log.pending);
    c.steps.emplace_back();
  }
  const char* out = std::getenv("OCTOGUARD_FUZZ_CASE_OUT");
  const std::string path = out ? out : "index_ops-finding.case.json";
  std::ofstream(path) << oracle::WriteCase(c);
  fuzzing::Finding(what + " (case file " + path + ": octoguard reproduce " + path + " --shrink small.json)");
#else
  (void)log;
  (void)cfg;
  fuzzing::Finding(what);
#endif
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  IndexConfig base;
  base.origin_m = Vec3::Constant(-4);
  base.root_edge_m = 8;
  base.min_edge_m = std::ldexp(8.0, -b.Int(2, 5));  // 2 m .. 1/4 m: deep enough to split, cheap to validate
  base.split_threshold = b.Int(1, 12);
  base.grid_cells = b.Int(2, 16);
  base.buffer_m = b.Int(0, 16) / 256.0;
  const bool tight = b.U8() % 2;
  std::vector<Index> ix;
  for (const Strategy s : kAllStrategies) {
    IndexConfig c = base;
    c.strategy = s;
    const std::uint8_t opt = b.U8();
    c.optimizations = Optimizations{(opt & 1) != 0, (opt & 2) != 0, (opt & 4) != 0, (opt & 8) != 0, (opt & 16) != 0};
    c.optimizations.split_must_pay = (opt & 32) != 0;  // the paying split rule (d) (the index's default) or the rule without it
    if (opt & 64) c.optimizations.moving_membership_weight = 1;  // (d) with every membership weighed alike
    c.planted_skip_diagonal_neighbours = Planted();
    c.reserve_nodes = 1024;
    c.reserve_entries = 4096;
    if (tight) {
      c.node_budget = b.Int(9, 200);
      c.entry_budget = b.Int(8, 400);
    }
    ix.push_back(Index::Create(c).value());
  }
  IndexConfig rc = base;
  rc.strategy = Strategy::kNaive;
  rc.optimizations = Optimizations{false, false, false, false, false};
  ix.push_back(Index::Create(rc).value());
  const std::size_t ref = ix.size() - 1;

  std::vector<Primitive> shape;  // unextended, per id
  std::vector<bool> moving, active;
  OpLog log;
  for (int op = 0; op < 120 && !b.empty(); ++op) {
    const int what = b.Int(0, 9);
    if (what <= 2) {  // add (at most 24 primitives: the search is in the operations, not the size)
      const Primitive p = RandomShape(b);
      if (shape.size() >= 24) continue;
      const bool mv = b.U8() % 3 != 0;
      std::vector<bool> ok;
      for (auto& x : ix) ok.push_back(x.Add(p, mv ? Mobility::kMoving : Mobility::kStatic).ok());
      if (!ok[ref]) continue;  // outside the workspace: refused by every index alike (no id)
      const auto id = static_cast<PrimId>(shape.size());
      log.Add(p, mv);
      shape.push_back(p);
      moving.push_back(mv);
      active.push_back(true);
      for (std::size_t s = 0; s < ix.size(); ++s) {
        if (!ok[s] && ix[s].NumPrimitives() != static_cast<int>(shape.size()))
          Found("a refused add did not keep the ids aligned", log, ix[s].Config());
        if (ok[s] != ok[ref]) {  // a budget refusal in one index: take it out of the others too
          for (auto& x : ix)
            if (x.IsActive(id)) (void)x.Remove(id);
          log.Remove(id);
          active[id] = false;
          break;
        }
      }
    } else if (what == 3 && !shape.empty()) {  // remove
      const auto id = static_cast<PrimId>(b.U8() % shape.size());
      if (!active[id]) continue;
      log.Remove(id);
      for (auto& x : ix)
        if (!x.Remove(id).ok()) Found("remove of an active primitive refused", log, x.Config());
      active[id] = false;
    } else if (what == 4 && shape.size() >= 2) {  // a compatible pair set, or cleared when it is set
      const auto a = static_cast<PrimId>(b.U8() % shape.size()), c = static_cast<PrimId>(b.U8() % shape.size());
      if (a == c) continue;
      const bool set = !ix[ref].IsCompatible(a, c);
      log.Compatible(a, c, set);
      for (auto& x : ix) (void)(set ? x.SetCompatible(a, c) : x.ClearCompatible(a, c));
    } else if (what == 5) {  // change N
      const int n = b.Int(1, 12);
      log.SplitThreshold(n);
      for (auto& x : ix) (void)x.SetSplitThreshold(n);
    } else {  // a step: some movers listed, moved within the bound or (rarely) beyond it
      std::vector<Move> moves;
      for (std::size_t id = 0; id < shape.size(); ++id) {
        if (!active[id] || !moving[id]) continue;
        const std::uint8_t how = b.U8();
        if (how % 4 == 0) continue;  // not listed
        if (how % 4 != 1) {          // 1: listed unchanged
          const double scale = how >= 250 ? 3.0 : 0.99 / std::sqrt(3.0);
          const int dz = b.Int(-64, 64), dy = b.Int(-64, 64), dx = b.Int(-64, 64);  // sequenced, as above
          const Vec3 d = Vec3(dx, dy, dz) / 64.0 * base.min_edge_m * scale;
          const Primitive next = Moved(shape[id], d);
          if ((BoundsOf(next.Inflated(base.buffer_m)).hi.array() >= 3.9).any() ||
              (BoundsOf(next.Inflated(base.buffer_m)).lo.array() <= -3.9).any())
            continue;  // stay inside the workspace
          shape[id] = next;
        }
        moves.push_back({static_cast<PrimId>(id), shape[id]});
      }
      log.Step(moves);
      const auto want = Pairs(ix[ref].Step(moves));
      for (std::size_t s = 0; s < ref; ++s) {
        const StepReport rep = ix[s].Step(moves);
        const auto got = Pairs(rep);
        // X8: the octree's step within its work bound (proofs/work-bound.md).
        if (kAllStrategies[s] == Strategy::kOctree)
          if (const char* over = ExceedsBound(rep.counters, BoundWork(ix[s].LastStepWork())))
            Found(std::string("op ") + std::to_string(op) + ", octree: " + over + " above the work bound", log,
                  ix[s].Config());
        std::string why;
        if (!ix[s].Validate(&why))
          Found(std::string("op ") + std::to_string(op) + ", " + ToString(kAllStrategies[s]) + ": Validate fails: " + why,
                log, ix[s].Config());
        if (got != want)
          Found(std::string("op ") + std::to_string(op) + ", " + ToString(kAllStrategies[s]) + ": " +
                    std::to_string(got.size()) + " pairs, the reference " + std::to_string(want.size()),
                log, ix[s].Config());
      }
    }
  }
  return 0;
}
