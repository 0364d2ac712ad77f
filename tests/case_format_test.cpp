// Case files are read as strictly as scenes: every malformed or
// out-of-range field is refused with its JSON path and line, never truncated,
// cast or ignored and then reported as agreeing. The format alone
// (octoguard/io/case_file.h), without the exact oracle: these run in every
// build, the coverage and MC/DC trees included.
#include <catch2/catch.hpp>

#include <string>

#include "octoguard/io/case_file.h"
#include "support/case_text.h"

using namespace octoguard;
using namespace octoguard::test;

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

TEST_CASE("case files: a vector is exactly three numbers: two, four and a number alone are refused", "[case][hostile]") {
  // Found by the mutation sample (case_file.cpp, the vector check's `||`
  // made `&&` survived): no test gave an array of the wrong length.
  const std::string three = R"("a": ["0x1p-1", "0x0p+0", "0x0p+0"])";
  CHECK_THAT(Err(With(three, R"("a": ["0x1p-1", "0x0p+0"])")), Catch::Contains("primitives[0].shape.a (line 8): expected 3 numbers"));
  CHECK_THAT(Err(With(three, R"("a": ["0x1p-1", "0x0p+0", "0x0p+0", "0x0p+0"])")),
             Catch::Contains("primitives[0].shape.a (line 8): expected 3 numbers"));
  CHECK_THAT(Err(With(three, R"("a": "0x1p-1")")), Catch::Contains("primitives[0].shape.a (line 8): expected 3 numbers"));
  CHECK(Err(kCase) == "(no error)");
}

TEST_CASE("case files: the writer's text reads back to the same case, operations included, byte for byte", "[case]") {
  // The format alone: written, read, written again (the replay of these
  // cases is tested beside the exact oracle, tests/case_file_test.cpp).
  for (const char* text : {kCase, kOpsCase}) {
    auto c = ParseCase(text, "case.json");
    REQUIRE(c.ok());
    const std::string once = WriteCase(c.value());
    auto again = ParseCase(once, "again.json");
    REQUIRE(again.ok());
    CHECK(WriteCase(again.value()) == once);
    CHECK(again.value().steps.size() == c.value().steps.size());
    CHECK(again.value().NumMoves() == c.value().NumMoves());
    CHECK(again.value().NumOps() == c.value().NumOps());
    CHECK(again.value().prims.size() == c.value().prims.size());
  }
  auto ops = ParseCase(kOpsCase, "ops.json");
  REQUIRE(ops.ok());
  CHECK(ops.value().ops[1][0].kind == CaseOp::Kind::kAdd);
  CHECK(ops.value().ops[2][0].kind == CaseOp::Kind::kRemove);
  // Every switch and budget of the configuration round-trips too.
  Case c = ParseCase(kCase, "case.json").value();
  c.config.optimizations.split_must_pay = true;
  c.config.optimizations.moving_membership_weight = 7;
  c.config.optimizations.fat_margin_edges = 0.25;
  c.config.optimizations.restructure_allowance = 1000000;
  c.config.node_budget = 64;
  c.config.entry_budget = 4096;
  c.config.strategy = Strategy::kGrid;
  const std::string once = WriteCase(c);
  auto back = ParseCase(once, "back.json");
  REQUIRE(back.ok());
  CHECK(WriteCase(back.value()) == once);
  CHECK(back.value().config.optimizations.moving_membership_weight == 7);
  CHECK(back.value().config.optimizations.fat_margin_edges == 0.25);
  CHECK(back.value().config.optimizations.restructure_allowance == 1000000);
  CHECK(back.value().config.node_budget == 64);
  CHECK(back.value().config.entry_budget == 4096);
  CHECK(back.value().config.strategy == Strategy::kGrid);
}

TEST_CASE("case files: the restructure allowance is a whole number in [0, 1000000], both ends included", "[case][hostile]") {
  // Found by the mutation run: no test gave a case an allowance, so moving
  // either end of its range, or dropping its assignment, survived.
  const std::string at = R"("speed_guard": true)";
  const auto allowance = [&](const std::string& n) {
    return With(at, R"("speed_guard": true, "optimizations": {"restructure_allowance": )" + n + "}");
  };
  for (const char* n : {"0", "7", "1000000"}) {
    INFO(n);
    auto c = ParseCase(allowance(n), "case.json");
    REQUIRE(c.ok());
    CHECK(c.value().config.optimizations.restructure_allowance == std::stoi(n));
  }
  CHECK_THAT(Err(allowance("-1")),
             Catch::Contains("config.optimizations.restructure_allowance (line 6): -1 is outside [0, 1000000]"));
  CHECK_THAT(Err(allowance("1000001")),
             Catch::Contains("config.optimizations.restructure_allowance (line 6): 1000001 is outside [0, 1000000]"));
  CHECK_THAT(Err(allowance("2.5")), Catch::Contains("config.optimizations.restructure_allowance (line 6): 2.5 is not a whole number"));
}

// Found by the full mutation run of the file formats on ae5dfe7: the case
// file's meaning without "optimizations", each switch written alone, the
// budgets' range, the compatible pairs, the kinds of operations, and the
// JSON path of a cycle's moves were each read by no test.
TEST_CASE("case files: a case without optimizations keeps the switches of the format, every other default written when it differs",
          "[case]") {
  const Case plain = ParseCase(kCase, "case.json").value();
  const Optimizations& op = plain.config.optimizations;
  const Optimizations index_default;
  // The format's meaning, not the index's defaults (which differ here).
  CHECK_FALSE(op.split_must_pay);
  CHECK(op.fat_margin_edges == 0.0);
  CHECK_FALSE(op.candidate_cache);
  CHECK(op.restructure_allowance == 0);
  CHECK(index_default.candidate_cache);
  CHECK(index_default.restructure_allowance != 0);
  CHECK(plain.NumMoves() == 1);
  CHECK(plain.NumOps() == 0);
  const Case ops = ParseCase(kOpsCase, "ops.json").value();
  CHECK(ops.NumMoves() == 3);
  CHECK(ops.NumOps() == 5);
  // Each switch alone differing from the format's default is written, and
  // read back to the same value.
  const std::vector<std::pair<const char*, void (*)(Optimizations&)>> one = {
      {"redundant_test_elimination", [](Optimizations& o) { o.redundant_test_elimination = false; }},
      {"direction_filter", [](Optimizations& o) { o.direction_filter = false; }},
      {"inside_node_check", [](Optimizations& o) { o.inside_node_check = false; }},
      {"bbox_prefilter", [](Optimizations& o) { o.bbox_prefilter = false; }},
      {"carry_unchanged", [](Optimizations& o) { o.carry_unchanged = false; }},
      {"split_must_pay", [](Optimizations& o) { o.split_must_pay = true; }},
      {"moving_membership_weight", [](Optimizations& o) { o.moving_membership_weight = 3; }},
      {"fat_margin_edges", [](Optimizations& o) { o.fat_margin_edges = 0.5; }},
      {"candidate_cache", [](Optimizations& o) { o.candidate_cache = true; }},
      {"restructure_allowance", [](Optimizations& o) { o.restructure_allowance = 9; }},
  };
  for (const auto& [name, set] : one) {
    INFO(name);
    Case c = plain;
    set(c.config.optimizations);
    const std::string text = WriteCase(c);
    CHECK_THAT(text, Catch::Contains("\"optimizations\": {"));
    auto back = ParseCase(text, "back.json");
    REQUIRE(back.ok());
    Optimizations want = c.config.optimizations, got = back.value().config.optimizations;
    CHECK(got.redundant_test_elimination == want.redundant_test_elimination);
    CHECK(got.direction_filter == want.direction_filter);
    CHECK(got.inside_node_check == want.inside_node_check);
    CHECK(got.bbox_prefilter == want.bbox_prefilter);
    CHECK(got.carry_unchanged == want.carry_unchanged);
    CHECK(got.split_must_pay == want.split_must_pay);
    CHECK(got.moving_membership_weight == want.moving_membership_weight);
    CHECK(got.fat_margin_edges == want.fat_margin_edges);
    CHECK(got.candidate_cache == want.candidate_cache);
    CHECK(got.restructure_allowance == want.restructure_allowance);
  }
  // Nothing differs: no "optimizations" written (the file of before).
  CHECK_THAT(WriteCase(plain), !Catch::Contains("optimizations"));
  // The writer writes the budgets it is given, 1 included (which the index
  // then refuses, named: the file says what the case held).
  Case tiny = plain;
  tiny.config.node_budget = 1;
  tiny.config.entry_budget = 1;
  CHECK_THAT(WriteCase(tiny), Catch::Contains("\"node_budget\": 1, \"entry_budget\": 1"));
}

TEST_CASE("case files: speed_guard, budgets in [0, 2^26], compatible pairs, operation kinds and the moves' path are read as written",
          "[case][hostile]") {
  const std::string guard = R"("speed_guard": true)";
  auto off = ParseCase(With(guard, R"("speed_guard": false)"), "case.json");
  REQUIRE(off.ok());
  CHECK_FALSE(off.value().config.speed_guard);
  // A budget of 0 is the default (none); past 2^26 it is refused by the reader.
  auto zero = ParseCase(With(guard, R"("speed_guard": true, "node_budget": 0, "entry_budget": 0)"), "case.json");
  REQUIRE(zero.ok());
  CHECK(zero.value().config.node_budget == 0);
  CHECK_THAT(Err(With(guard, R"("speed_guard": true, "node_budget": 67108865)")),
             Catch::Contains("config.node_budget (line 6): 67108865 is outside [0, 67108864]"));
  CHECK_THAT(Err(With(guard, R"("speed_guard": true, "entry_budget": -1)")),
             Catch::Contains("config.entry_budget (line 6): -1 is outside [0, 67108864]"));
  // A budget too small for the case's shapes is the replay's to show (a
  // budget refusal), not bad input: the shapes are checked without budgets.
  auto tight = ParseCase(With(guard, R"("speed_guard": true, "entry_budget": 1)"), "case.json");
  INFO((tight.ok() ? "" : tight.error().message));
  REQUIRE(tight.ok());
  CHECK(tight.value().config.entry_budget == 1);
  // One primitive is named by id 0; with none, no id names anything.
  const std::string second = R"(,
    {"moving": false, "shape": {"kind": "sphere", "a": ["0x1p+0", "0x0p+0", "0x0p+0"], "radius": "0x1p-3"}})";
  const std::string one = With(second, "");
  auto single = ParseCase(one, "case.json");
  INFO((single.ok() ? "" : single.error().message));
  REQUIRE(single.ok());
  CHECK(single.value().prims.size() == 1);
  CHECK_THAT(Err(Edited(one, R"({"moving": true, "shape": {"kind": "sphere", "a": ["0x1p-1", "0x0p+0", "0x0p+0"], "radius": "0x1p-3"}})", "")),
             Catch::Contains("steps[0][0].id (line 12): there are no primitives to name"));
  // The compatible pairs are the case's.
  auto paired = ParseCase(With(R"("compatible": [])", R"("compatible": [[1, 0]])"), "case.json");
  REQUIRE(paired.ok());
  REQUIRE(paired.value().compatible.size() == 1);
  CHECK(paired.value().compatible[0] == std::pair<int, int>(1, 0));
  // Each operation keeps its kind and operands.
  const Case ops = ParseCase(kOpsCase, "ops.json").value();
  REQUIRE(ops.ops.size() == 3);
  REQUIRE(ops.ops[1].size() == 3);
  CHECK(ops.ops[1][0].kind == CaseOp::Kind::kAdd);
  CHECK(ops.ops[1][0].moving);
  CHECK(ops.ops[1][1].kind == CaseOp::Kind::kCompatible);
  CHECK(ops.ops[1][1].a == 0);
  CHECK(ops.ops[1][1].b == 2);
  CHECK(ops.ops[1][2].kind == CaseOp::Kind::kSplitThreshold);
  CHECK(ops.ops[1][2].n == 3);
  REQUIRE(ops.ops[2].size() == 2);
  CHECK(ops.ops[2][1].kind == CaseOp::Kind::kClearCompatible);
  // A move of a cycle with operations is named by its path under "moves".
  CHECK_THAT(OpsErr(R"("moves": [{"id": 0, "shape": {"kind": "sphere", "a": ["0x1.4p-1")",
                    R"("moves": [{"id": 7, "shape": {"kind": "sphere", "a": ["0x1.4p-1")"),
             Catch::Contains("steps[2].moves[0].id (line 18): 7 is outside [0, 2]"));
  // "half" and "R" belong to a box only, "b" to a capsule only.
  CHECK_THAT(Err(With(R"("kind": "sphere", "a": ["0x1p-1", "0x0p+0")", R"("kind": "sphere", "half": [1, 1, 1], "a": ["0x1p-1", "0x0p+0")")),
             Catch::Contains("primitives[0].shape.half (line 8): \"half\" does not apply to a sphere"));
  CHECK_THAT(Err(With(R"("kind": "sphere", "a": ["0x1p-1", "0x0p+0")", R"("kind": "sphere", "R": [1, 0, 0], "a": ["0x1p-1", "0x0p+0")")),
             Catch::Contains("primitives[0].shape.R (line 8): \"R\" does not apply to a sphere"));
}
