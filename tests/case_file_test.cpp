// Case files are read as strictly as scenes: every malformed or
// out-of-range field is refused with its JSON path and line, never truncated,
// cast or ignored and then reported as agreeing.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>

#include "replay.h"
#include "shrink.h"

using namespace octoguard;

namespace {

const char* kCase = R"({
  "format": "octoguard-case/1",
  "property": "P4",
  "seed": 7,
  "config": {"strategy": "octree", "origin_m": ["-0x1p+2", "-0x1p+2", "-0x1p+2"], "root_edge_m": "0x1p+3",
             "min_edge_m": "0x1p+0", "split_threshold": 1, "buffer_m": "0x0p+0", "speed_guard": true},
  "primitives": [
    {"moving": true, "shape": {"kind": "sphere", "a": ["0x1p-1", "0x0p+0", "0x0p+0"], "radius": "0x1p-3"}},
    {"moving": false, "shape": {"kind": "sphere", "a": ["0x1p+0", "0x0p+0", "0x0p+0"], "radius": "0x1p-3"}}
  ],
  "compatible": [],
  "steps": [
    [{"id": 0, "shape": {"kind": "sphere", "a": ["0x1p-1", "0x1p-4", "0x0p+0"], "radius": "0x1p-3"}}]
  ]
})";

// `text` with its first `from` replaced by `to`.
std::string Edited(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  return text;
}

std::string With(const std::string& from, const std::string& to) { return Edited(kCase, from, to); }

std::string Err(const std::string& text) {
  auto c = oracle::ParseCase(text, "case.json");
  return c.ok() ? "(no error)" : c.error().message;
}

// A file of the source tree, whole (tests/inputs, tests/regression).
std::string ReadSource(const std::string& relative) {
  std::ifstream in(std::string(OCTOGUARD_SOURCE_DIR) + "/" + relative);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("case files: the well-formed case reads back and round-trips", "[case][hostile]") {
  auto c = oracle::ParseCase(kCase, "case.json");
  INFO((c.ok() ? std::string() : c.error().message));
  REQUIRE(c.ok());
  CHECK(c.value().seed == 7);
  CHECK(c.value().prims.size() == 2);
  auto again = oracle::ParseCase(oracle::WriteCase(c.value()), "again.json");
  REQUIRE(again.ok());
  CHECK(oracle::WriteCase(again.value()) == oracle::WriteCase(c.value()));
  CHECK_FALSE(oracle::Replay(c.value()).has_value());
}

TEST_CASE("case files: every silent acceptance of before is a located error now", "[case][hostile]") {
  CHECK_THAT(Err(With(R"({"id": 0,)", R"({"id": -5,)")), Catch::Contains("steps[0][0].id (line 13): -5 is outside [0, 1]"));
  CHECK_THAT(Err(With(R"({"id": 0,)", R"({"id": 0.5,)")), Catch::Contains("steps[0][0].id (line 13): 0.5 is not a whole number"));
  CHECK_THAT(Err(With(R"({"id": 0,)", R"({"id": 2,)")), Catch::Contains("steps[0][0].id (line 13): 2 is outside [0, 1]"));
  CHECK_THAT(Err(With(R"("compatible": [])", R"("compatible": [[0, 9]])")),
             Catch::Contains("compatible[0][1] (line 11): 9 is outside [0, 1]"));
  CHECK_THAT(Err(With(R"("compatible": [])", R"("compatible": [[0, "x"]])")),
             Catch::Contains("compatible[0][1] (line 11): expected a number, got a string"));
  CHECK_THAT(Err(With(R"("compatible": [])", R"("compatible": [0])")), Catch::Contains("compatible[0] (line 11): expected a pair"));
  CHECK_THAT(Err(With(R"("steps": [
    [)", R"("steps": [
    {"a": 1}, [)")), Catch::Contains("steps[0].a (line 13): unknown key \"a\" (expected one of: ops, moves)"));
  CHECK_THAT(Err(With(R"("steps": [
    [)", R"("steps": [
    5, [)")), Catch::Contains("steps[0] (line 13): expected an array of moves"));
  CHECK_THAT(Err(With(R"("seed": 7,)", R"("seed": 7, "colour": "red",)")), Catch::Contains("case.colour (line 4): unknown key \"colour\""));
  CHECK_THAT(Err(With(R"("speed_guard": true)", R"("speed_guard": true, "gaurd": 1)")),
             Catch::Contains("config.gaurd (line 6): unknown key"));
  CHECK_THAT(Err(With(R"("radius": "0x1p-3"}},
    {"moving": false)", R"("radius": "0x1p-3", "colour": 1}},
    {"moving": false)")), Catch::Contains("primitives[0].shape.colour (line 8): unknown key"));
  CHECK_THAT(Err(With(R"("split_threshold": 1,)", R"("split_threshold": 1e300,)")),
             Catch::Contains("config.split_threshold (line 6): 1e+300 is outside [1, 10000]"));
  CHECK_THAT(Err(With(R"("seed": 7,)", R"("seed": -1,)")), Catch::Contains("seed (line 4): -1 is outside [0, 9.007199255e+15]"));
  CHECK_THAT(Err(With(R"("speed_guard": true)", R"("speed_guard": 1)")), Catch::Contains("config.speed_guard (line 6): expected true or false"));
  CHECK_THAT(Err(With(R"({"moving": true,)", R"({"moving": "yes",)")), Catch::Contains("primitives[0].moving (line 8): expected true or false"));
  CHECK_THAT(Err(With(R"("property": "P4",)", R"("property": "P9",)")), Catch::Contains("property (line 3): expected P3, P4, P6 or X1"));
  CHECK_THAT(Err(With(R"("radius": "0x1p-3"}},
    {"moving": false)", R"("radius": "big"}},
    {"moving": false)")), Catch::Contains("primitives[0].shape.radius (line 8): \"big\" is not a number"));
  CHECK_THAT(Err(With(R"("kind": "sphere", "a": ["0x1p-1", "0x0p+0")", R"("kind": "sphere", "b": [0, 0, 0], "a": ["0x1p-1", "0x0p+0")")),
             Catch::Contains("primitives[0].shape.b (line 8): \"b\" does not apply to a sphere"));
}

TEST_CASE("case files: an invalid configuration is bad input naming the field, not a divergence", "[case][hostile]") {
  CHECK_THAT(Err(With(R"("min_edge_m": "0x1p+0")", R"("min_edge_m": "0x1.8p+0")")),
             Catch::Contains("config (line 5): index min_edge_m must be root_edge_m / 2^k"));
  CHECK_THAT(Err(With(R"("root_edge_m": "0x1p+3")", R"("root_edge_m": "0x1.8p+3")")),
             Catch::Contains("config (line 5): index root_edge_m must be a power of two"));
  CHECK_THAT(Err(With(R"("a": ["0x1p+0", "0x0p+0", "0x0p+0"])", R"("a": ["0x1p+4", "0x0p+0", "0x0p+0"])")),
             Catch::Contains("primitives[1] (line 9): primitive (extended) is not inside the workspace cube"));
}

TEST_CASE("case files: shrinking keeps the same failure, never trades it for a set-up failure", "[case][shrink]") {
  // The exhaustive check's planted bug (a skipped diagonal neighbour): a
  // membership divergence at cycle 0. Rounding its mover's coordinates used
  // to "shrink" it into a case whose primitive lies outside the workspace
  // (a set-up failure, cycle -1): another failure, not a smaller one.
  auto c = oracle::ParseCase(ReadSource("tests/inputs/planted-diagonal-skip.case.json"), "planted-diagonal-skip.case.json");
  REQUIRE(c);
  const auto d = oracle::Replay(c.value());
  REQUIRE(d);
  REQUIRE(d->cycle == 0);
  CHECK(d->what.find("invariants fail") != std::string::npos);
  // The divergence names its primitive and leaf (for reproduce --picture).
  CHECK(d->a == 1);
  CHECK(d->leaf.has_value());
  int rounds = 0;
  const oracle::Case small = oracle::Shrink(c.value(), &rounds);
  const auto ds = oracle::Replay(small);
  REQUIRE(ds);
  CHECK(ds->cycle >= 0);
  CHECK(ds->what.find("invariants fail") != std::string::npos);
  CHECK(small.NumMoves() <= c.value().NumMoves());
}

namespace {

// Every kind of operation between cycles: an add mid-run, a compatible pair,
// a change of N, a remove; property X1 (beside the reference).
const char* kOpsCase = R"({
  "format": "octoguard-case/1",
  "property": "X1",
  "seed": 0,
  "config": {"strategy": "octree", "origin_m": ["-0x1p+2", "-0x1p+2", "-0x1p+2"], "root_edge_m": "0x1p+3",
             "min_edge_m": "0x1p-1", "split_threshold": 1, "buffer_m": "0x1p-4", "speed_guard": true, "grid_cells": 4},
  "primitives": [
    {"moving": true, "shape": {"kind": "sphere", "a": ["0x1p-1", "0x0p+0", "0x0p+0"], "radius": "0x1p-3"}},
    {"moving": false, "shape": {"kind": "sphere", "a": ["0x1p+0", "0x0p+0", "0x0p+0"], "radius": "0x1p-3"}}
  ],
  "compatible": [],
  "steps": [
    [{"id": 0, "shape": {"kind": "sphere", "a": ["0x1.2p-1", "0x0p+0", "0x0p+0"], "radius": "0x1p-3"}}],
    {"ops": [{"add": {"moving": true, "shape": {"kind": "capsule", "a": ["0x1p+0", "0x1p-2", "0x0p+0"], "b": ["0x1p+0", "0x1p-1", "0x0p+0"], "radius": "0x1p-4"}}},
             {"compatible": [0, 2]}, {"split_threshold": 3}],
     "moves": [{"id": 2, "shape": {"kind": "capsule", "a": ["0x1p+0", "0x1p-3", "0x0p+0"], "b": ["0x1p+0", "0x1p-1", "0x0p+0"], "radius": "0x1p-4"}}]},
    {"ops": [{"remove": 1}, {"incompatible": [0, 2]}],
     "moves": [{"id": 0, "shape": {"kind": "sphere", "a": ["0x1.4p-1", "0x0p+0", "0x0p+0"], "radius": "0x1p-3"}}]}
  ]
})";

std::string OpsErr(const std::string& from, const std::string& to) { return Err(Edited(kOpsCase, from, to)); }

}  // namespace

TEST_CASE("case files: operations between cycles (add, remove, compatible, N) read back, round-trip and replay", "[case][ops]") {
  auto c = oracle::ParseCase(kOpsCase, "ops.json");
  INFO((c.ok() ? std::string() : c.error().message));
  REQUIRE(c.ok());
  REQUIRE(c.value().ops.size() == 3);
  CHECK(c.value().ops[0].empty());
  REQUIRE(c.value().ops[1].size() == 3);
  CHECK(c.value().ops[1][0].kind == oracle::CaseOp::Kind::kAdd);
  CHECK(c.value().ops[1][1].kind == oracle::CaseOp::Kind::kCompatible);
  CHECK(c.value().ops[1][2].n == 3);
  CHECK(c.value().ops[2][0].kind == oracle::CaseOp::Kind::kRemove);
  CHECK(c.value().ops[2][1].kind == oracle::CaseOp::Kind::kClearCompatible);
  CHECK(c.value().NumOps() == 5);
  CHECK(c.value().config.grid_cells == 4);
  const std::string once = oracle::WriteCase(c.value());
  auto again = oracle::ParseCase(once, "again.json");
  REQUIRE(again.ok());
  CHECK(oracle::WriteCase(again.value()) == once);
  CHECK_FALSE(oracle::Replay(c.value()).has_value());
  // The same world judged by the oracle (P6) agrees too: the added capsule
  // and the removal are applied as the index saw them.
  oracle::Case p6 = c.value();
  p6.property = "P6";
  CHECK_FALSE(oracle::Replay(p6).has_value());
}

TEST_CASE("case files: a bad operation is a located error", "[case][ops][hostile]") {
  CHECK_THAT(OpsErr(R"({"remove": 1})", R"({"remove": 3})"), Catch::Contains("steps[2].ops[0].remove (line 17): 3 is outside [0, 2]"));
  CHECK_THAT(OpsErr(R"({"remove": 1})", R"({"remove": 1, "add": 2})"),
             Catch::Contains("steps[2].ops[0] (line 17): expected an object with one of add, remove"));
  CHECK_THAT(OpsErr(R"({"remove": 1})", R"({"rename": 1})"), Catch::Contains("steps[2].ops[0].rename (line 17): unknown key"));
  CHECK_THAT(OpsErr(R"({"compatible": [0, 2]})", R"({"compatible": [2, 2]})"),
             Catch::Contains("steps[1].ops[1].compatible (line 15): a primitive is not paired with itself"));
  CHECK_THAT(OpsErr(R"({"split_threshold": 3})", R"({"split_threshold": 0})"),
             Catch::Contains("steps[1].ops[2].split_threshold (line 15): 0 is outside [1, 10000]"));
  CHECK_THAT(OpsErr(R"("a": ["0x1p+0", "0x1p-2", "0x0p+0"])", R"("a": ["0x1p+3", "0x1p-2", "0x0p+0"])"),
             Catch::Contains("steps[1].ops[0].add (line 14): primitive (extended) is not inside the workspace cube"));
  CHECK_THAT(OpsErr(R"({"incompatible": [0, 2]})", R"({"incompatible": [0]})"),
             Catch::Contains("steps[2].ops[1].incompatible (line 17): expected a pair [id, id]"));
  CHECK_THAT(OpsErr(R"({"ops": [{"remove": 1}, {"incompatible": [0, 2]}],)", R"({"ops": [{"remove": 1}, {"incompatible": [0, 2]}], "colour": 1,)"),
             Catch::Contains("steps[2].colour (line 17): unknown key"));
  CHECK_THAT(OpsErr(R"("grid_cells": 4)", R"("grid_cells": 0)"), Catch::Contains("config.grid_cells (line 6): 0 is outside [1, 512]"));
  // A move keeps the primitive's kind, for an initial primitive and for one
  // an operation added (it was replayed and reported as a divergence).
  CHECK_THAT(OpsErr(R"([{"id": 0, "shape": {"kind": "sphere", "a": ["0x1.2p-1", "0x0p+0", "0x0p+0"], "radius": "0x1p-3"}}])",
                    R"([{"id": 0, "shape": {"kind": "capsule", "a": ["0x1.2p-1", "0x0p+0", "0x0p+0"], "b": ["0x1.2p-1", "0x1p-3", "0x0p+0"], "radius": "0x1p-3"}}])"),
             Catch::Contains("steps[0][0].shape (line 13): primitive 0 is a sphere: a move keeps a primitive's kind (it cannot become a capsule)"));
  CHECK_THAT(OpsErr(R"("moves": [{"id": 2, "shape": {"kind": "capsule", "a": ["0x1p+0", "0x1p-3", "0x0p+0"], "b": ["0x1p+0", "0x1p-1", "0x0p+0"], "radius": "0x1p-4"}}]})",
                    R"("moves": [{"id": 2, "shape": {"kind": "sphere", "a": ["0x1p+0", "0x1p-3", "0x0p+0"], "radius": "0x1p-4"}}]})"),
             Catch::Contains("primitive 2 is a capsule: a move keeps a primitive's kind (it cannot become a sphere)"));
  // A move may name the primitive added in its own cycle, not one added later.
  CHECK_THAT(OpsErr(R"([{"id": 0, "shape": {"kind": "sphere", "a": ["0x1.2p-1")", R"([{"id": 2, "shape": {"kind": "sphere", "a": ["0x1.2p-1")"),
             Catch::Contains("steps[0][0].id (line 13): 2 is outside [0, 1]"));
}

TEST_CASE("case files: the index_ops fuzz target's planted-bug case diverges from the reference, and agrees without the bug",
          "[case][ops][shrink]") {
  // Written by fuzz/index_ops_fuzz.cpp (OCTOGUARD_FUZZ_PLANTED) from its
  // committed corpus and shrunk by `octoguard reproduce --shrink`.
  const std::string text = ReadSource("tests/inputs/index-ops-planted.case.json");
  auto c = oracle::ParseCase(text, "index-ops-planted.case.json");
  REQUIRE(c);
  CHECK(c.value().property == "X1");
  CHECK(c.value().NumOps() > 0);
  CHECK(oracle::WriteCase(c.value()) == text);
  const auto d = oracle::Replay(c.value());
  REQUIRE(d);
  CHECK(d->cycle >= 0);
  CHECK(d->what.find("invariants fail") != std::string::npos);
  oracle::Case clean = c.value();
  clean.config.planted_skip_diagonal_neighbours = false;
  CHECK_FALSE(oracle::Replay(clean).has_value());
  // Shrinking it again keeps the failure and does not grow it.
  const oracle::Case small = oracle::Shrink(c.value());
  const auto ds = oracle::Replay(small);
  REQUIRE(ds);
  CHECK(ds->what.find("invariants fail") != std::string::npos);
  CHECK(small.NumOps() + small.NumMoves() <= c.value().NumOps() + c.value().NumMoves());
}

TEST_CASE("X7: a removed primitive leaves the budget fallback (the index_ops finding)", "[case][ops][budget]") {
  // tests/regression/removed-primitive-on-fallback-not-paired.json, driven by
  // hand: primitive 1 overflows the grid's membership budget, is removed, and
  // must then be neither paired nor reported as on the fallback.
  auto c = oracle::ParseCase(ReadSource("tests/regression/removed-primitive-on-fallback-not-paired.json"),
                             "removed-primitive-on-fallback-not-paired.json");
  REQUIRE(c);
  auto ix = Index::Create(c.value().config).value();
  bool removed_while_on_fallback = false;
  for (std::size_t t = 0; t < c.value().steps.size(); ++t) {
    for (const oracle::CaseOp& op : c.value().ops[t]) {
      if (op.kind == oracle::CaseOp::Kind::kAdd) {
        (void)ix.Add(op.shape, op.moving ? Mobility::kMoving : Mobility::kStatic);
      } else if (op.kind == oracle::CaseOp::Kind::kRemove) {
        removed_while_on_fallback |= ix.OnFallback(op.a);
        REQUIRE(ix.Remove(op.a));
        CHECK_FALSE(ix.OnFallback(op.a));
      }
    }
    const StepReport r = ix.Step(c.value().steps[t]);
    for (const PairHit& h : r.pairs) {
      CHECK(ix.IsActive(h.a));
      CHECK(ix.IsActive(h.b));
    }
    for (const IndexEvent& e : r.events)
      if (e.kind == EventKind::kBudget) CHECK(ix.IsActive(e.id));
  }
  CHECK(removed_while_on_fallback);  // the case still exercises the fallback
  CHECK_FALSE(oracle::Replay(c.value()).has_value());
}

TEST_CASE("case files: the split rule and its weight read back, and a file without them keeps its old meaning", "[case][hostile]") {
  // A file without "optimizations" stands for the switches of the format's
  // first version: every switch on, the paying split rule (d) off.
  auto plain = oracle::ParseCase(kCase, "case.json");
  REQUIRE(plain.ok());
  CHECK_FALSE(plain.value().config.optimizations.split_must_pay);
  CHECK(plain.value().config.optimizations.direction_filter);
  CHECK(oracle::WriteCase(plain.value()).find("optimizations") == std::string::npos);
  // Rule (d) with a weight of its own: written, read back, written the same.
  oracle::Case c = plain.value();
  c.config.optimizations.split_must_pay = true;
  c.config.optimizations.moving_membership_weight = 5;
  const std::string once = oracle::WriteCase(c);
  CHECK_THAT(once, Catch::Contains("\"split_must_pay\": true, \"moving_membership_weight\": 5"));
  auto again = oracle::ParseCase(once, "again.json");
  REQUIRE(again.ok());
  CHECK(again.value().config.optimizations.split_must_pay);
  CHECK(again.value().config.optimizations.moving_membership_weight == 5);
  CHECK(oracle::WriteCase(again.value()) == once);
  CHECK_FALSE(oracle::Replay(again.value()).has_value());
  // The default weight is not written.
  c.config.optimizations.moving_membership_weight = Optimizations{}.moving_membership_weight;
  CHECK(oracle::WriteCase(c).find("moving_membership_weight") == std::string::npos);
  CHECK_THAT(Err(With(R"("speed_guard": true})", R"("speed_guard": true, "optimizations": {"moving_membership_weight": 0}})")),
             Catch::Contains("config.optimizations.moving_membership_weight (line 6): 0 is outside [1, 1000000]"));
  CHECK_THAT(Err(With(R"("speed_guard": true})", R"("speed_guard": true, "optimizations": {"moving_membership_weight": 2.5}})")),
             Catch::Contains("config.optimizations.moving_membership_weight (line 6): 2.5 is not a whole number"));
}
