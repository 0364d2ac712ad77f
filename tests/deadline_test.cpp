// M6: the compute budget in T_r, the injected clock and the deadline event
// (docs/safety-buffer.md, "The compute budget"). The clocks here are
// scripted, so every test is deterministic: an overrun is injected, never
// waited for.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "octoguard/core/monitor.h"
#include "octoguard/io/clock.h"
#include "octoguard/io/report.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/trace.h"
#include "support/paper.h"

using namespace octoguard;
using octoguard::test::kPaper;
using octoguard::test::Paper;

namespace {


// A scripted clock: each cycle's computation takes `cycle_ns`, except cycle
// `late_cycle`, which takes `late_ns` (two reads a cycle: start and end).
struct ScriptedClock {
  std::int64_t now = 1'000'000'000;
  std::int64_t cycle_ns = 2'000;
  std::int64_t late_cycle = -1;
  std::int64_t late_ns = 0;
  std::int64_t reads = 0;
  static std::int64_t Read(void* self) noexcept {
    auto& c = *static_cast<ScriptedClock*>(self);
    const std::int64_t cycle = c.reads / 2;
    if (c.reads++ % 2 == 1) c.now += cycle == c.late_cycle ? c.late_ns : c.cycle_ns;
    return c.now;
  }
  MonitorClock AsClock() {
    MonitorClock m;
    m.now_ns = &ScriptedClock::Read;
    m.context = this;
    return m;
  }
};

int Count(const CycleReport& r, MonitorEventKind k) {
  int n = 0;
  for (const MonitorEvent& e : r.events) n += e.kind == k;
  return n;
}

}  // namespace

TEST_CASE("M6: the compute budget is a term of T_r, and the deadline is the budget or the cycle", "[monitor][deadline][buffer]") {
  const Scene paper = Paper();
  const auto base = DeriveSafetyBudget(paper).value();
  // Not declared: T_r as before (latency + cycle + stop issue, bit for bit),
  // and the deadline is the cycle.
  CHECK_FALSE(base.compute_budget_declared);
  CHECK(base.reaction_s == paper.timing.latency_s + paper.timing.cycle_s + paper.timing.stop_issue_s);
  CHECK(base.robots[0].reaction_m == base.robots[0].speed_mps * (0.005 + 0.03 + 0.0));
  CHECK(base.deadline_s == paper.timing.cycle_s);
  CHECK(base.buffer_m == Approx(1.2 * 0.0254).epsilon(1e-9));

  Scene declared = paper;
  declared.timing.compute_budget_s = 0.002;
  const auto b = DeriveSafetyBudget(declared).value();
  CHECK(b.compute_budget_declared);
  CHECK(b.deadline_s == 0.002);
  CHECK(b.reaction_s == Approx(0.005 + 0.03 + 0.002).epsilon(1e-15));
  for (std::size_t r = 0; r < b.robots.size(); ++r) {
    CHECK(b.robots[r].reaction_m == Approx(b.robots[r].speed_mps * 0.037).epsilon(1e-14));
    CHECK(b.robots[r].buffer_m == Approx(base.robots[r].buffer_m + b.robots[r].speed_mps * 0.002).epsilon(1e-12));
  }
  CHECK(b.buffer_m > base.buffer_m);

  // At most the cycle (else samples queue and T_r grows without bound), finite, not negative.
  Scene over = paper;
  over.timing.compute_budget_s = paper.timing.cycle_s;
  CHECK(DeriveSafetyBudget(over).ok());  // equal to the cycle: allowed
  over.timing.compute_budget_s = std::nextafter(paper.timing.cycle_s, 1.0);
  auto bad = DeriveSafetyBudget(over);
  REQUIRE_FALSE(bad.ok());
  CHECK_THAT(bad.error().message, Catch::Contains("timing.compute_budget_s") && Catch::Contains("exceeds timing.cycle_s"));
  for (const double v : {-1e-9, std::nan(""), std::numeric_limits<double>::infinity()}) {
    Scene s = paper;
    s.timing.compute_budget_s = v;
    auto e = DeriveSafetyBudget(s);
    REQUIRE_FALSE(e.ok());
    CHECK_THAT(e.error().message, Catch::Contains("compute_budget_s must be finite and >= 0"));
  }
}

TEST_CASE("M6: timing.compute_budget_s in scene files: read, located when out of range, written back", "[monitor][deadline][formats]") {
  std::string text = ReadFile(kPaper + "scene.json").value();
  const std::string key = "\"cycle_s\": 0.03";
  REQUIRE(text.find(key) != std::string::npos);
  std::string with = text;
  with.replace(with.find(key), key.size(), key + ",\n    \"compute_budget_s\": 0.0015");
  auto s = ParseScene(with, "budget.json");
  REQUIRE(s.ok());
  CHECK(s.value().timing.compute_budget_s == 0.0015);
  CHECK(s.value().LineOf("timing.compute_budget_s") > 0);
  // Written back by the scene writer, and read again the same.
  auto again = ParseScene(WriteScene(s.value()), "again.json");
  REQUIRE(again.ok());
  CHECK(again.value().timing.compute_budget_s == 0.0015);
  // Not declared: not written.
  CHECK(WriteScene(Paper()).find("compute_budget_s") == std::string::npos);

  std::string over = text;
  over.replace(over.find(key), key.size(), key + ",\n    \"compute_budget_s\": 0.031");
  auto e = ParseScene(over, "over.json");
  REQUIRE_FALSE(e.ok());
  INFO(e.error().message);
  CHECK_THAT(e.error().message, Catch::Contains("over.json") && Catch::Contains("timing.compute_budget_s") &&
                                    Catch::Contains("at most timing.cycle_s"));
  CHECK_THAT(e.error().message, Catch::Contains("timing.compute_budget_s (line 16): 0.031 is outside [0, 0.03]"));
}

TEST_CASE("M6: a cycle over its deadline ends with a deadline event, the rest of the cycle untouched", "[monitor][deadline]") {
  Scene scene = Paper();
  scene.timing.compute_budget_s = 0.001;  // 1 ms
  ScriptedClock clock;
  clock.cycle_ns = 900'000;               // 0.9 ms: in time
  clock.late_cycle = 302;                 // task 3's first imminent collision
  clock.late_ns = 1'000'001;              // 1 ns over
  MonitorOptions clocked;
  clocked.clock = clock.AsClock();
  Monitor m = Monitor::Create(scene, clocked).value();
  Monitor plain = Monitor::Create(scene).value();       // no clock: no deadline check
  MonitorOptions naive_options;
  naive_options.strategy = Strategy::kNaive;
  Monitor naive = Monitor::Create(scene, naive_options).value();
  auto t = LoadTrace(kPaper + "task3.csv", m.JointNames(), m.MovableObjects()).value();
  int late = 0;
  for (std::size_t row = 0; row < t.rows(); ++row) {
    const CycleReport r = m.Step(t.joints[row], {}, t.time_s[row]);
    const CycleReport p = plain.Step(t.joints[row], {}, t.time_s[row]);
    const CycleReport n = naive.Step(t.joints[row], {}, t.time_s[row]);
    CHECK(p.elapsed_ns == -1);
    CHECK(Count(p, MonitorEventKind::kDeadline) == 0);
    const bool is_late = static_cast<std::int64_t>(row) == clock.late_cycle;
    CHECK(r.elapsed_ns == (is_late ? clock.late_ns : clock.cycle_ns));
    REQUIRE(r.events.size() == p.events.size() + (is_late ? 1 : 0));
    // Every other event identical, in order, to the unclocked monitor's.
    for (std::size_t i = 0; i < p.events.size(); ++i)
      CHECK(FormatEventRecord(m, r.cycle, r.events[i]) == FormatEventRecord(plain, p.cycle, p.events[i]));
    // The index stays exact: the same pairs as naive.
    REQUIRE(Count(r, MonitorEventKind::kImminentCollision) == Count(n, MonitorEventKind::kImminentCollision));
    if (is_late) {
      ++late;
      const MonitorEvent& d = r.events.back();
      CHECK(d.kind == MonitorEventKind::kDeadline);
      CHECK(d.value == Approx(1.000001e-3).epsilon(1e-12));
      CHECK(d.bound == 0.001);
      CHECK(std::string(d.unit) == "s");
      CHECK(d.a == -1);
      CHECK(d.b == -1);
      CHECK(d.joint == -1);
      CHECK(Count(r, MonitorEventKind::kImminentCollision) > 0);  // the collision is still reported
      const std::string text = FormatEventText(m, r.cycle, d);
      CHECK_THAT(text, Catch::StartsWith("cycle 302  deadline  -  ") && Catch::Contains("0.001000001 s > deadline 0.001 s"));
      CHECK_THAT(FormatEventJson(m, r.cycle, d), Catch::Contains("\"kind\":\"deadline\"") && Catch::Contains("\"unit\":\"s\""));
    }
  }
  CHECK(late == 1);
  std::string why;
  CHECK(m.index().Validate(&why));
  INFO(why);
}

TEST_CASE("M6: the deadline's boundary: exactly the budget is in time, one nanosecond more is late", "[monitor][deadline]") {
  for (const bool declared : {true, false}) {
    Scene scene = Paper();
    if (declared) scene.timing.compute_budget_s = 0.0005;
    const std::int64_t deadline_ns = declared ? 500'000 : 30'000'000;  // the budget, else the cycle
    ScriptedClock clock;
    clock.cycle_ns = deadline_ns;  // every cycle takes exactly the deadline
    clock.late_cycle = 5;
    clock.late_ns = deadline_ns + 1;
    MonitorOptions o;
    o.clock = clock.AsClock();
    Monitor m = Monitor::Create(scene, o).value();
    auto t = LoadTrace(kPaper + "task1.csv", m.JointNames(), m.MovableObjects()).value();
    for (std::size_t row = 0; row < 10; ++row) {
      const CycleReport r = m.Step(t.joints[row], {}, t.time_s[row]);
      INFO("declared " << declared << ", cycle " << row);
      CHECK(Count(r, MonitorEventKind::kDeadline) == (row == 5 ? 1 : 0));
    }
  }
}

TEST_CASE("M6: a cycle refused for its input is still held to its deadline", "[monitor][deadline][faults]") {
  Scene scene = Paper();
  scene.timing.compute_budget_s = 0.001;
  ScriptedClock clock;
  clock.late_cycle = 0;
  clock.late_ns = 5'000'000;
  MonitorOptions o;
  o.clock = clock.AsClock();
  Monitor m = Monitor::Create(scene, o).value();
  const std::vector<double> too_few(3, 0.0);
  const CycleReport r = m.Step(too_few);
  CHECK(Count(r, MonitorEventKind::kInputFault) == 1);
  CHECK(Count(r, MonitorEventKind::kDeadline) == 1);
  CHECK(r.events.back().kind == MonitorEventKind::kDeadline);
  CHECK(r.elapsed_ns == 5'000'000);
}

TEST_CASE("M6: the steady clock reads forward, and a 1 ns budget makes every real cycle late", "[monitor][deadline]") {
  const MonitorClock c = SteadyMonitorClock();
  REQUIRE(c.Set());
  const std::int64_t a = c.now_ns(c.context), b = c.now_ns(c.context);
  CHECK(b >= a);
  Scene scene = Paper();
  scene.timing.compute_budget_s = 1e-9;
  MonitorOptions o;
  o.clock = c;
  Monitor m = Monitor::Create(scene, o).value();
  auto t = LoadTrace(kPaper + "task2.csv", m.JointNames(), m.MovableObjects()).value();
  int late = 0;
  for (std::size_t row = 0; row < t.rows(); ++row) {
    const CycleReport r = m.Step(t.joints[row], {}, t.time_s[row]);
    CHECK(r.elapsed_ns >= 0);
    late += Count(r, MonitorEventKind::kDeadline);
  }
  // A Step takes far more than 1 ns; a zero-length reading (a coarse clock)
  // would be in time, so allow a few.
  CHECK(late >= static_cast<int>(t.rows()) - 5);
}
