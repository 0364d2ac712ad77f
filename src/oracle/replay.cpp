// The replay of a case file against the exact oracle (replay.h).
#include "replay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <span>

#include "oracle.h"

namespace octoguard::oracle {
namespace {

std::string CellText(const Cell& c) {
  char b[160];
  std::snprintf(b, sizeof b, "leaf [%.9g, %.9g, %.9g] edge %.9g", c.lo.x(), c.lo.y(), c.lo.z(), c.edge);
  return b;
}

double VertexDisplacement(const Primitive& from, const Primitive& to) {
  double d = std::max((to.a - from.a).norm(), (to.b - from.b).norm());
  if (from.kind == CoreKind::kBox) {
    for (int v = 0; v < 8; ++v) {
      const Vec3 s((v & 1) ? 1 : -1, (v & 2) ? 1 : -1, (v & 4) ? 1 : -1);
      d = std::max(d, (to.a + to.R * s.cwiseProduct(to.half) - from.a - from.R * s.cwiseProduct(from.half)).norm());
    }
  }
  return d + std::abs(to.radius - from.radius);
}

}  // namespace


namespace {

std::optional<std::string> MissingMember(const Index& ix, int* id_out, Cell* cell_out) {
  for (const auto& [cell, members] : ix.Leaves()) {
    for (int id = 0; id < ix.NumPrimitives(); ++id) {
      if (!ix.IsActive(id) || ix.OnFallback(id) || std::binary_search(members.begin(), members.end(), id)) continue;
      const Primitive& s = ix.Shape(id);
      const Aabb b = BoundsOf(s);
      if ((b.hi.array() < cell.lo.array()).any() || (b.lo.array() > cell.hi().array()).any()) continue;
      const DistanceResult core = CoreDistance(s, CellAsBox(cell));
      if (core.lower > s.radius * (1 + 1e-12) + 1e-12) continue;  // certified apart
      if (!MeetsCell(s, cell)) continue;
      if (id_out) *id_out = id;
      if (cell_out) *cell_out = cell;
      return "primitive " + std::to_string(id) + " (" + ToString(s.kind) + ", extended radius " +
             std::to_string(s.radius) + " m) meets " + CellText(cell) +
             " exactly, but the index does not hold it: core-to-cell distance, core [" + std::to_string(core.lower) +
             ", " + std::to_string(core.upper) + "] m, exact squared " + CoreSquaredDistance(s, CellAsBox(cell)).exact +
             " m^2 <= radius^2";
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> FindMissingMember(const Index& ix) { return MissingMember(ix, nullptr, nullptr); }

IndexConfig ReferenceConfig(const IndexConfig& c) {
  IndexConfig r = c;
  r.strategy = Strategy::kNaive;
  r.optimizations = Optimizations{false, false, false, false, false, false};
  r.planted_skip_diagonal_neighbours = false;
  r.node_budget = r.entry_budget = 0;
  return r;
}

std::string PairsText(std::span<const PairHit> v) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < 8; ++i)
    s += (i ? " " : "") + std::string("(") + std::to_string(v[i].a) + ", " + std::to_string(v[i].b) + ")";
  return v.size() > 8 ? s + " ..." : s;
}

std::optional<Divergence> Replay(const Case& c) {
  auto created = Index::Create(c.config);
  if (!created) return Divergence{-1, "the configuration is invalid: " + created.error().message};
  Index ix = std::move(created).value();
  // X1: a reference index beside it, fed the same operations.
  const bool differential = c.property == "X1";
  std::optional<Index> ref;
  if (differential) {
    auto r = Index::Create(ReferenceConfig(c.config));
    if (!r) return Divergence{-1, "the reference configuration is invalid: " + r.error().message};
    ref.emplace(std::move(r).value());
  }
  std::vector<Primitive> now;
  std::vector<bool> moving;
  for (const auto& [shape, mv] : c.prims) {
    if (!ix.Add(shape, mv ? Mobility::kMoving : Mobility::kStatic)) return Divergence{-1, "a primitive is outside the workspace"};
    if (ref && !ref->Add(shape, mv ? Mobility::kMoving : Mobility::kStatic))
      return Divergence{-1, "a primitive is outside the workspace"};
    now.push_back(shape);
    moving.push_back(mv);
  }
  for (const auto& [a, b] : c.compatible) {
    (void)ix.SetCompatible(a, b);
    if (ref) (void)ref->SetCompatible(a, b);
  }
  const bool completeness = c.property == "P3" || c.property == "P6";
  const bool pairs = c.property == "P4" || c.property == "P6";
  const bool violations = c.property == "P6";
  // The world at a divergence, for its picture.
  const auto world = [&](Divergence d, int a, int b, std::optional<Cell> leaf) {
    d.a = a;
    d.b = b;
    d.leaf = leaf;
    d.shapes = now;  // after this cycle's moves
    for (const Move& mv : c.steps[static_cast<std::size_t>(d.cycle)])
      if (mv.id >= 0 && mv.id < static_cast<int>(now.size())) d.shapes[mv.id] = mv.shape;
    d.moving = moving;
    for (int id = 0; id < ix.NumPrimitives(); ++id) d.extension_m.push_back(ix.Shape(id).radius - d.shapes[id].radius);
    for (const int id : {a, b})
      if (id >= 0 && id < ix.NumPrimitives())
        for (const Cell& cl : ix.LocationsOf(id)) d.cells.push_back(cl);
    if (a >= 0 && b >= 0) d.exact_squared = CoreSquaredDistance(ix.Shape(a), ix.Shape(b)).exact;
    else if (a >= 0 && leaf) d.exact_squared = CoreSquaredDistance(ix.Shape(a), CellAsBox(*leaf)).exact;
    return d;
  };
  for (int t = 0; t < static_cast<int>(c.steps.size()); ++t) {
    // The cycle's operations, as the index_ops fuzz target applies them.
    if (static_cast<std::size_t>(t) < c.ops.size()) {
      for (const CaseOp& op : c.ops[t]) {
        const int n = static_cast<int>(now.size());
        const auto named = [n](int id) { return id >= 0 && id < n; };
        if (op.kind == CaseOp::Kind::kAdd) {
          const Mobility mob = op.moving ? Mobility::kMoving : Mobility::kStatic;
          const auto got = ix.Add(op.shape, mob);
          if (!got && !got.error().budget) return Divergence{-1, "an added primitive is outside the workspace"};
          if (ref && !ref->Add(op.shape, mob)) return Divergence{-1, "an added primitive is outside the workspace"};
          if (ix.NumPrimitives() != n + 1 || (ref && ref->NumPrimitives() != n + 1))
            return Divergence{t, "a refused add did not keep the ids aligned: the index has " +
                                     std::to_string(ix.NumPrimitives()) + " ids, " + std::to_string(n + 1) + " expected"};
          // A budget refusal: the id exists, inactive; the reference drops it too.
          if (!got && ref && ref->IsActive(n)) (void)ref->Remove(n);
          now.push_back(op.shape);
          moving.push_back(op.moving);
        } else if (op.kind == CaseOp::Kind::kRemove) {
          if (!named(op.a)) continue;
          if (ix.IsActive(op.a) && !ix.Remove(op.a))
            return Divergence{t, "remove of an active primitive refused: primitive " + std::to_string(op.a)};
          if (ref && ref->IsActive(op.a) && !ref->Remove(op.a))
            return Divergence{t, "remove of an active primitive refused by the reference: primitive " + std::to_string(op.a)};
        } else if (op.kind == CaseOp::Kind::kCompatible) {
          if (!named(op.a) || !named(op.b)) continue;
          (void)ix.SetCompatible(op.a, op.b);
          if (ref) (void)ref->SetCompatible(op.a, op.b);
        } else if (op.kind == CaseOp::Kind::kClearCompatible) {
          if (!named(op.a) || !named(op.b)) continue;
          (void)ix.ClearCompatible(op.a, op.b);
          if (ref) (void)ref->ClearCompatible(op.a, op.b);
        } else {
          (void)ix.SetSplitThreshold(op.n);
          if (ref) (void)ref->SetSplitThreshold(op.n);
        }
      }
    }
    const auto& moves = c.steps[t];
    const StepReport r = ix.Step(moves);
    if (ref) {
      const StepReport want = ref->Step(moves);
      if (std::string why; !ref->Validate(&why))
        return Divergence{t, "the reference's invariants fail: " + why};
      const auto same = [](const PairHit& x, const PairHit& y) { return x.a == y.a && x.b == y.b; };
      if (!std::equal(r.pairs.begin(), r.pairs.end(), want.pairs.begin(), want.pairs.end(), same)) {
        if (std::string why; !ix.Validate(&why)) return world(Divergence{t, "the index's invariants fail: " + why}, -1, -1, std::nullopt);
        return world(Divergence{t, std::string("the pairs differ from the reference's: ") + ToString(c.config.strategy) + " " +
                                       std::to_string(r.pairs.size()) + " pairs [" + PairsText(r.pairs) + "], the reference " +
                                       std::to_string(want.pairs.size()) + " [" + PairsText(want.pairs) + "]"},
                     -1, -1, std::nullopt);
      }
    }
    if (std::string why; !ix.Validate(&why)) {
      // The primitive and leaf behind it, when a membership is what fails.
      int id = -1;
      Cell leaf;
      const bool missing = MissingMember(ix, &id, &leaf).has_value();
      return world(Divergence{t, "the index's invariants fail: " + why}, missing ? id : -1, -1,
                   missing ? std::optional<Cell>(leaf) : std::nullopt);
    }
    std::vector<char> moved(now.size(), 0);
    for (const Move& m : moves) {
      if (m.id < 0 || m.id >= static_cast<int>(now.size())) continue;
      if (violations) {
        const double d = VertexDisplacement(now[m.id], m.shape);
        const bool reported = std::any_of(r.events.begin(), r.events.end(), [&](const IndexEvent& e) {
          return e.kind == EventKind::kSpeedBound && e.id == m.id;
        });
        if (d > c.config.min_edge_m * (1 + 1e-9) && !reported)
          return world(Divergence{t, "primitive " + std::to_string(m.id) + " moved " + std::to_string(d) +
                                   " m, beyond the minimum edge " + std::to_string(c.config.min_edge_m) +
                                   " m, and no speed-bound event was reported"},
                       m.id, -1, std::nullopt);
      }
      now[m.id] = m.shape;
      moved[m.id] = 1;
    }
    if (completeness) {
      int id = -1;
      Cell leaf;
      if (auto missing = MissingMember(ix, &id, &leaf)) return world(Divergence{t, *missing}, id, -1, leaf);
    }
    if (pairs) {
      std::vector<Primitive> shapes;
      for (int id = 0; id < ix.NumPrimitives(); ++id) shapes.push_back(ix.Shape(id));
      std::unique_ptr<bool[]> flags(new bool[shapes.size()]);
      for (std::size_t i = 0; i < shapes.size(); ++i) flags[i] = moving[i] && ix.IsActive(static_cast<PrimId>(i));
      const auto exact = ImminentPairs(shapes, std::span<const bool>(flags.get(), shapes.size()),
                                       [&](int a, int b) { return ix.IsCompatible(a, b) || !ix.IsActive(a) || !ix.IsActive(b); });
      for (const auto& pair : exact) {
        const int a = pair.first, b = pair.second;  // plain names: clang 14 cannot capture structured bindings
        if (!moved[a] && !moved[b]) continue;
        if (std::any_of(r.pairs.begin(), r.pairs.end(), [&](const PairHit& h) { return h.a == a && h.b == b; })) continue;
        return world(Divergence{t, "pair (" + std::to_string(a) + ", " + std::to_string(b) +
                                       ") is an imminent collision exactly but was not reported: core distance " +
                                       std::to_string(Distance(shapes[a], shapes[b])) + " m, exact squared core distance " +
                                       CoreSquaredDistance(shapes[a], shapes[b]).exact + " m^2, radii " +
                                       std::to_string(shapes[a].radius) + " + " + std::to_string(shapes[b].radius) + " m"},
                     a, b, std::nullopt);
      }
      for (const PairHit& h : r.pairs)
        if (!Within(shapes[h.a], shapes[h.b], 1e-9))
          return world(Divergence{t, "pair (" + std::to_string(h.a) + ", " + std::to_string(h.b) +
                                         ") was reported but is farther than the 1e-9 m band: exact squared core distance " +
                                         CoreSquaredDistance(shapes[h.a], shapes[h.b]).exact + " m^2"},
                       h.a, h.b, std::nullopt);
    }
  }
  return std::nullopt;
}


}  // namespace octoguard::oracle
