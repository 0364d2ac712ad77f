// Case files, their replay against the exact oracle, and their shrinking.
#include "case_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>

#include "octoguard/json.h"
#include "oracle.h"

namespace octoguard::oracle {
namespace {

std::string Hex(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "\"%a\"", x);
  return b;
}
std::string HexVec(const Vec3& v) { return "[" + Hex(v.x()) + ", " + Hex(v.y()) + ", " + Hex(v.z()) + "]"; }

std::string ShapeJson(const Primitive& p) {
  std::string s = "{\"kind\": \"" + std::string(ToString(p.kind)) + "\", \"a\": " + HexVec(p.a);
  if (p.kind == CoreKind::kSegment) s += ", \"b\": " + HexVec(p.b);
  if (p.kind == CoreKind::kBox) {
    s += ", \"half\": " + HexVec(p.half) + ", \"R\": [";
    for (int i = 0; i < 9; ++i) s += (i ? ", " : "") + Hex(p.R(i / 3, i % 3));
    s += "]";
  }
  return s + ", \"radius\": " + Hex(p.radius) + "}";
}

using json::Value;

Result<double> Num(const Value* v, const std::string& what) {
  if (!v) return Error{"missing " + what};
  if (v->type == Value::Type::kNumber) return v->number;
  if (v->type != Value::Type::kString) return Error{what + ": expected a hex float string"};
  char* end = nullptr;
  const double x = std::strtod(v->string.c_str(), &end);
  if (end == v->string.c_str() || *end != '\0') return Error{what + ": \"" + v->string + "\" is not a number"};
  return x;
}

Result<Vec3> Vec(const Value* v, const std::string& what) {
  if (!v || v->type != Value::Type::kArray || v->array.size() != 3) return Error{what + ": expected 3 numbers"};
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    auto x = Num(&v->array[i], what);
    if (!x) return x.error();
    out[i] = x.value();
  }
  return out;
}

Result<Primitive> ShapeFrom(const Value& v, const std::string& where) {
  const Value* k = v.Find("kind");
  if (!k || k->type != Value::Type::kString) return Error{where + ": missing kind"};
  auto a = Vec(v.Find("a"), where + ".a");
  auto r = Num(v.Find("radius"), where + ".radius");
  if (!a || !r) return Error{!a ? a.error().message : r.error().message};
  if (k->string == "sphere") return Primitive::Sphere(a.value(), r.value());
  if (k->string == "capsule") {
    auto b = Vec(v.Find("b"), where + ".b");
    if (!b) return b.error();
    return Primitive::Capsule(a.value(), b.value(), r.value());
  }
  if (k->string == "box") {
    auto h = Vec(v.Find("half"), where + ".half");
    if (!h) return h.error();
    const Value* R = v.Find("R");
    if (!R || R->type != Value::Type::kArray || R->array.size() != 9) return Error{where + ".R: expected 9 numbers"};
    Mat3 M;
    for (int i = 0; i < 9; ++i) {
      auto x = Num(&R->array[i], where + ".R");
      if (!x) return x.error();
      M(i / 3, i % 3) = x.value();
    }
    return Primitive::Box(a.value(), M, h.value(), r.value());
  }
  return Error{where + ": unknown kind \"" + k->string + "\""};
}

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

std::size_t Case::NumMoves() const {
  std::size_t n = 0;
  for (const auto& s : steps) n += s.size();
  return n;
}

std::string WriteCase(const Case& c) {
  std::ostringstream o;
  o << "{\n  \"format\": \"octoguard-case/1\",\n  \"property\": \"" << c.property << "\",\n  \"seed\": " << c.seed
    << ",\n  \"config\": {\"strategy\": \"" << ToString(c.config.strategy) << "\", \"origin_m\": " << HexVec(c.config.origin_m)
    << ", \"root_edge_m\": " << Hex(c.config.root_edge_m) << ", \"min_edge_m\": " << Hex(c.config.min_edge_m)
    << ", \"split_threshold\": " << c.config.split_threshold << ", \"buffer_m\": " << Hex(c.config.buffer_m)
    << ", \"speed_guard\": " << (c.config.speed_guard ? "true" : "false") << "},\n  \"primitives\": [";
  for (std::size_t i = 0; i < c.prims.size(); ++i)
    o << (i ? ",\n    " : "\n    ") << "{\"moving\": " << (c.prims[i].second ? "true" : "false")
      << ", \"shape\": " << ShapeJson(c.prims[i].first) << "}";
  o << "\n  ],\n  \"compatible\": [";
  for (std::size_t i = 0; i < c.compatible.size(); ++i)
    o << (i ? ", " : "") << "[" << c.compatible[i].first << ", " << c.compatible[i].second << "]";
  o << "],\n  \"steps\": [";
  for (std::size_t t = 0; t < c.steps.size(); ++t) {
    o << (t ? ",\n    [" : "\n    [");
    for (std::size_t k = 0; k < c.steps[t].size(); ++k)
      o << (k ? ", " : "") << "{\"id\": " << c.steps[t][k].id << ", \"shape\": " << ShapeJson(c.steps[t][k].shape) << "}";
    o << "]";
  }
  o << "\n  ]\n}\n";
  return o.str();
}

Result<Case> ParseCase(std::string_view text, const std::string& source) {
  auto doc = json::Parse(text);
  if (!doc) return Error{source + ": " + doc.error().message};
  const Value& r = doc.value();
  const auto fail = [&](const std::string& m) { return Error{source + ": " + m}; };
  const Value* f = r.Find("format");
  if (!f || f->type != Value::Type::kString || f->string != "octoguard-case/1")
    return fail("not an octoguard case file (format \"octoguard-case/1\")");
  Case c;
  if (const Value* p = r.Find("property"); p && p->type == Value::Type::kString) c.property = p->string;
  if (c.property != "P3" && c.property != "P4" && c.property != "P6") return fail("property must be P3, P4 or P6");
  if (const Value* s = r.Find("seed"); s && s->type == Value::Type::kNumber) c.seed = static_cast<std::uint64_t>(s->number);
  const Value* cf = r.Find("config");
  if (!cf || cf->type != Value::Type::kObject) return fail("missing config");
  if (const Value* st = cf->Find("strategy"); st && st->type == Value::Type::kString) {
    auto s = ParseStrategy(st->string);
    if (!s) return fail(s.error().message);
    c.config.strategy = s.value();
  }
  auto origin = Vec(cf->Find("origin_m"), "config.origin_m");
  auto root = Num(cf->Find("root_edge_m"), "config.root_edge_m");
  auto edge = Num(cf->Find("min_edge_m"), "config.min_edge_m");
  auto buf = Num(cf->Find("buffer_m"), "config.buffer_m");
  auto n = Num(cf->Find("split_threshold"), "config.split_threshold");
  for (const std::string* e : {origin ? nullptr : &origin.error().message, root ? nullptr : &root.error().message,
                               edge ? nullptr : &edge.error().message, buf ? nullptr : &buf.error().message,
                               n ? nullptr : &n.error().message})
    if (e) return fail(*e);
  c.config.origin_m = origin.value();
  c.config.root_edge_m = root.value();
  c.config.min_edge_m = edge.value();
  c.config.buffer_m = buf.value();
  c.config.split_threshold = static_cast<int>(n.value());
  if (const Value* g = cf->Find("speed_guard"); g && g->type == Value::Type::kBool) c.config.speed_guard = g->boolean;
  const Value* prims = r.Find("primitives");
  if (!prims || prims->type != Value::Type::kArray) return fail("missing primitives");
  for (std::size_t i = 0; i < prims->array.size(); ++i) {
    const Value& p = prims->array[i];
    const Value* s = p.Find("shape");
    if (!s) return fail("primitives[" + std::to_string(i) + "]: missing shape");
    auto shape = ShapeFrom(*s, "primitives[" + std::to_string(i) + "].shape");
    if (!shape) return fail(shape.error().message);
    const Value* m = p.Find("moving");
    c.prims.emplace_back(shape.value(), m && m->type == Value::Type::kBool && m->boolean);
  }
  if (const Value* cp = r.Find("compatible"); cp && cp->type == Value::Type::kArray)
    for (const Value& pr : cp->array)
      if (pr.type == Value::Type::kArray && pr.array.size() == 2)
        c.compatible.emplace_back(static_cast<int>(pr.array[0].number), static_cast<int>(pr.array[1].number));
  const Value* steps = r.Find("steps");
  if (!steps || steps->type != Value::Type::kArray) return fail("missing steps");
  for (std::size_t t = 0; t < steps->array.size(); ++t) {
    std::vector<Move> moves;
    for (std::size_t k = 0; k < steps->array[t].array.size(); ++k) {
      const Value& mv = steps->array[t].array[k];
      const Value* id = mv.Find("id");
      const Value* s = mv.Find("shape");
      const std::string where = "steps[" + std::to_string(t) + "][" + std::to_string(k) + "]";
      if (!id || id->type != Value::Type::kNumber || !s) return fail(where + ": expected {id, shape}");
      auto shape = ShapeFrom(*s, where + ".shape");
      if (!shape) return fail(shape.error().message);
      moves.push_back({static_cast<PrimId>(id->number), shape.value()});
    }
    c.steps.push_back(std::move(moves));
  }
  return c;
}

std::optional<std::string> FindMissingMember(const Index& ix) {
  for (const auto& [cell, members] : ix.Leaves()) {
    for (int id = 0; id < ix.NumPrimitives(); ++id) {
      if (!ix.IsActive(id) || ix.OnFallback(id) || std::binary_search(members.begin(), members.end(), id)) continue;
      const Primitive& s = ix.Shape(id);
      const Aabb b = BoundsOf(s);
      if ((b.hi.array() < cell.lo.array()).any() || (b.lo.array() > cell.hi().array()).any()) continue;
      const DistanceResult core = CoreDistance(s, CellAsBox(cell));
      if (core.lower > s.radius * (1 + 1e-12) + 1e-12) continue;  // certified apart
      if (!MeetsCell(s, cell)) continue;
      return "primitive " + std::to_string(id) + " (" + ToString(s.kind) + ", extended radius " +
             std::to_string(s.radius) + " m) meets " + CellText(cell) +
             " exactly, but the index does not hold it: core-to-cell distance, core [" + std::to_string(core.lower) +
             ", " + std::to_string(core.upper) + "] m, exact squared " + CoreSquaredDistance(s, CellAsBox(cell)).exact +
             " m^2 <= radius^2";
    }
  }
  return std::nullopt;
}

std::optional<Divergence> Replay(const Case& c) {
  auto created = Index::Create(c.config);
  if (!created) return Divergence{-1, "the configuration is invalid: " + created.error().message};
  Index ix = std::move(created).value();
  std::vector<Primitive> now;
  std::vector<bool> moving;
  for (const auto& [shape, mv] : c.prims) {
    if (!ix.Add(shape, mv ? Mobility::kMoving : Mobility::kStatic)) return Divergence{-1, "a primitive is outside the workspace"};
    now.push_back(shape);
    moving.push_back(mv);
  }
  for (const auto& [a, b] : c.compatible) (void)ix.SetCompatible(a, b);
  const bool completeness = c.property == "P3" || c.property == "P6";
  const bool pairs = c.property == "P4" || c.property == "P6";
  const bool violations = c.property == "P6";
  for (int t = 0; t < static_cast<int>(c.steps.size()); ++t) {
    const auto& moves = c.steps[t];
    const StepReport r = ix.Step(moves);
    if (std::string why; !ix.Validate(&why)) return Divergence{t, "the index's invariants fail: " + why};
    std::vector<char> moved(now.size(), 0);
    for (const Move& m : moves) {
      if (m.id < 0 || m.id >= static_cast<int>(now.size())) continue;
      if (violations) {
        const double d = VertexDisplacement(now[m.id], m.shape);
        const bool reported = std::any_of(r.events.begin(), r.events.end(), [&](const IndexEvent& e) {
          return e.kind == EventKind::kSpeedBound && e.id == m.id;
        });
        if (d > c.config.min_edge_m * (1 + 1e-9) && !reported)
          return Divergence{t, "primitive " + std::to_string(m.id) + " moved " + std::to_string(d) +
                                   " m, beyond the minimum edge " + std::to_string(c.config.min_edge_m) +
                                   " m, and no speed-bound event was reported"};
      }
      now[m.id] = m.shape;
      moved[m.id] = 1;
    }
    if (completeness)
      if (auto missing = FindMissingMember(ix)) return Divergence{t, *missing};
    if (pairs) {
      std::vector<Primitive> shapes;
      for (int id = 0; id < ix.NumPrimitives(); ++id) shapes.push_back(ix.Shape(id));
      std::unique_ptr<bool[]> flags(new bool[shapes.size()]);
      for (std::size_t i = 0; i < shapes.size(); ++i) flags[i] = moving[i] && ix.IsActive(static_cast<PrimId>(i));
      const auto exact = ImminentPairs(shapes, std::span<const bool>(flags.get(), shapes.size()),
                                       [&](int a, int b) { return ix.IsCompatible(a, b) || !ix.IsActive(a) || !ix.IsActive(b); });
      for (const auto& [a, b] : exact) {
        if (!moved[a] && !moved[b]) continue;
        if (std::any_of(r.pairs.begin(), r.pairs.end(), [&](const PairHit& h) { return h.a == a && h.b == b; })) continue;
        return Divergence{t, "pair (" + std::to_string(a) + ", " + std::to_string(b) +
                                 ") is an imminent collision exactly but was not reported: core distance " +
                                 std::to_string(Distance(shapes[a], shapes[b])) + " m, exact squared core distance " +
                                 CoreSquaredDistance(shapes[a], shapes[b]).exact + " m^2, radii " +
                                 std::to_string(shapes[a].radius) + " + " + std::to_string(shapes[b].radius) + " m"};
      }
      for (const PairHit& h : r.pairs)
        if (!Within(shapes[h.a], shapes[h.b], 1e-9))
          return Divergence{t, "pair (" + std::to_string(h.a) + ", " + std::to_string(h.b) +
                                   ") was reported but is farther than the 1e-9 m band: exact squared core distance " +
                                   CoreSquaredDistance(shapes[h.a], shapes[h.b]).exact + " m^2"};
    }
  }
  return std::nullopt;
}

namespace {

Case WithoutPrimitive(const Case& c, int drop) {
  Case o = c;
  o.prims.erase(o.prims.begin() + drop);
  const auto renum = [drop](int id) { return id > drop ? id - 1 : id; };
  o.compatible.clear();
  for (const auto& [a, b] : c.compatible)
    if (a != drop && b != drop) o.compatible.emplace_back(renum(a), renum(b));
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

Case Shrink(const Case& c, int* rounds) {
  int accepted = 0;
  Case best = c;
  const auto fails = [](const Case& x) { return Replay(x).has_value(); };
  if (!fails(best)) {
    if (rounds) *rounds = 0;
    return best;
  }
  bool progress = true;
  while (progress) {
    progress = false;
    // Cycles after the first divergence are never needed.
    if (const auto d = Replay(best); d && d->cycle >= 0 && d->cycle + 1 < static_cast<int>(best.steps.size())) {
      best.steps.resize(d->cycle + 1);
      ++accepted;
      progress = true;
    }
    for (int i = static_cast<int>(best.prims.size()) - 1; i >= 0; --i) {
      Case x = WithoutPrimitive(best, i);
      if (fails(x)) {
        best = x;
        ++accepted;
        progress = true;
      }
    }
    for (int t = static_cast<int>(best.steps.size()) - 1; t >= 0; --t) {
      if (best.steps.size() > 1) {
        Case x = best;
        x.steps.erase(x.steps.begin() + t);
        if (fails(x)) {
          best = x;
          ++accepted;
          progress = true;
          continue;
        }
      }
      for (int k = static_cast<int>(best.steps[t].size()) - 1; k >= 0 && best.steps[t].size() > 1; --k) {
        Case x = best;
        x.steps[t].erase(x.steps[t].begin() + k);
        if (fails(x)) {
          best = x;
          ++accepted;
          progress = true;
        }
      }
    }
    // Simpler numbers: one primitive at a time, coarsest grid first; boxes
    // also try the identity rotation.
    for (int i = 0; i < static_cast<int>(best.prims.size()); ++i) {
      for (double grid : {0.5, 0.25, 0.125, 1.0 / 16, 1.0 / 64, 1.0 / 256}) {
        Case x = best;
        bool changed = false;
        const auto simplify = [&](Primitive& p) {
          Primitive q = Rounded(p, grid);
          if (!q.IsWellFormed()) return;
          changed |= !(q.a == p.a && q.b == p.b && q.half == p.half && q.radius == p.radius);
          p = q;
        };
        simplify(x.prims[i].first);
        for (auto& step : x.steps)
          for (Move& m : step)
            if (m.id == i) simplify(m.shape);
        if (changed && fails(x)) {
          best = x;
          ++accepted;
          progress = true;
          break;
        }
      }
      if (best.prims[i].first.kind == CoreKind::kBox && best.prims[i].first.R != Mat3::Identity()) {
        Case x = best;
        x.prims[i].first.R = Mat3::Identity();
        for (auto& step : x.steps)
          for (Move& m : step)
            if (m.id == i) m.shape.R = Mat3::Identity();
        if (fails(x)) {
          best = x;
          ++accepted;
          progress = true;
        }
      }
    }
  }
  if (rounds) *rounds = accepted;
  return best;
}

}  // namespace octoguard::oracle
