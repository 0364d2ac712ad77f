// Case files are read as strictly as scenes: every malformed or
// out-of-range field is refused with its JSON path and line, never truncated,
// cast or ignored and then reported as agreeing.
#include <catch2/catch.hpp>

#include <string>

#include "replay.h"
#include "shrink.h"
#include "support/case_text.h"

using namespace octoguard;

using namespace octoguard::test;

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
