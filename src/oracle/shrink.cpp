// Shrinking a case file (shrink.h): greedy reductions kept while the replay
// diverges the same way.
#include "shrink.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace octoguard::oracle {

namespace {

int NumIds(const Case& c) {
  int n = static_cast<int>(c.prims.size());
  for (const auto& cyc : c.ops)
    for (const CaseOp& op : cyc) n += op.kind == CaseOp::Kind::kAdd;
  return n;
}

// The shape of primitive `id` as the case gives it first: an initial
// primitive, or the shape of its add.
Primitive* FirstShape(Case& c, int id) {
  if (id < static_cast<int>(c.prims.size())) return &c.prims[id].first;
  int next = static_cast<int>(c.prims.size());
  for (auto& cyc : c.ops)
    for (CaseOp& op : cyc)
      if (op.kind == CaseOp::Kind::kAdd && next++ == id) return &op.shape;
  return nullptr;
}

// The case without primitive `drop` (an initial one or an add): every later
// id is one less, and what names `drop` goes.
Case WithoutPrimitive(const Case& c, int drop) {
  Case o = c;
  const auto renum = [drop](int id) { return id > drop ? id - 1 : id; };
  if (drop < static_cast<int>(c.prims.size())) o.prims.erase(o.prims.begin() + drop);
  o.compatible.clear();
  for (const auto& [a, b] : c.compatible)
    if (a != drop && b != drop) o.compatible.emplace_back(renum(a), renum(b));
  int next = static_cast<int>(c.prims.size());
  for (auto& cyc : o.ops) {
    std::vector<CaseOp> kept;
    for (CaseOp op : cyc) {
      if (op.kind == CaseOp::Kind::kAdd) {
        if (next++ == drop) continue;
      } else if (op.kind == CaseOp::Kind::kRemove) {
        if (op.a == drop) continue;
        op.a = renum(op.a);
      } else if (op.kind == CaseOp::Kind::kCompatible || op.kind == CaseOp::Kind::kClearCompatible) {
        if (op.a == drop || op.b == drop) continue;
        op.a = renum(op.a);
        op.b = renum(op.b);
      }
      kept.push_back(op);
    }
    cyc = kept;
  }
  for (auto& step : o.steps) {
    std::vector<Move> kept;
    for (const Move& m : step)
      if (m.id != drop) kept.push_back({renum(m.id), m.shape});
    step = kept;
  }
  return o;
}

Primitive Rounded(const Primitive& p, double grid) {
  Primitive q = p;
  const auto r = [grid](double x) { return std::round(x / grid) * grid; };
  for (int i = 0; i < 3; ++i) {
    q.a[i] = r(p.a[i]);
    q.b[i] = r(p.b[i]);
    q.half[i] = std::abs(r(p.half[i]));
  }
  q.radius = std::abs(r(p.radius));
  if (p.kind != CoreKind::kSegment) q.b = q.a;
  return q;
}

}  // namespace

namespace {

// The kind of a divergence: a reduction is kept only while the case still
// fails the same way (a smaller case that fails at set-up, e.g. a primitive
// rounded out of the workspace, is another failure, not a smaller one).
std::string KindOf(const std::optional<Divergence>& d) {
  if (!d) return "";
  if (d->cycle < 0) return "set-up";
  for (const char* k : {"reference's invariants", "invariants fail", "does not hold it", "was not reported", "was reported but",
                        "no speed-bound event", "differ from the reference", "ids aligned", "remove of an active"})
    if (d->what.find(k) != std::string::npos) return k;
  return "other";
}

}  // namespace

Case Shrink(const Case& c, int* rounds) {
  int accepted = 0;
  Case best = c;
  const std::string kind = KindOf(Replay(c));
  const auto fails = [&](const Case& x) { return kind != "set-up" && KindOf(Replay(x)) == kind; };
  if (!fails(best)) {
    if (rounds) *rounds = 0;
    return best;
  }
  bool progress = true;
  // A reduction is kept when the smaller case still fails the same way.
  const auto accept = [&](Case&& x) {
    if (!fails(x)) return false;
    best = std::move(x);
    ++accepted;
    progress = true;
    return true;
  };
  while (progress) {
    progress = false;
    // Cycles after the first divergence are never needed.
    if (const auto d = Replay(best); d && d->cycle >= 0 && d->cycle + 1 < static_cast<int>(best.steps.size())) {
      best.steps.resize(d->cycle + 1);
      if (!best.ops.empty()) best.ops.resize(best.steps.size());
      ++accepted;
      progress = true;
    }
    for (int i = NumIds(best) - 1; i >= 0; --i) accept(WithoutPrimitive(best, i));
    for (int t = static_cast<int>(best.steps.size()) - 1; t >= 0; --t) {
      if (best.steps.size() > 1) {
        // The cycle goes; its operations move to the next cycle (ids stay put).
        Case x = best;
        x.steps.erase(x.steps.begin() + t);
        if (!x.ops.empty()) {
          if (t + 1 < static_cast<int>(x.ops.size()))
            x.ops[t + 1].insert(x.ops[t + 1].begin(), x.ops[t].begin(), x.ops[t].end());
          x.ops.erase(x.ops.begin() + t);
        }
        if (accept(std::move(x))) continue;
      }
      // Operations other than adds (an add is a primitive, dropped above).
      if (static_cast<std::size_t>(t) < best.ops.size())
        for (int k = static_cast<int>(best.ops[t].size()) - 1; k >= 0; --k) {
          if (best.ops[t][k].kind == CaseOp::Kind::kAdd) continue;
          Case x = best;
          x.ops[t].erase(x.ops[t].begin() + k);
          accept(std::move(x));
        }
      for (int k = static_cast<int>(best.steps[t].size()) - 1; k >= 0 && best.steps[t].size() > 1; --k) {
        Case x = best;
        x.steps[t].erase(x.steps[t].begin() + k);
        accept(std::move(x));
      }
    }
    // Simpler numbers: one primitive at a time, coarsest grid first; boxes
    // also try the identity rotation.
    for (int i = 0; i < NumIds(best); ++i) {
      for (double grid : {0.5, 0.25, 0.125, 1.0 / 16, 1.0 / 64, 1.0 / 256}) {
        Case x = best;
        bool changed = false;
        const auto simplify = [&](Primitive& p) {
          Primitive q = Rounded(p, grid);
          if (!q.IsWellFormed()) return;
          changed |= !(q.a == p.a && q.b == p.b && q.half == p.half && q.radius == p.radius);
          p = q;
        };
        simplify(*FirstShape(x, i));
        for (auto& step : x.steps)
          for (Move& m : step)
            if (m.id == i) simplify(m.shape);
        if (changed && accept(std::move(x))) break;
      }
      if (const Primitive* first = FirstShape(best, i); first->kind == CoreKind::kBox && first->R != Mat3::Identity()) {
        Case x = best;
        FirstShape(x, i)->R = Mat3::Identity();
        for (auto& step : x.steps)
          for (Move& m : step)
            if (m.id == i) m.shape.R = Mat3::Identity();
        accept(std::move(x));
      }
    }
  }
  // A simpler configuration, once the world is small: no budgets, the
  // default grid and switches, one reduction at a time.
  const IndexConfig def;
  const Optimizations file_def = CaseFileOptimizations();
  const auto reduce = [&](auto&& change) {
    Case x = best;
    change(x.config);
    if (WriteCase(x) != WriteCase(best)) accept(std::move(x));
  };
  reduce([](IndexConfig& cf) { cf.node_budget = 0; });
  reduce([](IndexConfig& cf) { cf.entry_budget = 0; });
  reduce([&](IndexConfig& cf) { cf.grid_cells = def.grid_cells; });
  for (bool Optimizations::*f : {&Optimizations::redundant_test_elimination, &Optimizations::direction_filter,
                                 &Optimizations::inside_node_check, &Optimizations::bbox_prefilter,
                                 &Optimizations::carry_unchanged, &Optimizations::split_must_pay})
    reduce([&](IndexConfig& cf) { cf.optimizations.*f = file_def.*f; });
  reduce([&](IndexConfig& cf) { cf.optimizations.moving_membership_weight = file_def.moving_membership_weight; });
  if (rounds) *rounds = accepted;
  return best;
}


}  // namespace octoguard::oracle
