// Case files, their replay against the exact oracle, and their shrinking.
#include "case_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <span>
#include <sstream>

#include "octoguard/io/json.h"
#include "oracle.h"

namespace octoguard::oracle {
namespace {

// The switches a case file without "optimizations" (or without one of its
// keys) stands for: every switch on and the paying split rule off, the
// defaults when the format was fixed; no enlarged memberships, no candidate
// lists, restructuring at once. Rule (d), the enlarged (box) memberships,
// the candidate lists and the deferred restructuring became the index's
// defaults later; case files keep their meaning.
Optimizations CaseFileOptimizations() {
  Optimizations o;
  o.split_must_pay = false;
  o.fat_margin_edges = 0.0;
  o.candidate_cache = false;
  o.restructure_allowance = 0;
  return o;
}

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

// A double: a hex float string ("0x1.8p+0", bit-exact) or a JSON number.
Result<double> Num(const json::Reader& r, const std::string& path, const Value& v) {
  if (v.type == Value::Type::kNumber) return v.number;
  if (v.type != Value::Type::kString)
    return r.Err(path, v, std::string("expected a hex float string or a number, got ") + Value::TypeName(v.type));
  char* end = nullptr;
  const double x = std::strtod(v.string.c_str(), &end);
  if (v.string.empty() || end != v.string.c_str() + v.string.size())
    return r.Err(path, v, "\"" + v.string + "\" is not a number");
  return x;
}

Result<Vec3> Vec(const json::Reader& r, const std::string& path, const Value* v, const Value& parent) {
  if (!v) return r.Err(path, parent, "missing field");
  if (v->type != Value::Type::kArray || v->array.size() != 3) return r.Err(path, *v, "expected 3 numbers");
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    auto x = Num(r, path + "[" + std::to_string(i) + "]", v->array[i]);
    if (!x) return x.error();
    out[i] = x.value();
  }
  return out;
}

// The case format's word for a kind.
const char* KindWord(CoreKind k) {
  switch (k) {
    case CoreKind::kPoint: return "sphere";
    case CoreKind::kSegment: return "capsule";
    case CoreKind::kBox: return "box";
  }
  return "?";
}

Result<Primitive> ShapeFrom(const json::Reader& r, const Value& v, const std::string& path) {
  if (auto e = r.Object(path, v, {"kind", "a", "b", "half", "R", "radius"})) return *e;
  auto kv = r.Field(path, v, "kind");
  if (!kv) return kv.error();
  auto kind = r.String(path + ".kind", *kv.value());
  if (!kind) return kind.error();
  const std::string& k = kind.value();
  if (k != "sphere" && k != "capsule" && k != "box")
    return r.Err(path + ".kind", *kv.value(), "unknown kind \"" + k + "\" (expected sphere, capsule or box)");
  for (const char* key : {"b", "half", "R"}) {
    const bool wanted = (std::string(key) == "b" && k == "capsule") || (std::string(key) != "b" && k == "box");
    if (!wanted && v.Find(key)) return r.Err(path + "." + key, *v.Find(key), "\"" + std::string(key) + "\" does not apply to a " + k);
  }
  auto a = Vec(r, path + ".a", v.Find("a"), v);
  if (!a) return a.error();
  auto rv = r.Field(path, v, "radius");
  if (!rv) return rv.error();
  auto rad = Num(r, path + ".radius", *rv.value());
  if (!rad) return rad.error();
  Result<Primitive> out = Error{""};
  if (k == "sphere") {
    out = Primitive::Sphere(a.value(), rad.value());
  } else if (k == "capsule") {
    auto b = Vec(r, path + ".b", v.Find("b"), v);
    if (!b) return b.error();
    out = Primitive::Capsule(a.value(), b.value(), rad.value());
  } else {
    auto h = Vec(r, path + ".half", v.Find("half"), v);
    if (!h) return h.error();
    const Value* R = v.Find("R");
    if (!R) return r.Err(path + ".R", v, "missing field");
    if (R->type != Value::Type::kArray || R->array.size() != 9) return r.Err(path + ".R", *R, "expected 9 numbers");
    Mat3 M;
    for (int i = 0; i < 9; ++i) {
      auto x = Num(r, path + ".R[" + std::to_string(i) + "]", R->array[i]);
      if (!x) return x.error();
      M(i / 3, i % 3) = x.value();
    }
    out = Primitive::Box(a.value(), M, h.value(), rad.value());
  }
  if (!out) return r.Err(path, v, out.error().message);
  return out;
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

std::size_t Case::NumOps() const {
  std::size_t n = 0;
  for (const auto& o : ops) n += o.size();
  return n;
}

namespace {

std::string OpJson(const CaseOp& op) {
  switch (op.kind) {
    case CaseOp::Kind::kAdd:
      return std::string("{\"add\": {\"moving\": ") + (op.moving ? "true" : "false") + ", \"shape\": " + ShapeJson(op.shape) + "}}";
    case CaseOp::Kind::kRemove: return "{\"remove\": " + std::to_string(op.a) + "}";
    case CaseOp::Kind::kCompatible: return "{\"compatible\": [" + std::to_string(op.a) + ", " + std::to_string(op.b) + "]}";
    case CaseOp::Kind::kClearCompatible:
      return "{\"incompatible\": [" + std::to_string(op.a) + ", " + std::to_string(op.b) + "]}";
    case CaseOp::Kind::kSplitThreshold: return "{\"split_threshold\": " + std::to_string(op.n) + "}";
  }
  return "{}";
}

}  // namespace

std::string WriteCase(const Case& c) {
  std::ostringstream o;
  o << "{\n  \"format\": \"octoguard-case/1\",\n  \"property\": \"" << c.property << "\",\n  \"seed\": " << c.seed
    << ",\n  \"config\": {\"strategy\": \"" << ToString(c.config.strategy) << "\", \"origin_m\": " << HexVec(c.config.origin_m)
    << ", \"root_edge_m\": " << Hex(c.config.root_edge_m) << ", \"min_edge_m\": " << Hex(c.config.min_edge_m)
    << ", \"split_threshold\": " << c.config.split_threshold << ", \"buffer_m\": " << Hex(c.config.buffer_m)
    << ", \"speed_guard\": " << (c.config.speed_guard ? "true" : "false");
  if (c.config.grid_cells != IndexConfig{}.grid_cells) o << ", \"grid_cells\": " << c.config.grid_cells;
  if (c.config.node_budget > 0) o << ", \"node_budget\": " << c.config.node_budget;
  if (c.config.entry_budget > 0) o << ", \"entry_budget\": " << c.config.entry_budget;
  // Written when not as a file without them reads (the switches on, the
  // paying split rule off: its default before it was measured), so older
  // case files read the same.
  const Optimizations& op = c.config.optimizations;
  const Optimizations def = CaseFileOptimizations();
  if (op.redundant_test_elimination != def.redundant_test_elimination || op.direction_filter != def.direction_filter ||
      op.inside_node_check != def.inside_node_check || op.bbox_prefilter != def.bbox_prefilter ||
      op.carry_unchanged != def.carry_unchanged || op.split_must_pay != def.split_must_pay ||
      op.moving_membership_weight != def.moving_membership_weight || op.fat_margin_edges != def.fat_margin_edges ||
      op.candidate_cache != def.candidate_cache || op.restructure_allowance != def.restructure_allowance) {
    const auto b = [](bool x) { return x ? "true" : "false"; };
    o << ", \"optimizations\": {\"redundant_test_elimination\": " << b(op.redundant_test_elimination)
      << ", \"direction_filter\": " << b(op.direction_filter) << ", \"inside_node_check\": " << b(op.inside_node_check)
      << ", \"bbox_prefilter\": " << b(op.bbox_prefilter) << ", \"carry_unchanged\": " << b(op.carry_unchanged)
      << ", \"split_must_pay\": " << b(op.split_must_pay);
    if (op.moving_membership_weight != def.moving_membership_weight)
      o << ", \"moving_membership_weight\": " << op.moving_membership_weight;
    if (op.fat_margin_edges != def.fat_margin_edges) o << ", \"fat_margin_edges\": " << Hex(op.fat_margin_edges);
    if (op.candidate_cache != def.candidate_cache) o << ", \"candidate_cache\": " << b(op.candidate_cache);
    if (op.restructure_allowance != def.restructure_allowance)
      o << ", \"restructure_allowance\": " << op.restructure_allowance;
    o << "}";
  }
  if (c.config.planted_skip_diagonal_neighbours) o << ", \"planted_skip_diagonal_neighbours\": true";
  o << "},\n  \"primitives\": [";
  for (std::size_t i = 0; i < c.prims.size(); ++i)
    o << (i ? ",\n    " : "\n    ") << "{\"moving\": " << (c.prims[i].second ? "true" : "false")
      << ", \"shape\": " << ShapeJson(c.prims[i].first) << "}";
  o << "\n  ],\n  \"compatible\": [";
  for (std::size_t i = 0; i < c.compatible.size(); ++i)
    o << (i ? ", " : "") << "[" << c.compatible[i].first << ", " << c.compatible[i].second << "]";
  o << "],\n  \"steps\": [";
  for (std::size_t t = 0; t < c.steps.size(); ++t) {
    const bool with_ops = t < c.ops.size() && !c.ops[t].empty();
    o << (t ? ",\n    " : "\n    ");
    if (with_ops) {
      o << "{\"ops\": [";
      for (std::size_t k = 0; k < c.ops[t].size(); ++k) o << (k ? ",\n      " : "\n      ") << OpJson(c.ops[t][k]);
      o << "],\n     \"moves\": ";
    }
    o << "[";
    for (std::size_t k = 0; k < c.steps[t].size(); ++k)
      o << (k ? ", " : "") << "{\"id\": " << c.steps[t][k].id << ", \"shape\": " << ShapeJson(c.steps[t][k].shape) << "}";
    o << "]" << (with_ops ? "}" : "");
  }
  o << "\n  ]\n}\n";
  return o.str();
}

Result<Case> ParseCase(std::string_view text, const std::string& source) {
  auto doc = json::Parse(text);
  if (!doc) return Error{source + ": " + doc.error().message};
  const Value& root = doc.value();
  const json::Reader r(source);
#define OG_CASE_TRY(var, expr)          \
  auto var##_r = (expr);                \
  if (!var##_r) return var##_r.error(); \
  auto var = std::move(var##_r).value()
  if (auto e = r.Object("case", root, {"format", "property", "seed", "config", "primitives", "compatible", "steps"})) return *e;
  OG_CASE_TRY(fv, r.Field("case", root, "format"));
  OG_CASE_TRY(fmt, r.String("format", *fv));
  if (fmt != "octoguard-case/1")
    return r.Err("format", *fv, "not an octoguard case file (expected \"octoguard-case/1\", got \"" + fmt + "\")");
  Case c;
  c.config.optimizations = CaseFileOptimizations();
  if (const Value* p = root.Find("property")) {
    OG_CASE_TRY(prop, r.String("property", *p));
    if (prop != "P3" && prop != "P4" && prop != "P6" && prop != "X1")
      return r.Err("property", *p, "expected P3, P4, P6 or X1, got \"" + prop + "\"");
    c.property = prop;
  }
  if (const Value* sv = root.Find("seed")) {
    OG_CASE_TRY(seed, r.Integer("seed", *sv, 0, std::int64_t{1} << 53, "a seed is a whole number in [0, 2^53]"));
    c.seed = static_cast<std::uint64_t>(seed);
  }
  OG_CASE_TRY(cf, r.Field("case", root, "config"));
  if (auto e = r.Object("config", *cf, {"strategy", "origin_m", "root_edge_m", "min_edge_m", "split_threshold", "buffer_m",
                                         "speed_guard", "grid_cells", "node_budget", "entry_budget", "optimizations",
                                         "planted_skip_diagonal_neighbours"}))
    return *e;
  if (const Value* st = cf->Find("strategy")) {
    OG_CASE_TRY(name, r.String("config.strategy", *st));
    auto strategy = ParseStrategy(name);
    if (!strategy) return r.Err("config.strategy", *st, strategy.error().message);
    c.config.strategy = strategy.value();
  }
  OG_CASE_TRY(origin, Vec(r, "config.origin_m", cf->Find("origin_m"), *cf));
  c.config.origin_m = origin;
  const auto number = [&](const char* key, double* out) -> std::optional<Error> {
    auto v = r.Field("config", *cf, key);
    if (!v) return v.error();
    auto x = Num(r, std::string("config.") + key, *v.value());
    if (!x) return x.error();
    *out = x.value();
    return std::nullopt;
  };
  if (auto e = number("root_edge_m", &c.config.root_edge_m)) return *e;
  if (auto e = number("min_edge_m", &c.config.min_edge_m)) return *e;
  if (auto e = number("buffer_m", &c.config.buffer_m)) return *e;
  OG_CASE_TRY(nv, r.Field("config", *cf, "split_threshold"));
  OG_CASE_TRY(n, r.Integer("config.split_threshold", *nv, 1, 10000, "N is a count of primitives"));
  c.config.split_threshold = static_cast<int>(n);
  if (const Value* g = cf->Find("speed_guard")) {
    OG_CASE_TRY(guard, r.Bool("config.speed_guard", *g));
    c.config.speed_guard = guard;
  }
  if (const Value* ov = cf->Find("optimizations")) {
    Optimizations& op = c.config.optimizations;
    const std::pair<const char*, bool*> flags[] = {{"redundant_test_elimination", &op.redundant_test_elimination},
                                                   {"direction_filter", &op.direction_filter},
                                                   {"inside_node_check", &op.inside_node_check},
                                                   {"bbox_prefilter", &op.bbox_prefilter},
                                                   {"carry_unchanged", &op.carry_unchanged},
                                                   {"split_must_pay", &op.split_must_pay},
                                                   {"candidate_cache", &op.candidate_cache}};
    if (auto e = r.Object("config.optimizations", *ov, {"redundant_test_elimination", "direction_filter", "inside_node_check",
                                                        "bbox_prefilter", "carry_unchanged", "split_must_pay",
                                                        "moving_membership_weight", "fat_margin_edges",
                                                        "candidate_cache", "restructure_allowance"}))
      return *e;
    for (const auto& [key, out] : flags)
      if (const Value* f = ov->Find(key)) {
        OG_CASE_TRY(x, r.Bool(std::string("config.optimizations.") + key, *f));
        *out = x;
      }
    if (const Value* wv = ov->Find("moving_membership_weight")) {
      OG_CASE_TRY(wt, r.Integer("config.optimizations.moving_membership_weight", *wv, 1, 1000000,
                                "a moving membership's weight against a pair"));
      op.moving_membership_weight = static_cast<int>(wt);
    }
    if (const Value* mv = ov->Find("fat_margin_edges")) {
      OG_CASE_TRY(fm, Num(r, "config.optimizations.fat_margin_edges", *mv));
      op.fat_margin_edges = fm;  // its range is the index's to check (a located error, not a divergence)
    }
    if (const Value* av = ov->Find("restructure_allowance")) {
      OG_CASE_TRY(al, r.Integer("config.optimizations.restructure_allowance", *av, 0, 1000000,
                                "restructuring decisions per step"));
      op.restructure_allowance = static_cast<int>(al);
    }
  }
  if (const Value* pb = cf->Find("planted_skip_diagonal_neighbours")) {
    OG_CASE_TRY(x, r.Bool("config.planted_skip_diagonal_neighbours", *pb));
    c.config.planted_skip_diagonal_neighbours = x;
  }
  if (const Value* g = cf->Find("grid_cells")) {
    OG_CASE_TRY(x, r.Integer("config.grid_cells", *g, 1, 512, "G is a count of cells per axis, in [1, 512]"));
    c.config.grid_cells = static_cast<int>(x);
  }
  for (const auto& [key, out] : {std::pair{"node_budget", &c.config.node_budget}, std::pair{"entry_budget", &c.config.entry_budget}})
    if (const Value* b = cf->Find(key)) {
      OG_CASE_TRY(x, r.Integer(std::string("config.") + key, *b, 0, std::int64_t{1} << 26, "0 (the default) or a count"));
      *out = static_cast<int>(x);
    }
  // The configuration itself: a bad one is bad input, named here.
  if (auto valid = Index::Create(c.config); !valid) return r.Err("config", *cf, valid.error().message);
  // Shapes are checked against the workspace by an index without budgets: a
  // budget refusal is what a replay shows, not bad input.
  IndexConfig unbounded = c.config;
  unbounded.node_budget = unbounded.entry_budget = 0;
  auto probe = Index::Create(unbounded);
  if (!probe) return r.Err("config", *cf, probe.error().message);

  OG_CASE_TRY(prims, r.Field("case", root, "primitives"));
  if (prims->type != Value::Type::kArray) return r.Err("primitives", *prims, "expected an array");
  for (std::size_t i = 0; i < prims->array.size(); ++i) {
    const Value& p = prims->array[i];
    const std::string path = "primitives[" + std::to_string(i) + "]";
    if (auto e = r.Object(path, p, {"moving", "shape"})) return *e;
    OG_CASE_TRY(mv, r.Field(path, p, "moving"));
    OG_CASE_TRY(moving, r.Bool(path + ".moving", *mv));
    OG_CASE_TRY(sv, r.Field(path, p, "shape"));
    OG_CASE_TRY(shape, ShapeFrom(r, *sv, path + ".shape"));
    if (auto added = probe.value().Add(shape, moving ? Mobility::kMoving : Mobility::kStatic); !added)
      return r.Err(path, p, added.error().message);
    c.prims.emplace_back(shape, moving);
  }
  auto nprims = static_cast<std::int64_t>(c.prims.size());  // grows with each add
  std::vector<CoreKind> kinds;  // each id's kind: a move must keep it
  for (const auto& [shape, moving] : c.prims) kinds.push_back(shape.kind);
  const auto id_at = [&](const std::string& path, const Value& v) -> Result<std::int64_t> {
    if (nprims == 0) return r.Err(path, v, "there are no primitives to name");
    return r.Integer(path, v, 0, nprims - 1, "an id names a primitive (its index in primitives)");
  };
  if (const Value* cp = root.Find("compatible")) {
    if (cp->type != Value::Type::kArray) return r.Err("compatible", *cp, "expected an array of [id, id] pairs");
    for (std::size_t i = 0; i < cp->array.size(); ++i) {
      const Value& pr = cp->array[i];
      const std::string path = "compatible[" + std::to_string(i) + "]";
      if (pr.type != Value::Type::kArray || pr.array.size() != 2) return r.Err(path, pr, "expected a pair [id, id]");
      OG_CASE_TRY(a, id_at(path + "[0]", pr.array[0]));
      OG_CASE_TRY(b, id_at(path + "[1]", pr.array[1]));
      if (a == b) return r.Err(path, pr, "a primitive is not paired with itself");
      c.compatible.emplace_back(static_cast<int>(a), static_cast<int>(b));
    }
  }
  OG_CASE_TRY(steps, r.Field("case", root, "steps"));
  if (steps->type != Value::Type::kArray) return r.Err("steps", *steps, "expected an array of cycles");
  for (std::size_t t = 0; t < steps->array.size(); ++t) {
    const std::string sp = "steps[" + std::to_string(t) + "]";
    const Value* stepp = &steps->array[t];
    std::vector<CaseOp> ops;
    std::string mp = sp;  // the path of the cycle's moves
    if (stepp->type == Value::Type::kObject) {  // {"ops": [...], "moves": [...]}
      const Value& cyc = *stepp;
      if (auto e = r.Object(sp, cyc, {"ops", "moves"})) return *e;
      OG_CASE_TRY(ov, r.Field(sp, cyc, "ops"));
      if (ov->type != Value::Type::kArray) return r.Err(sp + ".ops", *ov, "expected an array of operations");
      for (std::size_t k = 0; k < ov->array.size(); ++k) {
        const Value& opv = ov->array[k];
        const std::string op_path = sp + ".ops[" + std::to_string(k) + "]";
        if (opv.type != Value::Type::kObject || opv.keys.size() != 1)
          return r.Err(op_path, opv, "expected an object with one of add, remove, compatible, incompatible, split_threshold");
        if (auto e = r.Object(op_path, opv, {"add", "remove", "compatible", "incompatible", "split_threshold"})) return *e;
        CaseOp op;
        if (const Value* av = opv.Find("add")) {
          const std::string ap = op_path + ".add";
          if (auto e = r.Object(ap, *av, {"moving", "shape"})) return *e;
          OG_CASE_TRY(mvv, r.Field(ap, *av, "moving"));
          OG_CASE_TRY(mov, r.Bool(ap + ".moving", *mvv));
          OG_CASE_TRY(shv, r.Field(ap, *av, "shape"));
          OG_CASE_TRY(shape, ShapeFrom(r, *shv, ap + ".shape"));
          if (auto added = probe.value().Add(shape, mov ? Mobility::kMoving : Mobility::kStatic); !added)
            return r.Err(ap, *av, added.error().message);
          op.kind = CaseOp::Kind::kAdd;
          op.shape = shape;
          op.moving = mov;
          ++nprims;
          kinds.push_back(shape.kind);
        } else if (const Value* rv = opv.Find("remove")) {
          OG_CASE_TRY(id, id_at(op_path + ".remove", *rv));
          op.kind = CaseOp::Kind::kRemove;
          op.a = static_cast<int>(id);
        } else if (opv.Find("compatible") || opv.Find("incompatible")) {
          const bool set = opv.Find("compatible") != nullptr;
          const std::string key = set ? "compatible" : "incompatible";
          const Value* pv = opv.Find(key);
          if (pv->type != Value::Type::kArray || pv->array.size() != 2)
            return r.Err(op_path + "." + key, *pv, "expected a pair [id, id]");
          OG_CASE_TRY(a, id_at(op_path + "." + key + "[0]", pv->array[0]));
          OG_CASE_TRY(b, id_at(op_path + "." + key + "[1]", pv->array[1]));
          if (a == b) return r.Err(op_path + "." + key, *pv, "a primitive is not paired with itself");
          op.kind = set ? CaseOp::Kind::kCompatible : CaseOp::Kind::kClearCompatible;
          op.a = static_cast<int>(a);
          op.b = static_cast<int>(b);
        } else {
          const Value& nv2 = *opv.Find("split_threshold");
          OG_CASE_TRY(n2, r.Integer(op_path + ".split_threshold", nv2, 1, 10000, "N is a count of primitives"));
          op.kind = CaseOp::Kind::kSplitThreshold;
          op.n = static_cast<int>(n2);
        }
        ops.push_back(op);
      }
      OG_CASE_TRY(mv2, r.Field(sp, cyc, "moves"));
      stepp = mv2;
      mp = sp + ".moves";
    }
    const Value& step = *stepp;
    if (step.type != Value::Type::kArray) return r.Err(mp, step, "expected an array of moves (one cycle)");
    if (!ops.empty()) {
      c.ops.resize(t);
      c.ops.push_back(std::move(ops));
    }
    std::vector<Move> moves;
    for (std::size_t k = 0; k < step.array.size(); ++k) {
      const Value& mv = step.array[k];
      const std::string where = mp + "[" + std::to_string(k) + "]";
      if (auto e = r.Object(where, mv, {"id", "shape"})) return *e;
      OG_CASE_TRY(iv, r.Field(where, mv, "id"));
      OG_CASE_TRY(id, id_at(where + ".id", *iv));
      OG_CASE_TRY(sv, r.Field(where, mv, "shape"));
      OG_CASE_TRY(shape, ShapeFrom(r, *sv, where + ".shape"));
      // A primitive keeps its kind: a sphere that "moves" into a box is no
      // motion, and replayed it would read as the core's divergence.
      if (const CoreKind was = kinds[static_cast<std::size_t>(id)]; shape.kind != was)
        return r.Err(where + ".shape", *sv,
                     "primitive " + std::to_string(id) + " is a " + KindWord(was) + ": a move keeps a primitive's kind (it cannot become a " +
                         KindWord(shape.kind) + ")");
      moves.push_back({static_cast<PrimId>(id), shape});
    }
    c.steps.push_back(std::move(moves));
  }
  if (!c.ops.empty()) c.ops.resize(c.steps.size());  // one list per cycle
#undef OG_CASE_TRY
  return c;
}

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
