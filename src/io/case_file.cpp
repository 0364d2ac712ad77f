// Case files: the format, read (with located errors) and written.
#include "octoguard/io/case_file.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "octoguard/io/json.h"

namespace octoguard {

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


}  // namespace octoguard
