// Bounded resources and hostile input: every test here is an input
// of a class that once made octoguard crash, grow without bound, break its
// own output format or accept bad input without a word. Resources are
// asserted as counts (nodes, pool sizes), never as wall time.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "octoguard/io/case_file.h"
#include "octoguard/io/json.h"
#include "octoguard/core/monitor.h"
#include "octoguard/io/picture.h"
#include "octoguard/io/replay_page.h"
#include "octoguard/io/report.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/timing.h"
#include "octoguard/io/waypoints.h"
#include "octoguard/io/trace.h"

using namespace octoguard;

namespace {

const std::string kInputs = std::string(OCTOGUARD_SOURCE_DIR) + "/tests/inputs/";

Scene MustParse(const std::string& text) {
  auto s = ParseScene(text, "hostile.json");
  INFO((s.ok() ? std::string() : s.error().message));
  REQUIRE(s.ok());
  return s.value();
}

std::string ParseError(const std::string& text) {
  auto s = ParseScene(text, "hostile.json");
  return s.ok() ? "(no error)" : s.error().message;
}

// A 3-link arm over `statics` (JSON objects), cycle `cycle_s`, N `n`.
std::string ArmScene(double cycle_s, int n, const std::string& statics, const std::string& octree_extra = "") {
  char timing[64];
  std::snprintf(timing, sizeof timing, "%.6g", cycle_s);
  return std::string(R"({"workspace": {"origin_m": [-4, -4, -4], "edge_m": 8},
  "octree": {"split_threshold": )") +
         std::to_string(n) + octree_extra + R"(},
  "timing": {"cycle_s": )" + timing + R"(, "latency_s": 0.002, "braking_s": 0.02},
  "robots": [{"name": "arm", "max_speed_mps": 1.0,
    "links": [{"name": "base"},
              {"name": "l1", "primitives": [{"type": "capsule", "a_m": [0, 0, 0], "b_m": [0.5, 0, 0], "radius_m": 0.06}]},
              {"name": "l2", "primitives": [{"type": "capsule", "a_m": [0, 0, 0], "b_m": [0.4, 0, 0], "radius_m": 0.05}]},
              {"name": "l3", "primitives": [{"type": "capsule", "a_m": [0, 0, 0], "b_m": [0.2, 0, 0], "radius_m": 0.04}]}],
    "joints": [{"name": "j1", "type": "revolute", "parent": "base", "child": "l1", "origin": {"xyz_m": [0, 0, 0.3]},
                "axis": [0, 0, 1], "lower": -3, "upper": 3, "velocity": 1},
               {"name": "j2", "type": "revolute", "parent": "l1", "child": "l2", "origin": {"xyz_m": [0.5, 0, 0]},
                "axis": [0, 1, 0], "lower": -2, "upper": 2, "velocity": 1},
               {"name": "j3", "type": "revolute", "parent": "l2", "child": "l3", "origin": {"xyz_m": [0.4, 0, 0]},
                "axis": [0, 1, 0], "lower": -2, "upper": 2, "velocity": 1}]}],
  "objects": [)" + statics + "]}";
}

// The 3-link arm beside a box, one cycle stepped at home: the monitor the
// replay recorder's tests record from, and an imminent pair of it (arm link
// 0 and the box, primitive 3) to put in their hand-made cycles.
Monitor BoxArmMonitor(double cycle_s) {
  const Scene scene = MustParse(ArmScene(
      cycle_s, 2, R"({"name": "box", "pose": {"xyz_m": [1, 0, 0.3]}, "shape": {"type": "box", "half_extents_m": [0.1, 0.1, 0.1]}})"));
  Monitor m = Monitor::Create(scene).value();
  (void)m.Step(std::vector<double>{0.0, 0.0, 0.0});
  return m;
}

MonitorEvent ArmBoxPair() {
  MonitorEvent e;
  e.kind = MonitorEventKind::kImminentCollision;
  e.a = 0;
  e.b = 3;
  return e;
}

// n spheres of radius r around (x, 0, z), each overlapping every other one.
std::string OverlappingSpheres(int n, double x, double z, double r) {
  std::string out;
  for (int i = 0; i < n; ++i) {
    char b[200];
    std::snprintf(b, sizeof b, R"(%s{"name": "s%d", "pose": {"xyz_m": [%.4f, %.4f, %.4f]}, "shape": {"type": "sphere", "center_m": [0, 0, 0], "radius_m": %.3f}})",
                  i ? ", " : "", i, x + 0.01 * i, 0.005 * i, z, r);
    out += b;
  }
  return out;
}

// 30 small separate spheres in a row along x (JSON objects): the fine edge
// wants many nodes for them.
std::string SphereRow() {
  std::string row;
  for (int i = 0; i < 30; ++i) {
    char b[200];
    std::snprintf(b, sizeof b, R"(%s{"name": "r%d", "pose": {"xyz_m": [%.3f, 0.3, 0.2]}, "shape": {"type": "sphere", "center_m": [0, 0, 0], "radius_m": 0.01}})",
                  i ? ", " : "", i, -0.9 + 0.06 * i);
    row += b;
  }
  return row;
}

// The imminent-collision pairs of a cycle's report, in report order.
std::vector<std::pair<int, int>> Imminent(const CycleReport& r) {
  std::vector<std::pair<int, int>> out;
  for (const auto& e : r.events)
    if (e.kind == MonitorEventKind::kImminentCollision) out.emplace_back(e.a, e.b);
  return out;
}

}  // namespace

TEST_CASE("scene files: each name of a compatible pair must name a primitive, the first as the second", "[hostile]") {
  // Found by the mutation run on ae5dfe7: no test gave an unknown name as
  // the first of a pair, so checking only the second survived.
  const std::string ball = R"({"name": "ball", "shape": {"type": "sphere", "center_m": [1, 1, 1], "radius_m": 0.1}})";
  const std::string base = ArmScene(0.01, 2, ball);
  const auto with_pair = [&](const std::string& pair) {
    std::string t = base;
    t.insert(t.size() - 1, R"(, "compatible": [)" + pair + "]");
    return t;
  };
  CHECK(ParseError(with_pair(R"(["arm/l1", "ball"])")) == "(no error)");
  CHECK(MustParse(with_pair(R"(["arm/l1", "ball"])")).compatible.size() == 1);
  CHECK_THAT(ParseError(with_pair(R"(["nobody", "ball"])")), Catch::Contains("compatible[0][0]") && Catch::Contains("no primitive named \"nobody\""));
  CHECK_THAT(ParseError(with_pair(R"(["ball", "nobody"])")), Catch::Contains("compatible[0][1]") && Catch::Contains("no primitive named \"nobody\""));
}

TEST_CASE("scene files: a robot's joints are one fewer than its links, and the message counts both", "[hostile]") {
  // Found by the mutation run on ae5dfe7: no test read the count of joints
  // the message asks for.
  std::string text = ArmScene(0.01, 2, "");
  const std::string last = R"(,
               {"name": "j3")";
  const auto at = text.find(last);
  REQUIRE(at != std::string::npos);
  const auto end = text.find("}]}]", at);
  REQUIRE(end != std::string::npos);
  text.erase(at, end + 1 - at);  // j3 gone: 4 links, 2 joints
  CHECK_THAT(ParseError(text), Catch::Contains("robots[0].joints (line 9): a robot of 4 links needs 3 joints, got 2"));
}

TEST_CASE("scene names: a link's primitives are named robot/link, robot/link/INDEX when it has several, or by their own name", "[hostile]") {
  // Found by the mutation run: no scene had a link of several unnamed
  // primitives, so dropping the index from their names survived.
  std::string text = ArmScene(0.01, 2, "");
  const std::string one = R"({"type": "capsule", "a_m": [0, 0, 0], "b_m": [0.4, 0, 0], "radius_m": 0.05})";
  const std::string l2 = R"("primitives": [)" + one + "]";
  const auto at = text.find(l2);
  REQUIRE(at != std::string::npos);
  text.replace(at, l2.size(), R"("primitives": [)" + one + ", " + one + ", " +
                                 R"({"name": "tip", "type": "sphere", "center_m": [0.4, 0, 0], "radius_m": 0.05}])");
  const Scene s = MustParse(text);
  REQUIRE(s.robots.at(0).links.at(1).primitives.size() == 1);
  CHECK(s.robots[0].links[1].primitives[0].name == "arm/l1");
  REQUIRE(s.robots[0].links.at(2).primitives.size() == 3);
  CHECK(s.robots[0].links[2].primitives[0].name == "arm/l2/0");
  CHECK(s.robots[0].links[2].primitives[1].name == "arm/l2/1");
  CHECK(s.robots[0].links[2].primitives[2].name == "arm/l2/tip");
}

TEST_CASE("X7: two overlapping boxes with N = 1 (the 274-byte scene) set up in one node", "[hostile][budget]") {
  // Before the split rule this subdivided the overlap to the minimum edge and
  // ended in std::bad_alloc after 38 s and 3 GB.
  auto scene = LoadScene(kInputs + "overlapping-boxes-n1.json");
  REQUIRE(scene.ok());
  auto m = Monitor::Create(scene.value());
  REQUIRE(m.ok());
  CHECK(m.value().index().Stats().nodes == 1);
  CHECK(m.value().index().Totals().splits == 0);
  CHECK(m.value().index().Validate());
  CHECK(m.value().Budget().min_edge_m == m.value().Budget().speed_min_edge_m);  // no coarsening was needed
}

TEST_CASE("X7: overlapping spheres at 1 and 2 kHz set up and run within the node budget", "[hostile][budget]") {
  // Before: 19 s and 1.8 GB before the first cycle at 1 kHz; at 2 kHz it died.
  for (const double cycle_s : {0.001, 0.0005}) {
    INFO("cycle " << cycle_s << " s");
    const Scene s = MustParse(ArmScene(cycle_s, 10, OverlappingSpheres(14, 0.6, 0.25, 0.08)));
    auto created = Monitor::Create(s);
    INFO((created.ok() ? std::string() : created.error().message));
    REQUIRE(created.ok());
    Monitor& m = created.value();
    const int budget = DefaultNodeBudget(m.PrimitiveNames().size());
    CHECK(m.index().NodePoolSize() <= budget);
    CHECK(m.index().Stats().nodes < 200);  // the overlap is one dense region, not a forest of minimum cells
    // The arm sweeps through the cluster at its speed bound.
    std::vector<double> q(3, 0.0);
    long pairs = 0;
    for (int k = 0; k < 400; ++k) {
      q[0] = -0.3 + 0.9 * cycle_s * k;  // rad; |v| <= 1.1 m * 0.9 rad/s < 1 m/s
      const CycleReport r = m.Step(q, {}, cycle_s * k);
      for (const auto& e : r.events) {
        CHECK(e.kind != MonitorEventKind::kSpeedBound);
        pairs += e.kind == MonitorEventKind::kImminentCollision;
      }
      REQUIRE(m.index().NodePoolSize() <= budget);
    }
    std::string why;
    CHECK(m.index().Validate(&why));
    CHECK(pairs > 0);
  }
}

TEST_CASE("X7: a node budget too small for the speed's minimum edge coarsens the edge, reports stay naive's", "[hostile][budget]") {
  // Small separate spheres in a row: the fine edge wants many nodes; with a
  // budget of 40 the monitor picks a coarser edge (still >= the largest step).
  const std::string row = SphereRow();
  const Scene tight = MustParse(ArmScene(0.002, 1, row, R"(, "node_budget": 40)"));
  const Scene loose = MustParse(ArmScene(0.002, 1, row));
  auto a = Monitor::Create(tight);
  REQUIRE(a.ok());
  CHECK(a.value().Budget().min_edge_m > a.value().Budget().speed_min_edge_m);
  CHECK(a.value().index().NodePoolSize() <= 40);
  MonitorOptions naive;
  naive.strategy = Strategy::kNaive;
  auto b = Monitor::Create(loose, naive);
  REQUIRE(b.ok());
  std::vector<double> q(3, 0.0);
  long pairs = 0;
  for (int k = 0; k < 600; ++k) {
    q[0] = 3.0 * std::sin(0.002 * k * 0.3);
    q[1] = 0.8 * std::sin(0.002 * k * 0.5);
    const auto pa = Imminent(a.value().Step(q, {}, 0.002 * k));
    const auto pb = Imminent(b.value().Step(q, {}, 0.002 * k));
    REQUIRE(pa == pb);
    pairs += static_cast<long>(pa.size());
  }
  CHECK(pairs > 0);
}

TEST_CASE("X7: a hand-set minimum edge is never coarsened, and a chosen one grows until the tree fits", "[hostile][budget]") {
  // Found by MC/DC: no test gave a tight node budget together with a
  // minimum edge fixed by hand.
  const std::string row = SphereRow();
  MonitorOptions naive;
  naive.strategy = Strategy::kNaive;
  auto reference = Monitor::Create(MustParse(ArmScene(0.002, 1, row)), naive);
  REQUIRE(reference.ok());
  // Fixed by hand: kept as set, the structure saturated at it (complete, slower).
  auto fixed = Monitor::Create(MustParse(ArmScene(0.002, 1, row, R"(, "node_budget": 40, "min_edge_m": 0.00390625)")));
  REQUIRE(fixed.ok());
  CHECK(fixed.value().Budget().min_edge_m == 0.00390625);
  CHECK(fixed.value().index().NodePoolSize() <= 40);
  CHECK(fixed.value().index().BudgetReached());
  // Nine slots hold the root and one split: the edge grows (by powers of
  // two, never past the root) until the tree fits.
  auto half = Monitor::Create(MustParse(ArmScene(0.002, 1, row, R"(, "node_budget": 9)")));
  REQUIRE(half.ok());
  CHECK(half.value().Budget().min_edge_m > 64 * half.value().Budget().speed_min_edge_m);
  CHECK(half.value().Budget().min_edge_m <= 8.0);
  CHECK(half.value().index().NodePoolSize() <= 9);
  // Both report naive's pairs.
  std::vector<double> q(3, 0.0);
  long pairs = 0;
  for (int k = 0; k < 300; ++k) {
    q[0] = 3.0 * std::sin(0.002 * k * 0.3);
    q[1] = 0.8 * std::sin(0.002 * k * 0.5);
    const auto want = Imminent(reference.value().Step(q, {}, 0.002 * k));
    for (Monitor* m : {&fixed.value(), &half.value()}) REQUIRE(Imminent(m->Step(q, {}, 0.002 * k)) == want);
    pairs += static_cast<long>(want.size());
  }
  CHECK(pairs > 0);
}

TEST_CASE("X7: a scene that cannot be monitored within its budget is refused with a located message", "[hostile][budget]") {
  const Scene s = MustParse(ArmScene(0.01, 10, OverlappingSpheres(6, 1.5, 0.5, 0.05), R"(, "entry_budget": 4)"));
  auto m = Monitor::Create(s);
  REQUIRE_FALSE(m.ok());
  CHECK_THAT(m.error().message, Catch::Contains("cannot be monitored by the octree index within its resource budget"));
  CHECK_THAT(m.error().message, Catch::Contains("octree.entry_budget 4"));
  CHECK_THAT(ParseError(ArmScene(0.01, 10, "", R"(, "node_budget": 1e300)")),
             Catch::Contains("octree.node_budget (line 2): 1e+300 is outside"));
  CHECK_THAT(ParseError(ArmScene(0.01, 10, "", R"(, "node_budget": 100.5)")),
             Catch::Contains("octree.node_budget (line 2): 100.5 is not a whole number"));
  CHECK_THAT(ParseError(ArmScene(0.01, 1, "").replace(ArmScene(0.01, 1, "").find("\"split_threshold\": 1"), 20,
                                                      "\"split_threshold\": 1e300")),
             Catch::Contains("octree.split_threshold (line 2): 1e+300 is outside [1, 10000]"));
}

TEST_CASE("names: control characters are refused, quotes and UTF-8 are written as valid JSON", "[hostile][output]") {
  const std::string base = ArmScene(0.01, 10, R"({"name": "NAME", "pose": {"xyz_m": [0.7, 0, 0.3]}, "shape": {"type": "sphere", "center_m": [0, 0, 0], "radius_m": 0.1}})");
  const auto with = [&](const std::string& name) {
    std::string s = base;
    s.replace(s.find("NAME"), 4, name);
    return s;
  };
  CHECK_THAT(ParseError(with(R"(a\u0000b)")), Catch::Contains("objects[0].name (line 15)") &&
                                                 Catch::Contains("may not hold control characters"));
  CHECK_THAT(ParseError(with(R"(two\nlines)")), Catch::Contains("may not hold control characters"));
  CHECK_THAT(ParseError(with("a,b")), Catch::Contains("may not contain ','"));
  CHECK_THAT(ParseError(with(R"(\ud800)")), Catch::Contains("unpaired UTF-16 surrogate"));
  CHECK_THAT(ParseError(with("\xC3\x28")), Catch::Contains("invalid UTF-8"));
  // Quotes, backslashes and non-ASCII text are names like any other.
  const std::string hostile = R"(the \"big\" table \\ \u00e9\ud83d\ude00)";
  auto m = Monitor::Create(MustParse(with(hostile)));
  REQUIRE(m.ok());
  const std::vector<double> q(3, 0.0);
  const CycleReport r = m.value().Step(q);
  REQUIRE(r.Any(MonitorEventKind::kImminentCollision));
  for (const MonitorEvent& e : r.events) {
    const std::string line = FormatEventJson(m.value(), r.cycle, e);
    const auto j = nlohmann::json::parse(line);  // throws (and fails the test) on invalid JSON
    if (e.kind == MonitorEventKind::kImminentCollision) {
      CHECK(j.at("b").get<std::string>() == "the \"big\" table \\ \xC3\xA9\xF0\x9F\x98\x80");
      CHECK(j.contains("gap_m"));
      CHECK(j.contains("required_separation_m"));
    }
    CHECK(FormatEventText(m.value(), r.cycle, e).find('\n') == std::string::npos);
  }
}

TEST_CASE("JsonQuote and EscapeLine agree with a real JSON parser on every byte", "[hostile][output]") {
  std::string all;
  for (int c = 1; c < 128; ++c) all += static_cast<char>(c);
  all += "\xC3\xA9";  // UTF-8 passes through
  const auto parsed = nlohmann::json::parse(JsonQuote(all));
  CHECK(parsed.get<std::string>() == all);
  CHECK(nlohmann::json::parse(JsonQuote(std::string(1, '\0'))).get<std::string>() == std::string(1, '\0'));
  const std::string line = EscapeLine("a\nb\rc\td\x01" "e\\f");
  CHECK(line == "a\\nb\\rc\\td\\x01e\\\\f");
  for (const char c : line) CHECK(static_cast<unsigned char>(c) >= 0x20);
}

TEST_CASE("event text names the gap and the required separation, with units", "[hostile][output]") {
  const Scene s = MustParse(ArmScene(0.01, 10, R"({"name": "post", "pose": {"xyz_m": [0.7, 0, 0.3]}, "shape": {"type": "sphere", "center_m": [0, 0, 0], "radius_m": 0.1}})"));
  auto m = Monitor::Create(s).value();
  std::vector<double> q(3, 0.0);
  CycleReport r = m.Step(q);
  REQUIRE(r.events.size() >= 1);
  const std::string text = FormatEventText(m, r.cycle, r.events[0]);
  CHECK_THAT(text, Catch::Contains("gap ") && Catch::Contains(" m, required separation ") && Catch::EndsWith(" m"));
  CHECK_THAT(text, !Catch::Contains("clearance"));
  q[0] = 2.0;  // a jump: far beyond the speed bound in one cycle
  r = m.Step(q);
  bool speed = false;
  for (const auto& e : r.events)
    if (e.kind == MonitorEventKind::kSpeedBound) {
      speed = true;
      CHECK_THAT(FormatEventText(m, r.cycle, e), Catch::Contains(" m/s > bound ") && Catch::EndsWith(" m/s"));
    }
  CHECK(speed);
}

TEST_CASE("an error about a derived value names the fields the user set, with their lines", "[hostile][errors]") {
  // The origin is no multiple of the minimum edge derived from the cycle.
  std::string text = ArmScene(0.01, 10, "");
  text.replace(text.find("[-4, -4, -4]"), 12, "[-4.01, -4, -4]");
  const Scene s = MustParse(text);
  auto m = Monitor::Create(s);
  REQUIRE_FALSE(m.ok());
  CHECK_THAT(m.error().message, Catch::Contains("workspace.origin_m (line 1)") &&
                                    Catch::Contains("timing.cycle_s (line 3)") &&
                                    Catch::Contains("is not a multiple of the minimum node edge"));
}

// A scene built in code has no file lines (LineOf gives 0): the message
// names the fields bare (found by the full mutation run: `line > 0` made
// `>= 0` went unseen, which wrote "(line 0)").
TEST_CASE("an error about a derived value of a scene built in code names the fields without lines", "[hostile][errors]") {
  std::string text = ArmScene(0.01, 10, "");
  text.replace(text.find("[-4, -4, -4]"), 12, "[-4.01, -4, -4]");
  Scene s = MustParse(text);
  s.lines.clear();
  auto m = Monitor::Create(s);
  REQUIRE_FALSE(m.ok());
  CHECK_THAT(m.error().message, Catch::Contains("workspace.origin_m: [-4.01, -4, -4] m") &&
                                    Catch::Contains("derived from timing.cycle_s and the speed bound") &&
                                    !Catch::Contains("(line"));
}

TEST_CASE("two robots with one name are refused", "[hostile][errors]") {
  std::string text = ArmScene(0.01, 10, "");
  const std::size_t at = text.find("\"robots\": [") + 11;
  const std::size_t end = text.find("],\n  \"objects\"");
  const std::string robot = text.substr(at, end - at);
  text.insert(end, ", " + robot);
  CHECK_THAT(ParseError(text), Catch::Contains("robots[1].name") && Catch::Contains("duplicate robot name \"arm\""));
}

TEST_CASE("JSON: 400 000 keys are checked for duplicates in one pass", "[hostile][json]") {
  // The old check compared each key with every earlier one (100 000 keys:
  // 25 s). ctest gives this test 120 s: the quadratic check would need ~400 s.
  std::string text = "{";
  for (int i = 0; i < 400000; ++i) text += "\"k" + std::to_string(i) + "\": " + std::to_string(i) + ", ";
  text += "\"k123\": 0}";
  const auto v = json::Parse(text);
  REQUIRE_FALSE(v.ok());
  CHECK_THAT(v.error().message, Catch::Contains("duplicate key \"k123\""));
}

TEST_CASE("JSON and CSV: a byte-order mark is accepted, whitespace-only lines are blank", "[hostile][json]") {
  const Scene s = MustParse("\xEF\xBB\xBF" + ArmScene(0.01, 10, ""));
  auto m = Monitor::Create(s).value();
  const std::string csv = "\xEF\xBB\xBFtime_s,arm/j1,arm/j2,arm/j3\n0,0,0,0\n   \n\t\r\n0.01,0,0,0\n";
  auto t = ParseTrace(csv, "bom.csv", m.JointNames(), m.MovableObjects());
  INFO((t.ok() ? std::string() : t.error().message));
  REQUIRE(t.ok());
  CHECK(t.value().rows() == 2);
  CHECK(t.value().line[1] == 5);
}

TEST_CASE("the trace reader keeps one row in memory: a long line is refused, rows reuse their buffers", "[hostile][stream]") {
  const Scene s = MustParse(ArmScene(0.01, 10, ""));
  auto m = Monitor::Create(s).value();
  std::string csv = "time_s,arm/j1,arm/j2,arm/j3\n0," + std::string(kMaxCsvLineBytes + 10, '0') + ",0,0\n";
  auto r = TraceReader::FromText(csv, "long.csv", m.JointNames(), m.MovableObjects());
  REQUIRE(r.ok());
  TraceRow row;
  auto next = r.value().Next(&row);
  REQUIRE_FALSE(next.ok());
  CHECK_THAT(next.error().message, Catch::Contains("long.csv:2: the line is longer than 1048576 bytes"));
  // Row buffers are sized once and reused.
  std::string many = "time_s,arm/j1,arm/j2,arm/j3\n";
  for (int i = 0; i < 1000; ++i) many += std::to_string(0.01 * i) + ",0.1,0.2,0.3\n";
  auto r2 = TraceReader::FromText(many, "many.csv", m.JointNames(), m.MovableObjects());
  REQUIRE(r2.ok());
  REQUIRE(r2.value().Next(&row).value());
  const double* data = row.joints.data();
  while (r2.value().Next(&row).value()) REQUIRE(row.joints.data() == data);
  CHECK(r2.value().rows() == 1000);
}

TEST_CASE("CSV fields: spaces and tabs around a field and CRs after it are trimmed, in any mix", "[hostile][trace]") {
  std::vector<std::string_view> f;
  SplitCsv(" a\t,\tb \t\r, c\r\t ,d\t,e\r,\t f\r", &f);
  REQUIRE(f.size() == 6);
  CHECK(f[0] == "a");
  CHECK(f[1] == "b");
  CHECK(f[2] == "c");
  CHECK(f[3] == "d");
  CHECK(f[4] == "e");
  CHECK(f[5] == "f");
  SplitCsv("\t\r ,,x", &f);
  REQUIRE(f.size() == 3);
  CHECK(f[0].empty());
  CHECK(f[1].empty());
  CHECK(f[2] == "x");
  // A CR is a line end's: one before a field is kept, and the field's
  // number is then refused.
  SplitCsv("\r1", &f);
  REQUIRE(f.size() == 1);
  CHECK(f[0] == "\r1");
  // Through the trace reader: each value with a trailing tab or CR, and CRLF
  // line ends, reads as the number it is.
  const Scene s = MustParse(ArmScene(0.01, 10, ""));
  auto m = Monitor::Create(s).value();
  const std::string csv = "time_s,arm/j1,arm/j2,arm/j3\r\n0\t,0.1\r,0.2\t\r,0.3\r\n0.01\r\t,0.4\t,0.5\r,0.6\t\r\n";
  auto r = TraceReader::FromText(csv, "tabs.csv", m.JointNames(), m.MovableObjects());
  REQUIRE(r.ok());
  TraceRow row;
  const double want[2][3] = {{0.1, 0.2, 0.3}, {0.4, 0.5, 0.6}};
  for (const auto& w : want) {
    const auto next = r.value().Next(&row);
    INFO((next.ok() ? std::string("a row") : next.error().message));
    REQUIRE(next.ok());
    REQUIRE(next.value());
    REQUIRE(row.joints.size() == 3);
    CHECK(row.joints[0] == w[0]);
    CHECK(row.joints[1] == w[1]);
    CHECK(row.joints[2] == w[2]);
  }
  CHECK_FALSE(r.value().Next(&row).value());
}

TEST_CASE("limits: document size, JSON values and primitives per scene are refused past the limit", "[hostile][limits]") {
  // More values than a document may hold: refused while parsing, not after.
  std::string many = "[";
  for (std::size_t i = 0; i <= json::kMaxValues; ++i) many += "0,";
  many += "0]";
  const auto v = json::Parse(many);
  REQUIRE_FALSE(v.ok());
  CHECK_THAT(v.error().message, Catch::Contains("more than 1000000 values in one document"));
  // A file past the size limit is refused without being held.
  const std::string path = std::string(OCTOGUARD_BINARY_DIR) + "/huge-scene.json";
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    REQUIRE(f);
    const std::string block(1 << 20, ' ');
    for (std::size_t k = 0; k <= kMaxDocumentBytes >> 20; ++k) std::fwrite(block.data(), 1, block.size(), f);
    std::fclose(f);
  }
  const auto big = LoadScene(path);
  std::remove(path.c_str());
  REQUIRE_FALSE(big.ok());
  CHECK_THAT(big.error().message, Catch::Contains("the file is larger than 16 MiB"));
  // More primitives than a scene may hold.
  std::string objects;
  for (std::size_t i = 0; i <= kMaxScenePrimitives; ++i)
    objects += (i ? ",{\"name\":\"o" : "{\"name\":\"o") + std::to_string(i) +
               R"(","shape":{"type":"sphere","center_m":[0,0,0]}})";
  const Scene s = MustParse(R"({"workspace":{"origin_m":[-4,-4,-4],"edge_m":8},"timing":{"cycle_s":0.01},"objects":[)" +
                            objects + "]}");
  auto m = Monitor::Create(s);
  REQUIRE_FALSE(m.ok());
  CHECK_THAT(m.error().message, Catch::Contains("more than the 65536 a scene may hold"));
}

TEST_CASE("pictures: markup is escaped and control characters XML forbids become '?' and a pair naming no shape is not drawn",
          "[hostile][picture]") {
  // Found by MC/DC (picture.cpp: the control-character test and the pair
  // guards were never decided both ways): a picture is built in code here,
  // as a caller of RenderSvg may, with text the scene reader would refuse.
  CHECK(XmlEscape("a&b<c>d\"e'f") == "a&amp;b&lt;c&gt;d&quot;e&apos;f");
  CHECK(XmlEscape(std::string("x\x01y\tz\nw\x1f") + "\x7f") == "x?y\tz\nw?\x7f");  // tab and newline are allowed
  Picture pic;
  pic.title = "t\x02itle";
  pic.shapes.push_back({"one", Primitive::Sphere(Vec3(0, 0, 0), 0.1).value(), PictureShape::Role::kMoving, 0.0});
  pic.shapes.push_back({"two", Primitive::Sphere(Vec3(1, 0, 0), 0.1).value(), PictureShape::Role::kStatic, 0.0});
  pic.pairs.push_back({0, 1, 0.8, 0.0, ""});
  pic.pairs.push_back({-1, 1, 0.5, 0.0, "left out"});
  pic.pairs.push_back({0, -1, 0.5, 0.0, "left out"});
  const std::string svg = RenderSvg(pic);
  CHECK(svg.find("t?itle") != std::string::npos);
  CHECK(svg.find("one &#8596; two") != std::string::npos);
  CHECK(svg.find("left out") == std::string::npos);
  const auto pair_groups = [](const std::string& text) {
    std::size_t n = 0;
    for (std::size_t at = text.find("<g class=\"pair\">"); at != std::string::npos; at = text.find("<g class=\"pair\">", at + 1)) ++n;
    return n;
  };
  Picture only_good = pic;
  only_good.pairs.resize(1);
  CHECK(pair_groups(svg) > 0);
  CHECK(pair_groups(svg) == pair_groups(RenderSvg(only_good)));  // one per view, the bad pairs in none
  // A pair given second-first (b = 0, as `render --pair` may name it) is
  // drawn the same. Found by mutation analysis (picture.cpp: the guard's
  // `pp.b < 0` made `pp.b <= 0` survived).
  Picture reversed = only_good;
  reversed.pairs[0] = {1, 0, 0.8, 0.0, ""};
  CHECK(pair_groups(RenderSvg(reversed)) == pair_groups(RenderSvg(only_good)));
  // A monitor's picture shows the pair asked for only when both are named.
  const Scene scene = MustParse(ArmScene(
      0.002, 2, R"({"name": "box", "pose": {"xyz_m": [1, 0, 0.3]}, "shape": {"type": "box", "half_extents_m": [0.1, 0.1, 0.1]}})"));
  Monitor m = Monitor::Create(scene).value();
  (void)m.Step(std::vector<double>{0.0, 0.0, 0.0});
  CHECK(PictureOfMonitor(m, scene, nullptr, true, 0, 3).pairs.size() == 1);
  CHECK(PictureOfMonitor(m, scene, nullptr, true, 0, -1).pairs.empty());
  CHECK(PictureOfMonitor(m, scene, nullptr, true, -1, 3).pairs.empty());
  // pair_b left out is -1, as documented: no pair is asked for (listed among
  // the mutants the full run of the file formats had still to judge).
  CHECK(PictureOfMonitor(m, scene, nullptr, true, 0).pairs.empty());
  CHECK(PictureOfMonitor(m, scene, nullptr, true).pairs.empty());
  // Named second-first, with shape 0 second: the same pair, smaller index first.
  const Picture back = PictureOfMonitor(m, scene, nullptr, true, 3, 0);
  REQUIRE(back.pairs.size() == 1);
  CHECK((back.pairs[0].a == 0 && back.pairs[0].b == 3));
}

TEST_CASE("JSON: a vector is exactly three numbers: shorter, longer and non-arrays are refused", "[hostile][json]") {
  // Found by mutation analysis (json.cpp: Vector's `||` made `&&` survived:
  // [1, 2] would then be read past its end, [1, 2, 3, 4] accepted).
  const json::Reader reader("v.json");
  for (const char* text : {"[1, 2]", "[1, 2, 3, 4]", "[]", "5", "{\"x\": 1}", "\"xyz\""}) {
    INFO(text);
    auto doc = json::Parse(text);
    REQUIRE(doc);
    auto v = reader.Vector("p", doc.value(), -10, 10, "");
    REQUIRE_FALSE(v);
    CHECK(v.error().message == "v.json: p (line 1): expected an array of 3 numbers");
  }
  auto ok = reader.Vector("p", json::Parse("[1, -2, 3.5]").value(), -10, 10, "");
  REQUIRE(ok);
  CHECK(ok.value() == Vec3(1, -2, 3.5));
}

TEST_CASE("pictures: a box is drawn with its corners where they are", "[hostile][picture]") {
  // No test looked at where a box's outline lies (mutation analysis found
  // the corners' code unobserved). A point placed on the box's corner (0.25, 0.25, 0.25) is
  // drawn at a vertex of the box's outline in the views where that corner
  // is on the outline (the views along the axes).
  Picture pic;
  pic.shapes.push_back({"box", Primitive::Box(Vec3(0, 0, 0), Mat3::Identity(), Vec3::Constant(0.25)).value(),
                        PictureShape::Role::kStatic, 0.0});
  pic.shapes.push_back({"corner", Primitive::Sphere(Vec3(0.25, 0.25, 0.25), 0.0).value(), PictureShape::Role::kStatic, 0.0});
  const std::string svg = RenderSvg(pic);
  const auto after = [&](std::size_t from, const std::string& key) {
    const std::size_t at = svg.find(key, from);
    if (at == std::string::npos) return std::string();
    const std::size_t b = at + key.size();
    return svg.substr(b, svg.find('"', b) - b);
  };
  int panels = 0, at_vertex = 0;
  std::size_t box = svg.find("data-name=\"box\""), corner = svg.find("data-name=\"corner\"");
  while (box != std::string::npos && corner != std::string::npos) {
    ++panels;
    const std::string points = " " + after(box, "points=\"") + " ";
    const std::string centre = after(corner, "cx=\"") + "," + after(corner, "cy=\"");
    if (points.find(" " + centre + " ") != std::string::npos) ++at_vertex;
    box = svg.find("data-name=\"box\"", box + 1);
    corner = svg.find("data-name=\"corner\"", corner + 1);
  }
  INFO(svg);
  CHECK(panels >= 3);
  CHECK(at_vertex >= 3);
}

TEST_CASE("pictures: a box's outline names each corner of its hull once", "[hostile][picture]") {
  // Found by the full mutation run of the file formats: the hull's closing
  // point (Andrew's chain ends where it started) could be written twice
  // unseen. An axis-aligned cube is a square in the three views along the
  // axes and a hexagon in the oblique one.
  Picture pic;
  pic.shapes.push_back({"box", Primitive::Box(Vec3(0, 0, 0), Mat3::Identity(), Vec3::Constant(0.25)).value(),
                        PictureShape::Role::kStatic, 0.0});
  const std::string svg = RenderSvg(pic);
  std::vector<std::size_t> corners;
  for (std::size_t at = svg.find("points=\""); at != std::string::npos; at = svg.find("points=\"", at + 1)) {
    const std::size_t b = at + 8;
    std::istringstream in(svg.substr(b, svg.find('"', b) - b));
    std::vector<std::string> pts;
    for (std::string q; in >> q;) pts.push_back(q);
    INFO(svg.substr(b, svg.find('"', b) - b));
    CHECK(std::set<std::string>(pts.begin(), pts.end()).size() == pts.size());
    corners.push_back(pts.size());
  }
  std::sort(corners.begin(), corners.end());
  CHECK(corners == std::vector<std::size_t>{4, 4, 4, 6});
}

TEST_CASE("pictures: far shapes are drawn first, equal depths keep their order, an empty picture shows the unit cube", "[hostile][picture]") {
  // Found by the full mutation run of the file formats: no test read the
  // painter's order, its stability, or the world drawn when there is nothing.
  const auto sphere = [](const char* name, Vec3 c) {
    return PictureShape{name, Primitive::Sphere(c, 0.1).value(), PictureShape::Role::kStatic, 0.0};
  };
  Picture pic;
  pic.shapes = {sphere("near", Vec3(0, 0, 0.5)), sphere("twin1", Vec3(-0.5, 0, 0)), sphere("twin2", Vec3(0.5, 0, 0)),
                sphere("far", Vec3(0, 0, -0.5))};
  const std::string svg = RenderSvg(pic);
  const std::size_t top = svg.find("clip-path=\"url(#clip-top)\""), front = svg.find("clip-path=\"url(#clip-front)\"");
  REQUIRE(top != std::string::npos);
  REQUIRE(front != std::string::npos);
  const std::string in_top = svg.substr(top, front - top);  // the top view looks down z: far is z = -0.5
  const auto at = [&](const char* name) { return in_top.find(std::string("data-name=\"") + name + "\""); };
  REQUIRE(at("far") != std::string::npos);
  CHECK(at("far") < at("twin1"));
  CHECK(at("twin1") < at("twin2"));  // the same depth: the order they were given in
  CHECK(at("twin2") < at("near"));
  // Depths one bit apart are told apart: the midpoints' z, halved exactly,
  // stay one bit apart (a third of each would round to one number).
  const double z1 = (1.5 + std::ldexp(1.0, -52)) / 2, z2 = (1.5 + std::ldexp(1.0, -51)) / 2;
  REQUIRE(z1 < z2);
  Picture close;
  close.shapes = {sphere("higher", Vec3(0, 0, z2)), sphere("lower", Vec3(0, 0, z1))};
  const std::string close_svg = RenderSvg(close);
  const std::size_t close_top = close_svg.find("clip-path=\"url(#clip-top)\"");
  REQUIRE(close_top != std::string::npos);
  CHECK(close_svg.find("data-name=\"lower\"", close_top) < close_svg.find("data-name=\"higher\"", close_top));
  // Layers before depth: a leaf under a static shape, under a moving one,
  // under the pair shown, each of them nearer than the one above it (found
  // by the mutation run: no test drew a leaf beside another shape, so
  // putting leaves on the static shapes' layer survived).
  Picture layered;
  layered.shapes = {
      {"pair", Primitive::Sphere(Vec3(0, 0, -0.6), 0.1).value(), PictureShape::Role::kHighlight, 0.0},
      {"moving", Primitive::Sphere(Vec3(0, 0, -0.2), 0.1).value(), PictureShape::Role::kMoving, 0.0},
      {"static", Primitive::Sphere(Vec3(0, 0, 0.2), 0.1).value(), PictureShape::Role::kStatic, 0.0},
      {"leaf", Primitive::Box(Vec3(0, 0, 0.6), Mat3::Identity(), Vec3::Constant(0.1), 0.0).value(), PictureShape::Role::kLeaf, 0.0}};
  const std::string layered_svg = RenderSvg(layered);
  const std::size_t layered_top = layered_svg.find("clip-path=\"url(#clip-top)\"");
  REQUIRE(layered_top != std::string::npos);
  const auto drawn = [&](const char* name) { return layered_svg.find(std::string("data-name=\"") + name + "\"", layered_top); };
  REQUIRE(drawn("leaf") != std::string::npos);
  CHECK(drawn("leaf") < drawn("static"));
  CHECK(drawn("static") < drawn("moving"));
  CHECK(drawn("moving") < drawn("pair"));
  // Nothing to draw: the world is the cube from -1 to 1 m, padded, and the
  // scale bar (the nicest length that fits the oblique view's scale) says 1 m.
  const std::string empty = RenderSvg(Picture{});
  CHECK_THAT(empty, Catch::Contains(">1 m (every view)</text>"));
}

TEST_CASE("pictures: the pair of shape 0 is listed, a point is drawn 0.75 px wide, a thin box's outline is opaque", "[hostile][picture]") {
  // Found by the full mutation run of the file formats: no pair in a test
  // named the first shape, no test read a point's drawn radius, and none drew
  // a box whose rounded edge is under half a pixel.
  Picture pic;
  pic.shapes.push_back({"first", Primitive::Sphere(Vec3(0, 0, 0), 0.0).value(), PictureShape::Role::kStatic, 0.0});
  pic.shapes.push_back({"second", Primitive::Sphere(Vec3(0.5, 0, 0), 0.1).value(), PictureShape::Role::kStatic, 0.0});
  pic.pairs.push_back({0, 1, 0.4, 0.1, ""});
  const std::string svg = RenderSvg(pic);
  CHECK_THAT(svg, Catch::Contains("first &#8596; second: gap 0.400000 m"));
  Picture back = pic;  // given second-first, shape 0 second: listed so
  back.pairs[0] = {1, 0, 0.4, 0.1, ""};
  CHECK_THAT(RenderSvg(back), Catch::Contains("second &#8596; first: gap 0.400000 m"));
  CHECK_THAT(svg, Catch::Contains("r=\"0.75\""));  // the point, at its least drawn radius
  // A box whose radius is 0.4 px on the page: under half a pixel, so its outline is drawn opaque.
  const auto box = [](double radius) {
    Picture b;
    b.shapes.push_back({"box", Primitive::Box(Vec3(0, 0, 0), Mat3::Identity(), Vec3::Constant(0.25), radius).value(),
                        PictureShape::Role::kStatic, 0.0});
    return RenderSvg(b);
  };
  const auto width = [](const std::string& svg_text) {  // the first polygon's stroke width: 2 x radius x scale
    const std::size_t at = svg_text.find("stroke-width=\"", svg_text.find("<polygon"));
    return std::stod(svg_text.substr(at + 14));
  };
  const double rho = 0.01, scale = width(box(rho)) / (2 * rho);
  const std::string thin = box(0.4 / scale);
  INFO(thin.substr(thin.find("<polygon"), 300));
  CHECK(width(thin) == Approx(0.8).margin(0.05));  // the box's radius moves the world a little
  CHECK_THAT(thin, Catch::Contains("stroke-opacity=\"0.9\""));
  CHECK_THAT(box(rho), Catch::Contains("stroke-opacity=\"0.55\""));  // 2 x 0.01 m x scale is well over a pixel
}

TEST_CASE("pictures: the scale bar is the longest 1, 2 or 5 x 10^k m that fits 150 px, from 1 mm to 5 km", "[hostile][picture]") {
  // Found by the full mutation run of the file formats: no test read the
  // scale bar's length against the scale it is drawn at.
  const std::vector<double> nice = {0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5,
                                    10, 20, 50, 100, 200, 500, 1000, 2000, 5000};
  int checked = 0;
  // 0.8323 m: 0.5 m would be 150.5 px, just over the limit.
  for (double size : {0.003, 0.02, 0.07, 0.3, 0.8323, 1.0, 3.0, 8.0, 40.0, 200.0, 900.0, 4000.0, 20000.0}) {
    Picture pic;
    pic.shapes.push_back({"box", Primitive::Box(Vec3(0, 0, 0), Mat3::Identity(), Vec3::Constant(size / 2)).value(),
                          PictureShape::Role::kStatic, 0.0});
    const std::string svg = RenderSvg(pic);
    const std::size_t g = svg.find("<g id=\"scale-bar\">");
    REQUIRE(g != std::string::npos);
    const auto number_after = [&](const std::string& key) {
      const std::size_t at = svg.find(key, g);
      return std::stod(svg.substr(at + key.size()));
    };
    const double length_px = number_after("x2=\"") - number_after("x1=\"");
    const std::size_t text = svg.find("text-anchor=\"end\">", g) + 18;
    const double bar_m = std::stod(svg.substr(text));
    INFO("world " << size << " m: bar " << bar_m << " m, " << length_px << " px");
    const auto at = std::find_if(nice.begin(), nice.end(), [&](double v) { return std::abs(v - bar_m) < 1e-9 * v; });
    REQUIRE(at != nice.end());
    const double px_per_m = length_px / bar_m;
    CHECK(length_px <= 150.01);
    if (at + 1 != nice.end()) CHECK(*(at + 1) * px_per_m > 149.99);  // the next nice length would not fit
    ++checked;
  }
  CHECK(checked == 13);
}

TEST_CASE("pictures: a pair's witnesses are its cores' points when the shapes touch or overlap, else its surfaces' points", "[hostile][picture]") {
  // Found by the full mutation run of the file formats: no test read where
  // a pair's dashed line ends. Two spheres on the x axis, in the top view
  // (x right): the line ends at the centres when the spheres overlap or
  // just touch, else on the surfaces, each a radius in from its centre.
  const auto ends = [](double ra, double rb, double gap_x) {
    Picture pic;
    pic.shapes.push_back({"a", Primitive::Sphere(Vec3(0, 0, 0), ra).value(), PictureShape::Role::kStatic, 0.0});
    pic.shapes.push_back({"b", Primitive::Sphere(Vec3(gap_x, 0, 0), rb).value(), PictureShape::Role::kStatic, 0.0});
    pic.pairs.push_back({0, 1, std::max(0.0, gap_x - ra - rb), 0.0, ""});
    const std::string svg = RenderSvg(pic);
    const auto number_after = [&](std::size_t from, const std::string& key) {
      const std::size_t at = svg.find(key, from);
      REQUIRE(at != std::string::npos);
      return std::stod(svg.substr(at + key.size()));
    };
    const std::size_t top = svg.find("clip-path=\"url(#clip-top)\"");
    REQUIRE(top != std::string::npos);
    const std::size_t line = svg.find("<g class=\"pair\"><line", top);
    const double ca = number_after(svg.find("data-name=\"a\"", top), "cx=\""),
                 cb = number_after(svg.find("data-name=\"b\"", top), "cx=\"");
    return std::array<double, 4>{number_after(line, "x1=\""), number_after(line, "x2=\""), ca, cb};
  };
  const auto overlap = ends(0.3, 0.3, 0.5);
  CHECK(overlap[0] == Approx(overlap[2]).margin(0.011));
  CHECK(overlap[1] == Approx(overlap[3]).margin(0.011));
  const auto touch = ends(0.25, 0.25, 0.5);  // 0.25 + 0.25 is 0.5 exactly
  CHECK(touch[0] == Approx(touch[2]).margin(0.011));
  CHECK(touch[1] == Approx(touch[3]).margin(0.011));
  const auto points = ends(0.0, 0.0, 0.0);  // two points at one place: no direction, and no NaN
  CHECK(std::isfinite(points[0]));
  CHECK(points[0] == Approx(points[2]).margin(0.011));
  const auto apart = ends(0.1, 0.2, 1.0);
  const double px_per_m = (apart[3] - apart[2]) / 1.0;
  CHECK(apart[0] == Approx(apart[2] + 0.1 * px_per_m).margin(0.011));
  CHECK(apart[1] == Approx(apart[3] - 0.2 * px_per_m).margin(0.011));
}

TEST_CASE("pictures: a world under 0.1 m is padded by 5 mm, and a huge gap is written in full", "[hostile][picture]") {
  // Found by the full mutation run of the file formats: no test drew a
  // world smaller than 0.1 m, whose pad is 5 % of 0.1 m rather than of the
  // world, and a gap of 1e300 m was cut at 31 characters.
  const auto drawn_radius = [](double r) {  // a sphere of radius r, alone: its drawn radius in px
    Picture pic;
    pic.shapes.push_back({"s", Primitive::Sphere(Vec3(0, 0, 0), r).value(), PictureShape::Role::kStatic, 0.0});
    const std::string svg = RenderSvg(pic);
    const std::size_t at = svg.find(" r=\"", svg.find("data-name=\"s\""));
    REQUIRE(at != std::string::npos);
    return std::stod(svg.substr(at + 4));
  };
  // The sphere's share of the padded world: r / (2r + 2 pad), pad = 0.05 max(0.1, 2r).
  const double small = drawn_radius(0.01), big = drawn_radius(0.1);
  CHECK(small / big == Approx((0.01 / 0.03) / (0.1 / 0.22)).epsilon(2e-3));
  Picture pic;
  pic.shapes.push_back({"a", Primitive::Sphere(Vec3(0, 0, 0), 0.1).value(), PictureShape::Role::kStatic, 0.0});
  pic.shapes.push_back({"b", Primitive::Sphere(Vec3(1, 0, 0), 0.1).value(), PictureShape::Role::kStatic, 0.0});
  pic.pairs.push_back({0, 1, 1e300, 2e300, ""});
  const std::string svg = RenderSvg(pic);
  const std::string key = "a &#8596; b: gap ";
  const std::size_t at = svg.find(key);
  REQUIRE(at != std::string::npos);
  const std::string gap = svg.substr(at + key.size(), svg.find(" m,", at) - at - key.size());
  CHECK(gap.size() == 301 + 7);  // 301 digits, the point and 6 decimals
  CHECK(std::stod(gap) == 1e300);
  char clearance[400];
  std::snprintf(clearance, sizeof clearance, "%.6f", 2e300);
  CHECK_THAT(svg, Catch::Contains(std::string("required clearance ") + clearance + " m"));
}

TEST_CASE("pictures: at exactly 150 px the 1 m scale bar fits, and a rounded edge of exactly half a pixel is not thin", "[hostile][picture]") {
  // Found by the full mutation run of the file formats: both limits are
  // inclusive ("fits 150 px", "under half a pixel"), and no test drew a
  // picture on either. A skeleton segment 2.727272727272727 m long along x: padded
  // by 5 % each side, the top view is 3 m wide, so the scale is exactly
  // 450 px / 3 m = 150 px/m (the bar's drawn length below shows it).
  const double length = 2.727272727272727;
  const auto with_box = [&](double radius) {
    Picture pic;
    pic.skeleton.emplace_back(Vec3(-length / 2, 0, 0), Vec3(length / 2, 0, 0));  // its bounds are its ends, exactly
    if (radius >= 0)
      pic.shapes.push_back({"box", Primitive::Box(Vec3(0, 0, 0), Mat3::Identity(), Vec3::Constant(0.1), radius).value(),
                            PictureShape::Role::kStatic, 0.0});
    return RenderSvg(pic);
  };
  const std::string svg = with_box(-1);
  const std::size_t g = svg.find("<g id=\"scale-bar\">");
  REQUIRE(g != std::string::npos);
  const auto number_after = [&](const std::string& text, std::size_t from, const std::string& key) {
    const std::size_t at = text.find(key, from);
    REQUIRE(at != std::string::npos);
    return std::stod(text.substr(at + key.size()));
  };
  const double bar_px = number_after(svg, g, "x2=\"") - number_after(svg, g, "x1=\"");
  CHECK(bar_px == Approx(150.0).margin(0.011));
  CHECK_THAT(svg.substr(g), Catch::Contains(">1 m (every view)</text>"));
  // A box whose radius is half a pixel at 150 px/m, to the last bit.
  double rho = 0.5 / 150.0;
  while (rho * 150.0 > 0.5) rho = std::nextafter(rho, 0.0);
  while (rho * 150.0 < 0.5) rho = std::nextafter(rho, 1.0);
  REQUIRE(rho * 150.0 == 0.5);
  const std::string half = with_box(rho);
  const std::size_t box = half.find("<polygon", half.find("data-name=\"box\""));
  REQUIRE(box != std::string::npos);
  CHECK(number_after(half, box, "stroke-width=\"") == Approx(1.0).margin(0.011));  // the scale is still 150 px/m
  CHECK(half.substr(box, half.find("/>", box) - box).find("stroke-opacity=\"0.55\"") != std::string::npos);
}

TEST_CASE("replay pages: the recorder keeps the scene's cycle and counts every event of the run", "[hostile][replay]") {
  // Found by the full mutation run of the file formats: every recorded run
  // had the default cycle of 0.01 s, and no test read the page's count of
  // the run's events.
  Monitor m = BoxArmMonitor(0.004);
  ReplayRecorder rec(m, 0.004);
  const MonitorEvent e = ArmBoxPair();
  const std::vector<MonitorEvent> two = {e, e};
  CycleReport r;
  r.cycle = 0;
  r.events = two;
  rec.Record(r);
  r.cycle = 1;
  r.events = {};
  rec.Record(r);
  const ReplayPage page = rec.Finish("t", "s");
  CHECK(page.cycle_s == 0.004);
  CHECK(page.cycles == 2);
  CHECK_THAT(page.subtitle, Catch::Contains("2 of the run's 2 events"));
}

TEST_CASE("replay pages: they can be written only where both three.js files are", "[hostile][replay]") {
  // Found by the full mutation run of the file formats: no test saw a build
  // whose three.js directory lacks a file.
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("octoguard-three-" + std::to_string(std::random_device{}()));
  fs::remove_all(dir);
  fs::create_directories(dir / "examples" / "js" / "controls");
  CHECK_FALSE(ReplayPagesAvailableIn(""));
  CHECK_FALSE(ReplayPagesAvailableIn(dir.string()));
  std::ofstream(dir / "three.min.js") << "// three\n";
  CHECK_FALSE(ReplayPagesAvailableIn(dir.string()));
  std::ofstream(dir / "examples" / "js" / "controls" / "OrbitControls.js") << "// controls\n";
  CHECK(ReplayPagesAvailableIn(dir.string()));
  fs::remove(dir / "three.min.js");
  CHECK_FALSE(ReplayPagesAvailableIn(dir.string()));
  fs::remove_all(dir);
}

TEST_CASE("replay pages: a long quiet run keeps one cycle in the stride, the first and the last", "[hostile][replay]") {
  // Found by the full mutation run of the file formats: no test recorded a
  // quiet run long enough to be thinned, so keeping every quiet cycle
  // between thinnings went unseen.
  Monitor m = BoxArmMonitor(0.01);
  const std::uint64_t n = kReplayFramesWithoutEvents;
  const std::vector<MonitorEvent> one = {ArmBoxPair()};
  // A run of `cycles` cycles recorded, one event in each cycle of `loud`.
  const auto record = [&](std::uint64_t cycles, const std::vector<std::uint64_t>& loud) {
    ReplayRecorder rec(m, 0.01);
    CycleReport r;
    for (std::uint64_t c = 0; c < cycles; ++c) {
      r.cycle = c;
      const bool has = std::find(loud.begin(), loud.end(), c) != loud.end();
      r.events = has ? std::span<const MonitorEvent>(one) : std::span<const MonitorEvent>();
      rec.Record(r);
    }
    return rec.Finish("t", "s");
  };
  // The cycles a page shows, and the ones it should: the multiples of the
  // stride, the cycles with an event, and the last.
  const auto shown = [](const ReplayPage& page) {
    std::vector<std::uint64_t> kept;
    for (const ReplayFrame& f : page.frames) kept.push_back(f.cycle);
    return kept;
  };
  const auto expected = [](std::uint64_t cycles, std::uint64_t stride, const std::vector<std::uint64_t>& loud) {
    std::vector<std::uint64_t> want;
    for (std::uint64_t c = 0; c < cycles; ++c)
      if (c % stride == 0 || std::find(loud.begin(), loud.end(), c) != loud.end() || c == cycles - 1) want.push_back(c);
    return want;
  };
  // Cycle 5 has an event, and so has 3n + 5, after both thinnings, off the stride of 4.
  const std::uint64_t cycles = 3 * n + 7;
  const std::vector<std::uint64_t> loud = {5, 3 * n + 5};
  const ReplayPage page = record(cycles, loud);
  // Doubled twice (more than n quiet frames at stride 1 and at 2): the
  // multiples of 4, the event's cycle, which outlives both thinnings, and the last.
  CHECK(shown(page) == expected(cycles, 4, loud));
  CHECK(page.events.size() == 2);
  CHECK_THAT(page.subtitle, Catch::Contains("one in 4 of the others"));
  // The limit is "more than n quiet frames": a run of n cycles is not thinned, one of n + 1 is.
  for (const std::uint64_t run : {n, n + 1}) {
    const ReplayPage sp = record(run, {});
    INFO(run << " cycles: " << sp.frames.size() << " frames");
    CHECK(sp.frames.size() == (run == n ? n : n / 2 + 1));  // n + 1 cycles: 0, 2, ..., n, and the last
  }
  // The second thinning counts the quiet frames the first one kept (0, 2,
  // ..., n: n / 2 + 1 of them), so it comes at cycle 2n: a run of 2n - 1
  // cycles is still at stride 2, one of 2n + 1 at 4 (found by the mutation
  // run on ae5dfe7: the count restarting at 1 thinned one frame early).
  for (const std::uint64_t run : {2 * n - 1, 2 * n + 1}) {
    const ReplayPage lp = record(run, {});
    INFO(run << " cycles: " << lp.frames.size() << " frames, " << lp.subtitle);
    CHECK_THAT(lp.subtitle, Catch::Contains(run < 2 * n ? "one in 2 of the others" : "one in 4 of the others"));
    CHECK(lp.frames.size() == (run < 2 * n ? n : n / 2 + 1));  // 0, 2, ..., 2n - 2; or 0, 4, ..., 2n
  }
  // An event just after the first thinning (cycle n + 1, off the stride of
  // 2) keeps its frame through the second: the frames and their event flags
  // stay one list (found by the mutation run on ae5dfe7: leaving the flags
  // unshortened after a thinning misread this frame as quiet and dropped it).
  const std::uint64_t run = 2 * n + 40, at = n + 1;
  const ReplayPage ep = record(run, {at});
  CHECK(shown(ep) == expected(run, 4, {at}));
  REQUIRE(ep.events.size() == 1);
  CHECK(ep.events[0].cycle == at);
}

TEST_CASE("replay pages: a page holding exactly kReplayMaxEvents events says it is at the limit", "[hostile][replay]") {
  // Found by the full mutation run of the file formats: no test filled the
  // page's events to the limit.
  Monitor m = BoxArmMonitor(0.01);
  const MonitorEvent e = ArmBoxPair();
  for (const std::size_t count : {kReplayMaxEvents - 1, kReplayMaxEvents, kReplayMaxEvents + 1}) {
    const std::vector<MonitorEvent> events(count, e);
    ReplayRecorder rec(m, 0.01);
    CycleReport r;
    r.events = events;
    rec.Record(r);
    const ReplayPage page = rec.Finish("t", "s");
    INFO(count << " events");
    CHECK(page.events.size() == std::min(count, kReplayMaxEvents));
    CHECK((page.subtitle.find("up to the limit") != std::string::npos) == (count >= kReplayMaxEvents));
  }
}

TEST_CASE("replay pages: a page without a cycle plays at 0.01 s, and a primitive without a shape is a point", "[hostile][replay]") {
  // Found by the full mutation run of the file formats: every page a test
  // wrote had a cycle, and a first frame holding every primitive.
  const auto data = [](double cycle_s, std::size_t shapes, bool frames) {
    ReplayPage page;
    page.names = {"a", "b"};
    page.cycle_s = cycle_s;
    if (frames) {
      ReplayFrame f;
      for (std::size_t i = 0; i < shapes; ++i)
        f.shapes.push_back(Primitive::Box(Vec3(1, 2, 3), Mat3::Identity(), Vec3(0.1, 0.2, 0.3), 0.05).value());
      page.frames.push_back(f);
    }
    return RenderReplayHtml(page);
  };
  CHECK_THAT(data(0.0, 2, true), Catch::Contains("\"cycle_s\":0.01,"));
  CHECK_THAT(data(-1.0, 2, true), Catch::Contains("\"cycle_s\":0.01,"));
  CHECK_THAT(data(0.5, 2, true), Catch::Contains("\"cycle_s\":0.5,"));
  CHECK_THAT(data(2.0, 2, true), Catch::Contains("\"cycle_s\":2,"));
  // No frame: both are points at the origin, and so are the bounds.
  const std::string none = data(0.01, 0, false);
  CHECK_THAT(none, Catch::Contains("\"bounds\":[[0,0,0],[0,0,0]],\"primitives\":[{\"name\":\"a\",\"kind\":\"sphere\",\"radius\":0,"));
  CHECK_THAT(none, Catch::Contains("{\"name\":\"b\",\"kind\":\"sphere\",\"radius\":0,"));
  // A first frame with one shape: the second name has none.
  const std::string one = data(0.01, 1, true);
  CHECK_THAT(one, Catch::Contains("{\"name\":\"a\",\"kind\":\"box\",\"radius\":0.05,\"half\":[0.1,0.2,0.3]"));
  CHECK_THAT(one, Catch::Contains("{\"name\":\"b\",\"kind\":\"sphere\",\"radius\":0,\"half\":[0,0,0]"));
  CHECK_THAT(one, Catch::Contains("\"bounds\":[[0.85,1.75,2.65],[1.15,2.25,3.35]]"));
}

TEST_CASE("replay pages: per-primitive lists shorter than the names are read as static, unextended, absent", "[hostile][replay]") {
  // Found by the full mutation run of the file formats: no page a test wrote
  // had a `moving`, `extension_m` or first frame shorter than its names.
  ReplayPage page;
  page.names = {"a", "b"};
  page.moving = {true};  // b: not listed, so static
  const Primitive box = Primitive::Box(Vec3(1, 2, 3), Mat3::Identity(), Vec3(0.1, 0.2, 0.3), 0.05).value();
  ReplayFrame f1, f2;
  f1.cycle = 0;
  f1.shapes = {box};  // b is in no first frame: a later placement is written, not "as in the first"
  f2.cycle = 1;
  f2.shapes = {box, box};
  page.frames = {f1, f2};
  const std::string html = RenderReplayHtml(page);
  CHECK_THAT(html, Catch::Contains("{\"name\":\"b\",\"kind\":\"sphere\",\"radius\":0,\"half\":[0,0,0],\"moving\":false,\"extension\":0}"));
  CHECK_THAT(html, Catch::Contains("\"moving\":true,\"extension\":0}"));  // a: no extension listed
  CHECK_THAT(html, Catch::Contains("{\"cycle\":0,\"shapes\":[[1,2,3,1,0,0,0],null]"));
  CHECK_THAT(html, Catch::Contains("{\"cycle\":1,\"shapes\":[[1,2,3,1,0,0,0],[1,2,3,1,0,0,0]]"));
  // b listed as static, but absent from the first frame: still placed, not "as in the first frame" (0).
  page.moving = {true, false};
  const std::string listed = RenderReplayHtml(page);
  CHECK_THAT(listed, Catch::Contains("{\"cycle\":1,\"shapes\":[[1,2,3,1,0,0,0],[1,2,3,1,0,0,0]]"));
  // A static that is in the first frame is written as 0 after it; one not
  // listed in `moving` is placed in every frame.
  page.frames[0].shapes = {box, box};
  CHECK_THAT(RenderReplayHtml(page), Catch::Contains("{\"cycle\":1,\"shapes\":[[1,2,3,1,0,0,0],0]"));
  page.moving = {true};
  CHECK_THAT(RenderReplayHtml(page), Catch::Contains("{\"cycle\":1,\"shapes\":[[1,2,3,1,0,0,0],[1,2,3,1,0,0,0]]"));
  // Hidden in the first frame (a case's removed primitive): null there, and placed after it.
  page.moving = {true, false};
  page.frames[0].hidden = {false, true};
  const std::string hidden = RenderReplayHtml(page);
  CHECK_THAT(hidden, Catch::Contains("{\"cycle\":0,\"shapes\":[[1,2,3,1,0,0,0],null]"));
  CHECK_THAT(hidden, Catch::Contains("{\"cycle\":1,\"shapes\":[[1,2,3,1,0,0,0],[1,2,3,1,0,0,0]]"));
}

TEST_CASE("files are read whole, whatever their size against the reader's 64 KiB chunks", "[hostile][json]") {
  // Found by the full mutation run of the file formats: no test read a file
  // whose last chunk is one byte, which a `gcount() > 1` would have dropped.
  namespace fs = std::filesystem;
  const fs::path path = fs::temp_directory_path() / ("octoguard-read-" + std::to_string(std::random_device{}()) + ".txt");
  for (const std::size_t size : {std::size_t{0}, std::size_t{1}, std::size_t{65535}, std::size_t{65536},
                                 std::size_t{65537}, std::size_t{2 * 65536 + 1}}) {
    std::string text(size, 'x');
    for (std::size_t i = 0; i < size; ++i) text[i] = static_cast<char>('a' + i % 26);
    std::ofstream(path, std::ios::binary) << text;
    const auto got = ReadFile(path.string());
    INFO(size << " bytes");
    REQUIRE(got.ok());
    CHECK(got.value() == text);
  }
  fs::remove(path);
}

TEST_CASE("limits: a file of exactly the document limit is read, one byte more is refused, and a box's rpy stays within 2 pi", "[hostile][json]") {
  // Found by the full mutation run of the file formats: no test read a file
  // of exactly kMaxDocumentBytes, nor a box primitive's rpy past -2 pi.
  namespace fs = std::filesystem;
  const fs::path path = fs::temp_directory_path() / ("octoguard-limit-" + std::to_string(std::random_device{}()) + ".txt");
  std::ofstream(path, std::ios::binary) << std::string(kMaxDocumentBytes, ' ');
  const auto exact = ReadFile(path.string());
  REQUIRE(exact.ok());
  CHECK(exact.value().size() == kMaxDocumentBytes);
  std::ofstream(path, std::ios::binary) << std::string(kMaxDocumentBytes + 1, ' ');
  const auto over = ReadFile(path.string());
  REQUIRE_FALSE(over.ok());
  CHECK_THAT(over.error().message, Catch::Contains("the file is larger than 16 MiB"));
  fs::remove(path);
  const auto box = [](const char* rpy) {
    return ArmScene(0.002, 2, std::string(R"({"name": "box", "shape": {"type": "box", "half_extents_m": [0.1, 0.1, 0.1], "rpy_rad": )") +
                                  rpy + "}}");
  };
  for (const char* bad : {"[-6.3, 0, 0]", "[0, 6.3, 0]", "[0, 0, -7]"}) {
    INFO(bad);
    CHECK_THAT(ParseError(box(bad)), Catch::Contains(".rpy_rad"));
  }
  CHECK(ParseError(box("[-6.28, 6.28, 0]")) == "(no error)");
}

TEST_CASE("limits: a bounded scene number is read at its bound and refused just past it", "[hostile][json]") {
  // Found by the full mutation run of the file formats: the bounds of the
  // workspace, the cycle and a radius were tested far past them only.
  const std::string base = ArmScene(
      0.002, 2,
      R"({"name": "ball", "pose": {"xyz_m": [1, 1, 1], "rpy_rad": [0, 0, 0]}, "shape": {"type": "sphere", "center_m": [0, 0, 0], "radius_m": 0.1}},)"
      R"({"name": "slab", "shape": {"type": "box", "center_m": [2, 2, 2], "half_extents_m": [0.1, 0.1, 0.1]}})");
  struct Bound {
    const char* from;
    const char* at;
    const char* past;
    const char* field;
  };
  const Bound bounds[] = {
      {R"("origin_m": [-4, -4, -4])", R"("origin_m": [-1000, -4, 1000])", R"("origin_m": [-4, -4, 1000.5])", "workspace.origin_m"},
      {R"("origin_m": [-4, -4, -4])", R"("origin_m": [-1000, -4, 1000])", R"("origin_m": [-1000.5, -4, -4])", "workspace.origin_m"},
      {R"("edge_m": 8)", R"("edge_m": 1000)", R"("edge_m": 1000.5)", "workspace.edge_m"},
      {R"("cycle_s": 0.002)", R"("cycle_s": 10)", R"("cycle_s": 10.5)", "timing.cycle_s"},
      {R"("radius_m": 0.1)", R"("radius_m": 10)", R"("radius_m": 10.5)", "radius_m"},
      {R"("edge_m": 8)", R"("edge_m": 0.001)", R"("edge_m": 0.0009)", "workspace.edge_m"},
      {R"("xyz_m": [1, 1, 1])", R"("xyz_m": [100, -100, 1])", R"("xyz_m": [100.5, 1, 1])", ".xyz_m"},
      {R"("xyz_m": [1, 1, 1])", R"("xyz_m": [100, -100, 1])", R"("xyz_m": [1, -100.5, 1])", ".xyz_m"},
      {R"("rpy_rad": [0, 0, 0])", R"("rpy_rad": [6.283185307179586, -6.283185307179586, 0])", R"("rpy_rad": [6.3, 0, 0])", ".rpy_rad"},
      {R"("rpy_rad": [0, 0, 0])", R"("rpy_rad": [6.283185307179586, -6.283185307179586, 0])", R"("rpy_rad": [0, -6.3, 0])", ".rpy_rad"},
      {R"("center_m": [0, 0, 0])", R"("center_m": [100, -100, 0])", R"("center_m": [0, 0, -100.5])", ".center_m"},
      {R"("center_m": [2, 2, 2])", R"("center_m": [100, -100, 2])", R"("center_m": [100.5, 2, 2])", ".center_m"},
      {R"("half_extents_m": [0.1, 0.1, 0.1])", R"("half_extents_m": [100, 0, 0.1])", R"("half_extents_m": [100.5, 0.1, 0.1])", ".half_extents_m"},
      {R"("b_m": [0.5, 0, 0])", R"("b_m": [100, -100, 0])", R"("b_m": [100.5, 0, 0])", ".b_m"},
      {R"("a_m": [0, 0, 0], "b_m": [0.4, 0, 0])", R"("a_m": [-100, 100, 0], "b_m": [0.4, 0, 0])", R"("a_m": [-100.5, 0, 0], "b_m": [0.4, 0, 0])", ".a_m"},
      {R"("max_speed_mps": 1.0)", R"("max_speed_mps": 20)", R"("max_speed_mps": 20.5)", "max_speed_mps"},
      {R"("max_speed_mps": 1.0)", R"("max_speed_mps": 0.000001)", R"("max_speed_mps": 0.0000009)", "max_speed_mps"},
      {R"("axis": [0, 0, 1])", R"("axis": [0, 0, 1000])", R"("axis": [0, 0, 1000.5])", ".axis"},
      {R"("axis": [0, 0, 1])", R"("axis": [0, 0, -1000])", R"("axis": [0, 0, -1000.5])", ".axis"},
      // The shortest axis: a norm of exactly 1e-9 is a direction, under it zero
      // (found by the mutation run on ae5dfe7: `<` made `<=` survived).
      {R"("axis": [0, 0, 1])", R"("axis": [0, 0, 1e-9])", R"("axis": [0, 0, 9.9e-10])", "the axis must not be zero"},
      {R"("cycle_s": 0.002)", R"("cycle_s": 0.00001)", R"("cycle_s": 0.000009)", "timing.cycle_s"},
      {R"("latency_s": 0.002)", R"("latency_s": 10)", R"("latency_s": 10.5)", "timing.latency_s"},
      {R"("latency_s": 0.002)", R"("latency_s": 0)", R"("latency_s": -0.5)", "timing.latency_s"},
      {R"("braking_s": 0.02})", R"("braking_s": 10})", R"("braking_s": 10.5})", "timing.braking_s"},
      {R"("braking_s": 0.02})", R"("braking_s": 0.02, "stop_issue_s": 10})", R"("braking_s": 0.02, "stop_issue_s": 10.5})", "timing.stop_issue_s"},
      {R"("braking_s": 0.02})", R"("braking_s": 0.02, "stop_issue_s": 0})", R"("braking_s": 0.02, "stop_issue_s": -0.5})", "timing.stop_issue_s"},
      {R"("braking_s": 0.02})", R"("braking_s": 0.02, "position_uncertainty_m": 1})", R"("braking_s": 0.02, "position_uncertainty_m": 1.5})", "timing.position_uncertainty_m"},
      {R"("braking_s": 0.02})", R"("braking_s": 0.02, "position_uncertainty_m": 0})", R"("braking_s": 0.02, "position_uncertainty_m": -0.5})", "timing.position_uncertainty_m"},
      {R"("braking_s": 0.02})", R"("braking_s": 0.02, "time_tolerance": 10})", R"("braking_s": 0.02, "time_tolerance": 10.5})", "timing.time_tolerance"},
      {R"("braking_s": 0.02})", R"("braking_s": 0.02, "time_tolerance": 0})", R"("braking_s": 0.02, "time_tolerance": -0.5})", "timing.time_tolerance"},
      {R"("braking_s": 0.02})", R"("braking_s": 0.02, "compute_budget_s": 0.002})", R"("braking_s": 0.02, "compute_budget_s": 0.0021})", "timing.compute_budget_s"},
      {R"("braking_s": 0.02})", R"("braking_s": 0.02, "compute_budget_s": 0})", R"("braking_s": 0.02, "compute_budget_s": -0.001})", "timing.compute_budget_s"},
      {R"("split_threshold": 2)", R"("split_threshold": 2, "min_edge_m": 0.000001)", R"("split_threshold": 2, "min_edge_m": 0.0000009)", "octree.min_edge_m"},
      {R"("split_threshold": 2)", R"("split_threshold": 2, "min_edge_m": 1000)", R"("split_threshold": 2, "min_edge_m": 1000.5)", "octree.min_edge_m"},
      {R"("split_threshold": 2)", R"("split_threshold": 2, "node_budget": 1)", R"("split_threshold": 2, "node_budget": 0)", "octree.node_budget"},
      {R"("split_threshold": 2)", R"("split_threshold": 2, "node_budget": 16777216)", R"("split_threshold": 2, "node_budget": 16777217)", "octree.node_budget"},
      {R"("split_threshold": 2)", R"("split_threshold": 2, "entry_budget": 1)", R"("split_threshold": 2, "entry_budget": 0)", "octree.entry_budget"},
      {R"("split_threshold": 2)", R"("split_threshold": 2, "entry_budget": 67108864)", R"("split_threshold": 2, "entry_budget": 67108865)", "octree.entry_budget"},
      {R"("objects": [)", R"("buffer_m": 10, "objects": [)", R"("buffer_m": 10.5, "objects": [)", "buffer_m"},
      {R"("objects": [)", R"("buffer_m": 0, "objects": [)", R"("buffer_m": -0.5, "objects": [)", "buffer_m"},
      {R"("lower": -3)", R"("lower": -12.566370614359172)", R"("lower": -12.6)", ".lower"},
      // A range of one position (lower == upper) is a range; lower above upper is not.
      {R"("lower": -3)", R"("lower": 3)", R"("lower": 3.5)", "is below lower limit"},
      {R"("upper": 3)", R"("upper": 12.566370614359172)", R"("upper": 12.6)", ".upper"},
      {R"("velocity": 1})", R"("velocity": 1000000000})", R"("velocity": 1500000000})", ".velocity"},
      {R"("velocity": 1})", R"("velocity": 0.000000001})", R"("velocity": 0.0000000009})", ".velocity"},
      {R"({"name": "ball", )", R"({"name": "ball", "movable": true, "max_speed_mps": 20, )", R"({"name": "ball", "movable": true, "max_speed_mps": 20.5, )", ".max_speed_mps"},
      {R"({"name": "ball", )", R"({"name": "ball", "movable": true, "max_speed_mps": 0, )", R"({"name": "ball", "movable": true, "max_speed_mps": -0.5, )", ".max_speed_mps"},
  };
  for (const Bound& b : bounds) {
    const std::size_t at = base.find(b.from);
    REQUIRE(at != std::string::npos);
    const auto with = [&](const char* text) { return std::string(base).replace(at, std::strlen(b.from), text); };
    INFO(b.at << " / " << b.past);
    CHECK(ParseError(with(b.at)) == "(no error)");
    CHECK_THAT(ParseError(with(b.past)), Catch::Contains(b.field));
  }
}

TEST_CASE("scene files: each field a message may cite keeps its line, and the octree's fields their values", "[hostile][json]") {
  // Found by the full mutation run of the file formats: no test read the
  // lines the reader records (Scene::lines, for messages about values
  // derived from a field), nor a split threshold other than the test scenes' own.
  const std::string text = R"({
  "workspace": {
    "origin_m": [-4, -4, -4],
    "edge_m": 8},
  "octree": {
    "split_threshold": 7,
    "min_edge_m": 0.05,
    "node_budget": 5000,
    "entry_budget": 90000},
  "timing": {
    "cycle_s": 0.004,
    "compute_budget_s": 0.003},
  "objects": [{"name": "ball", "shape": {"type": "sphere", "center_m": [0, 0, 0], "radius_m": 0.1}}]})";
  const Scene scene = MustParse(text);
  const auto line_of = [&](const std::string& key) {
    const std::size_t at = text.find("\"" + key + "\"");
    REQUIRE(at != std::string::npos);
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  };
  for (const auto& [path, key] : std::vector<std::pair<std::string, std::string>>{
           {"workspace.origin_m", "origin_m"}, {"workspace.edge_m", "edge_m"}, {"octree.split_threshold", "split_threshold"},
           {"octree.min_edge_m", "min_edge_m"}, {"octree.node_budget", "node_budget"}, {"octree.entry_budget", "entry_budget"},
           {"timing.cycle_s", "cycle_s"}, {"timing.compute_budget_s", "compute_budget_s"}}) {
    INFO(path);
    CHECK(scene.LineOf(path) == line_of(key));
  }
  CHECK(scene.LineOf("buffer_m") == 0);  // not set: no line
  CHECK_FALSE(scene.buffer_m.has_value());
  // A buffer fixed by hand is the scene's (found by the mutation run on
  // ae5dfe7: no test read the value of a top-level buffer_m).
  const Scene fixed = MustParse(std::string(text).insert(1, "\"buffer_m\": 0.05,"));
  REQUIRE(fixed.buffer_m.has_value());
  CHECK(*fixed.buffer_m == 0.05);
  CHECK(scene.split_threshold == 7);
  CHECK(scene.min_edge_m == 0.05);
  CHECK(scene.node_budget == 5000);
  CHECK(scene.entry_budget == 90000);
}

TEST_CASE("report text: a comment-safe text breaks every star-slash and keeps the rest", "[hostile][output]") {
  // Found by the full mutation run of the file formats: the replay page's
  // licence note has no "*/" on Debian, so no test broke one.
  CHECK(CommentSafe("") == "");
  CHECK(CommentSafe("no comment end") == "no comment end");
  CHECK(CommentSafe("a */ b") == "a * / b");
  CHECK(CommentSafe("*/*/") == "* /* /");
  CHECK(CommentSafe("**//") == "** //");
  CHECK(CommentSafe("x*/") == "x* /");
}

TEST_CASE("replay pages: three.js's licence is carried in one comment, whatever its text holds", "[hostile][replay]") {
  // Found by the mutation run on ae5dfe7: the installed licence holds no
  // "*/", so dropping the page's CommentSafe went unseen; the comment's text
  // is now made by one function a test can give any text.
  CHECK(ThreeLicenceComment("") == "three.js: MIT licence, https://github.com/mrdoob/three.js/blob/dev/LICENSE");
  CHECK(ThreeLicenceComment("Copyright 2010 */ mrdoob") == "Copyright 2010 * / mrdoob");
  CHECK(ThreeLicenceComment("plain") == "plain");
  // The page's comment is the installed file's, closed where the page closes it.
  std::ifstream in("/usr/share/doc/libjs-three/copyright");
  std::stringstream text;
  if (in) text << in.rdbuf();
  const std::string html = RenderReplayHtml(ReplayPage{});
  const std::string open = "inlined with its licence:\n";
  const std::size_t at = html.find(open);
  REQUIRE(at != std::string::npos);
  const std::size_t end = html.find("*/", at);
  REQUIRE(end != std::string::npos);
  CHECK(html.substr(at + open.size(), end - at - open.size()) == ThreeLicenceComment(text.str()) + "\n");
}

TEST_CASE("replay pages: a number is written in full however large, trailing zeros dropped", "[hostile][replay]") {
  // Found by the full mutation run of the file formats: a 32-byte buffer cut
  // a number of more than 31 characters short: 1e35 m was written as about 1e30 m.
  ReplayPage page;
  ReplayEvent e;
  e.kind = "imminent-collision";
  e.gap_m = 1e35;
  e.required_m = -0.25;
  page.events.push_back(e);
  const std::string html = RenderReplayHtml(page);
  char big[400];
  std::snprintf(big, sizeof big, "%.0f", 1e35);
  CHECK(std::string(big).size() == 35);  // the double nearest 1e35 is 99999999999999996863366107917975552
  CHECK_THAT(html, Catch::Contains(std::string("\"gap\":") + big + ",\"required\":-0.25,"));
}

TEST_CASE("replay pages: the stride keeps at most kReplayFramesWithoutEvents frames, the fewest cycles skipped", "[hostile][replay]") {
  // Found by the full mutation run of the file formats: no test read the
  // stride of a run longer than the frame limit.
  const std::uint64_t n = kReplayFramesWithoutEvents;
  CHECK(ReplayStride(0) == 1);
  CHECK(ReplayStride(1) == 1);
  CHECK(ReplayStride(n) == 1);
  CHECK(ReplayStride(n + 1) == 2);
  CHECK(ReplayStride(2 * n) == 2);
  CHECK(ReplayStride(2 * n + 1) == 3);
  CHECK(ReplayStride(10 * n) == 10);
  for (std::uint64_t cycles : std::vector<std::uint64_t>{n - 1, n + 7, 3 * n + 1, 123456}) {
    INFO(cycles);
    const std::uint64_t k = ReplayStride(cycles);
    CHECK((cycles + k - 1) / k <= n);                      // at most n frames kept
    CHECK((k == 1 || (cycles + k - 2) / (k - 1) > n));     // a smaller stride would keep more
  }
}

TEST_CASE("report text: lines are escaped and a value without a unit has no trailing space", "[hostile][output]") {
  // Found by MC/DC (report.cpp: DEL and a unit absent or empty were never
  // decided on their own).
  CHECK(EscapeLine("a\\b\nc\rd\te\x01" "f\x7f" "g") == "a\\\\b\\nc\\rd\\te\\x01f\\x7fg");
  Monitor m = Monitor::Create(MustParse(ArmScene(0.002, 2, ""))).value();
  const std::vector<double> two = {0.0, 0.0};  // the arm has three joints
  const CycleReport r = m.Step(two);
  REQUIRE(r.events.size() == 1);
  MonitorEvent e = r.events[0];
  REQUIRE(e.kind == MonitorEventKind::kInputFault);
  REQUIRE(std::string(e.unit).empty());
  const std::string text = FormatEventText(m, r.cycle, e);
  CHECK_THAT(text, Catch::EndsWith("wrong number of joint positions (2)"));
  e.unit = nullptr;  // built in code: no unit at all
  CHECK(FormatEventText(m, r.cycle, e) == text);
  e.unit = "rad";
  CHECK_THAT(FormatEventText(m, r.cycle, e), Catch::EndsWith("wrong number of joint positions (2 rad)"));
}

TEST_CASE("report text: an event's subject is its joint, else its primitive (the first one too), else a dash",
          "[hostile][output]") {
  // Found by mutation analysis (report.cpp: the primitive test `e.a >= 0`
  // made `e.a > 0` survived: an event on primitive 0 would have read "-").
  Monitor m = Monitor::Create(MustParse(ArmScene(0.002, 2, ""))).value();
  MonitorEvent e;
  e.kind = MonitorEventKind::kOutsideWorkspace;
  e.detail = "outside the workspace";
  e.a = 0;
  CHECK(FormatEventText(m, 7, e) == "cycle 7  outside-workspace  " + EscapeLine(m.PrimitiveName(0)) + "  outside the workspace");
  e.a = 1;
  CHECK_THAT(FormatEventText(m, 7, e), Catch::Contains("  " + m.PrimitiveName(1) + "  "));
  e.a = -1;
  CHECK(FormatEventText(m, 7, e) == "cycle 7  outside-workspace  -  outside the workspace");
  e.joint = 0;
  CHECK(FormatEventText(m, 7, e) == "cycle 7  outside-workspace  " + m.JointNames().at(0) + "  outside the workspace");
}

TEST_CASE("replay pages: a run with an event in every cycle is cut at the frame limit, and its page says so",
          "[hostile][output]") {
  // Found by mutation analysis (replay_page.cpp: dropping `cut_ = cut_ ||
  // event` survived: the page's subtitle would not have said that event
  // cycles were left out past the frame limit).
  // The arm's first link goes through a static sphere: an imminent pair
  // every cycle.
  const Scene through_post = MustParse(ArmScene(
      0.002, 2,
      R"({"name": "post", "pose": {"xyz_m": [0.25, 0, 0.3]}, "shape": {"type": "sphere", "center_m": [0, 0, 0], "radius_m": 0.05}})"));
  Monitor m = Monitor::Create(through_post).value();
  ReplayRecorder rec(m, 0.002);
  const std::vector<double> home = {0.0, 0.0, 0.0};
  const std::size_t cycles = kReplayMaxFrames + 50;
  for (std::size_t c = 0; c < cycles; ++c) {
    const CycleReport r = m.Step(home);
    REQUIRE(r.Any(MonitorEventKind::kImminentCollision));
    rec.Record(r);
  }
  const ReplayPage page = rec.Finish("t", "s");
  CHECK(page.frames.size() <= kReplayMaxFrames + 1);  // the last cycle is always shown
  CHECK(page.frames.back().cycle == cycles - 1);
  CHECK_THAT(page.subtitle, Catch::Contains("every cycle with an event, up to the frame limit"));
  // The events kept are those of the cycles shown, no others.
  std::set<std::uint64_t> shown;
  for (const ReplayFrame& f : page.frames) shown.insert(f.cycle);
  REQUIRE_FALSE(page.events.empty());
  for (const ReplayEvent& e : page.events) CHECK(shown.count(e.cycle) == 1);
  // Under the limit the page does not say it.
  Monitor m2 = Monitor::Create(through_post).value();
  ReplayRecorder rec2(m2, 0.002);
  for (int c = 0; c < 100; ++c) rec2.Record(m2.Step(home));
  const ReplayPage short_page = rec2.Finish("t", "s");
  CHECK(short_page.frames.size() == 100);
  CHECK_THAT(short_page.subtitle, !Catch::Contains("up to the frame limit"));
}

TEST_CASE("waypoints: blank lines of spaces and tabs and carriage returns and comments are skipped", "[hostile][waypoints]") {
  // Found by mutation analysis (waypoints.cpp: the blank-line test's `||`
  // made `&&` survived: a line holding only a tab, or the CR of a CRLF
  // blank line, would have been read as a waypoint).
  const Scene scene = MustParse(ArmScene(0.002, 2, ""));
  const auto rows = [&](const std::string& text, std::vector<std::vector<double>>* out) {
    LineSource in = LineSource::OfText(text, "w.csv");
    return InterpolateWaypoints(scene, in, "w.csv", 0, [&](double, const std::vector<double>& q) { out->push_back(q); });
  };
  const std::string head = "arm/j1,arm/j2,arm/j3,hold_s\n";
  std::vector<std::vector<double>> clean, noisy;
  auto a = rows(head + "0,0,0,0\n0.1,0,0,0\n", &clean);
  INFO((a ? std::string() : a.error().message));
  REQUIRE(a);
  auto b = rows(head + "0,0,0,0\n\t\n\r\n \t\r\n# a comment\n\n0.1,0,0,0\n", &noisy);
  INFO((b ? std::string() : b.error().message));
  REQUIRE(b);
  CHECK(b.value().waypoints == 2);
  CHECK(noisy == clean);
  CHECK(clean.size() > 2);  // interpolated between the two
}

// Found by mutation analysis (waypoints.cpp): a number read past its field
// (the range's end as first - size), a number with a word after it taken,
// the cut at 1 cycle ignored, a missing first column or a missing hold_s
// column read as column 0, a hold of 1 s where none is given, hold_s in the
// first column ignored, and positions and holds exactly at their limits
// refused, all survived.
TEST_CASE("waypoints: numbers and columns and holds and limits and the cycle cut at their edges", "[hostile][waypoints]") {
  const Scene scene = MustParse(ArmScene(0.002, 2, ""));
  const auto rows = [&](std::string_view text, long cycles, std::vector<std::vector<double>>* out) {
    LineSource in = LineSource::OfText(text, "w.csv");
    return InterpolateWaypoints(scene, in, "w.csv", cycles, [&](double, const std::vector<double>& q) { out->push_back(q); });
  };
  const auto ok = [&](const std::string& text, long cycles = 0) {
    std::vector<std::vector<double>> out;
    auto r = rows(text, cycles, &out);
    INFO(text << (r ? std::string() : r.error().message));
    REQUIRE(r);
    CHECK(r.value().rows == static_cast<long>(out.size()));
    return out;
  };
  const auto refused = [&](const std::string& text) {
    std::vector<std::vector<double>> out;
    auto r = rows(text, 0, &out);
    REQUIRE_FALSE(r);
    return r.error().message;
  };
  const std::string head = "arm/j1,arm/j2,arm/j3,hold_s\n";
  const auto base = ok(head + "0,0,0,0\n0.1,0,0,0\n");
  REQUIRE(base.size() > 2);
  // The last field is read to the end of its line and no further: here the
  // text goes on, past the line's end, with a digit that would make 05.
  const std::string longer = head + "0,0,0,0\n0.1,0,0,05";
  {
    std::vector<std::vector<double>> out;
    auto r = rows(std::string_view(longer).substr(0, longer.size() - 1), 0, &out);
    INFO((r ? std::string() : r.error().message));
    REQUIRE(r);
    CHECK(out == base);
  }
  CHECK_THAT(refused(head + "0,0,0,0\n1x,0,0,0\n"), Catch::Contains("arm/j1 = \"1x\" is not a joint position"));
  // No hold_s column: no holds, the same rows; hold_s first: the same holds.
  CHECK(ok("arm/j1,arm/j2,arm/j3\n0,0,0\n0.1,0,0\n") == base);
  const auto held = ok(head + "0,0,0,0.02\n0.1,0,0,0\n");
  CHECK(held.size() == base.size() + 10);  // 0.02 s of 0.002 s cycles
  CHECK(ok("hold_s,arm/j1,arm/j2,arm/j3\n0.02,0,0,0\n0,0.1,0,0\n") == held);
  // Every joint needs its column, the first one too.
  CHECK_THAT(refused("arm/j2,arm/j3,hold_s\n0,0,0\n"), Catch::Contains("no column for joint \"arm/j1\""));
  // Positions at their limits, and the longest hold, are taken.
  CHECK(ok(head + "-3,-2,-2,0\n3,2,2,0\n").size() > 2);
  CHECK(ok(head + "0,0,0,86400\n", 5).size() == 5);
  CHECK_THAT(refused(head + "0,0,0,86400.5\n"), Catch::Contains("is not a pause in seconds"));
  // A cut at one cycle writes one row.
  CHECK(ok(head + "0,0,0,0\n0.1,0,0,0\n", 1).size() == 1);
  // A prismatic joint moves its points one metre per metre: 0.5 m at the
  // robot's 1 m/s bound takes 0.5 s, 1 % more, in 0.01 s cycles: 51 after
  // the first row (found by mutation analysis: 2 m per metre survived).
  // A one-joint slide along x: its cycle, speed bound, travel and velocity limit.
  const auto slide_scene = [](const std::string& cycle_s, const std::string& speed, const std::string& upper,
                              const std::string& velocity) {
    return MustParse(R"({"workspace": {"origin_m": [-4, -4, -4], "edge_m": 8},
  "timing": {"cycle_s": )" + cycle_s + R"(, "latency_s": 0.002, "braking_s": 0.02},
  "robots": [{"name": "s", "max_speed_mps": )" + speed + R"(,
    "links": [{"name": "base"}, {"name": "carriage", "primitives": [{"type": "sphere", "center_m": [0, 0, 0], "radius_m": 0.05}]}],
    "joints": [{"name": "x", "type": "prismatic", "parent": "base", "child": "carriage", "axis": [1, 0, 0],
                "lower": 0, "upper": )" + upper + R"(, "velocity": )" + velocity + "}]}], \"objects\": []}");
  };
  const Scene slide = slide_scene("0.01", "1.0", "1", "100");
  std::vector<std::vector<double>> slid;
  LineSource in = LineSource::OfText("s/x\n0\n0.5\n", "slide.csv");
  auto r = InterpolateWaypoints(slide, in, "slide.csv", 0, [&](double, const std::vector<double>& q) { slid.push_back(q); });
  INFO((r ? std::string() : r.error().message));
  REQUIRE(r);
  CHECK(slid.size() == 52);
  // A segment of exactly 2^53 cycles is refused, one of just under it made
  // (cut here at 3 rows): a prismatic joint's velocity limit is chosen, to
  // the last bit, so that 100 m needs that many cycles of 1e-5 s, about
  // 1.1e-9 m/s (found by mutation analysis: the bound's < as <=, and 2^54,
  // survived).
  const double two53 = 9007199254740992.0;
  const auto cycles_at = [](double v) { return std::ceil((100.0 / v) * 1.01 / 1e-5); };
  const auto speed_for = [&](double want) {
    double v = 100.0 * 1.01 / (want * 1e-5);
    for (int k = 0; k < 100000 && cycles_at(v) != want; ++k)
      v = std::nextafter(v, cycles_at(v) > want ? INFINITY : 0.0);
    return v;
  };
  const double at53 = speed_for(two53);
  double below53 = at53;  // the next faster limits, until the segment needs fewer cycles
  while (cycles_at(below53) >= two53) below53 = std::nextafter(below53, INFINITY);
  REQUIRE(cycles_at(at53) == two53);
  REQUIRE(cycles_at(below53) < two53);
  REQUIRE(cycles_at(below53) > two53 - 16);
  for (const double v : {at53, below53}) {
    const double want = cycles_at(v);
    char speed[40];
    std::snprintf(speed, sizeof speed, "%.17g", v);
    const Scene slow = slide_scene("1e-5", "20", "100", speed);
    std::vector<std::vector<double>> made;
    LineSource wl = LineSource::OfText("s/x\n0\n100\n", "slow.csv");
    auto w = InterpolateWaypoints(slow, wl, "slow.csv", 3, [&](double, const std::vector<double>& q) { made.push_back(q); });
    INFO(speed << " m/s: " << (w ? "made" : w.error().message));
    if (want == two53) {
      REQUIRE_FALSE(w);
      CHECK_THAT(w.error().message, Catch::Contains("needs more than 2^53 cycles"));
    } else {
      REQUIRE(w);
      CHECK(made.size() == 3);
    }
  }
}

TEST_CASE("JSON: a value built in code has line 0 and a parsed one its 1-based line", "[hostile][json]") {
  // Found by mutation analysis (json.h: `int line = 0` made 1 survived).
  const json::Value made;
  CHECK(made.line == 0);
  const json::Reader reader("made.json");
  CHECK(reader.Err("x", made, "what").message == "made.json: x (line 0): what");
  auto doc = json::Parse("\n\n  {\"a\":\n 5}");
  REQUIRE(doc);
  CHECK(doc.value().line == 3);
  REQUIRE(doc.value().Find("a"));
  CHECK(doc.value().Find("a")->line == 4);
  CHECK_THAT(reader.Number("a", *doc.value().Find("a"), 0, 1, "").error().message, Catch::StartsWith("made.json: a (line 4): "));
}

TEST_CASE("JSON unicode escapes: the surrogate ranges at each boundary, and numbers at the grammar's edges", "[hostile][json]") {
  // Found by mutation analysis: the surrogate range checks and the number
  // grammar were tested inside one value only.
  const auto str = [](const std::string& body) {
    auto v = json::Parse("\"" + body + "\"");
    return v.ok() ? v.value().string : "error: " + v.error().message;
  };
  CHECK(str(R"(\uD7FF)") == "\xED\x9F\xBF");            // just below the high surrogates: a 3-byte character
  CHECK(str(R"(\uE000)") == "\xEE\x80\x80");            // just above the low surrogates
  CHECK(str(R"(\uD800\uDC00)") == "\xF0\x90\x80\x80");  // the first pair: U+10000
  CHECK(str(R"(\uDBFF\uDFFF)") == "\xF4\x8F\xBF\xBF");  // the last pair: U+10FFFF
  for (const char* bad : {R"(\uDC00)", R"(\uDFFF)", R"(\uD800)", R"(\uDBFF)", R"(\uD800\uDBFF)", R"(\uD800\uE000)",
                          R"(\uD800x)", R"(\uD800\u12)"}) {
    INFO(bad);
    CHECK_THAT(str(bad), Catch::Contains("surrogate") || Catch::Contains("escape"));
  }
  CHECK_THAT(str(R"(\u12G4)"), Catch::Contains("bad \\u escape"));
  CHECK_THAT(str(R"(\u123)"), Catch::Contains("escape"));
  const auto num = [](const std::string& text) {
    auto v = json::Parse(text);
    return v.ok() ? std::to_string(v.value().number) : "error";
  };
  for (const char* good : {"0", "-0", "0.5", "-1.25e2", "1E-2", "1e+2", "12"}) {
    INFO(good);
    CHECK(num(good) != "error");
  }
  CHECK(json::Parse("-1.25e2").value().number == -125.0);
  CHECK(json::Parse("1E-2").value().number == 0.01);
  for (const char* bad : {"01", "-", "1.", ".5", "1e", "1e+", "+1", "--1", "0x10", "1.5.2", "Infinity", "NaN", "1e400"}) {
    INFO(bad);
    CHECK(num(bad) == "error");
  }
}

TEST_CASE("raw UTF-8 at each limit, error columns, and whether a trace has a time column", "[hostile][json][trace]") {
  // Found by mutation analysis: the decoder's three refusals were only ever
  // seen together, no test read an error's column, and no test asked a
  // trace whether it had time stamps.
  CHECK(json::Utf8Length("") == 0);  // no sequence at the start of nothing (names.h: 0 as 1 survived)
  CHECK(json::Utf8Length("\xF4\x8F\xBF\xBF") == 4);   // U+10FFFF, the last code point
  CHECK(json::Utf8Length("\xF4\x90\x80\x80") == 0);   // U+110000: too large
  CHECK(json::Utf8Length("\xED\x9F\xBF") == 3);       // U+D7FF, below the surrogates
  CHECK(json::Utf8Length("\xED\xA0\x80") == 0);       // U+D800: a surrogate
  CHECK(json::Utf8Length("\xED\xBF\xBF") == 0);       // U+DFFF: a surrogate
  CHECK(json::Utf8Length("\xEE\x80\x80") == 3);       // U+E000, above them
  CHECK(json::Utf8Length("\xC0\x80") == 0);           // overlong NUL
  CHECK(json::Utf8Length("\xE0\x9F\xBF") == 0);       // overlong 3-byte form of U+07FF
  CHECK(json::Utf8Length("\xF0\x8F\xBF\xBF") == 0);   // overlong 4-byte form of U+FFFF
  CHECK(json::Utf8Length("\xC2\x80") == 2);           // U+0080, the first 2-byte one
  // A sequence cut short by the end of the text (listed among the mutants
  // the full run of the file formats had still to judge).
  CHECK(json::Utf8Length("\xC3") == 0);
  CHECK(json::Utf8Length("\xF0\x9F\x98") == 0);
  CHECK_THAT(json::NameProblem("ab\xC3", ""), Catch::Contains("valid UTF-8 (offset 2)"));
  // A name's length limit, 256 bytes, met exactly (found by the full run of
  // the file formats: `>=` for `>` survived).
  CHECK(json::NameProblem(std::string(256, 'a')).empty());
  CHECK(json::NameProblem(std::string(254, 'a') + "\xC3\xA9").empty());  // 256 bytes, the last two one character
  CHECK(json::NameProblem(std::string(257, 'a')) == "a name is at most 256 bytes, this one has 257");
  // The first byte is checked as every other (found by the full run of the
  // file formats: the scan from offset 1 survived).
  CHECK(json::NameProblem("\x01" "a") == "a name may not hold control characters (byte 0x01 at offset 0)");
  CHECK(json::NameProblem("\xFF" "a") == "a name must be valid UTF-8 (offset 0)");
  CHECK(json::NameProblem("/a", "/") == "a name here may not contain '/'");
  CHECK(json::NameProblem("\xC3\xA9t\xC3\xA9").empty());  // "été": a 2-byte character first
  // The rest of the rules at their edges: spaces inside but not at either
  // end, 0x1F and 0x7F (DEL) refused, 0x20 and 0x7E allowed (listed among
  // the mutants the full run of the file formats had still to judge).
  CHECK(json::NameProblem("") == "a name may not be empty");
  CHECK(json::NameProblem("a b").empty());
  CHECK(json::NameProblem(" a") == "a name may not begin or end with a space");
  CHECK(json::NameProblem("a ") == "a name may not begin or end with a space");
  CHECK(json::NameProblem("a\x1f") == "a name may not hold control characters (byte 0x1f at offset 1)");
  CHECK(json::NameProblem("a\x7f") == "a name may not hold control characters (byte 0x7f at offset 1)");
  CHECK(json::NameProblem("a~").empty());
  // The column counts from the start of the line the error is on.
  const auto v = json::Parse("{\n  \"a\": 1,\n  \"b\": tru\n}");
  REQUIRE_FALSE(v.ok());
  CHECK_THAT(v.error().message, Catch::StartsWith("line 3, column 8: "));
  const auto w = json::Parse("[1, 2,, 3]");
  REQUIRE_FALSE(w.ok());
  CHECK_THAT(w.error().message, Catch::StartsWith("line 1, column 7: "));
  const std::vector<std::string> joints{"arm/j1"};
  CHECK(ParseTrace("time_s,arm/j1\n0,0.1\n", "t.csv", joints, {}).value().has_time);
  CHECK_FALSE(ParseTrace("arm/j1\n0.1\n", "t.csv", joints, {}).value().has_time);
}

TEST_CASE("JSON: the nesting limit, raw UTF-8 kept byte for byte, exponents without digits, an escape cut short", "[hostile][json]") {
  // Found by the full mutation run of json.cpp: the nesting limit's boundary,
  // the bytes a raw UTF-8 sequence adds, the lowest byte that starts one,
  // an exponent's missing digits with more document after it, and a \u
  // escape that the end of the text cuts short.
  const auto nested = [](int n) { return std::string(static_cast<std::size_t>(n), '[') + std::string(static_cast<std::size_t>(n), ']'); };
  CHECK(json::Parse(nested(65)).ok());  // the root and 64 levels below it
  const auto deep = json::Parse(nested(66));
  REQUIRE_FALSE(deep.ok());
  CHECK_THAT(deep.error().message, Catch::Contains("nesting deeper than 64 levels"));
  CHECK(json::Parse("\"a\xC3\xA9" "b\"").value().string == "a\xC3\xA9" "b");
  CHECK(json::Parse("\"\xF0\x9F\x99\x82!\"").value().string == "\xF0\x9F\x99\x82!");
  const auto lone = json::Parse("\"a\x80\"");
  REQUIRE_FALSE(lone.ok());
  CHECK_THAT(lone.error().message, Catch::Contains("invalid UTF-8"));
  for (const char* bad : {"[1e,2]", "[1e+,2]", "[1.5e]", "{\"a\": 1E}"}) {
    INFO(bad);
    const auto v = json::Parse(bad);
    REQUIRE_FALSE(v.ok());
    CHECK_THAT(v.error().message, Catch::Contains("invalid number"));
  }
  const auto cut = json::Parse("\"\\u12");
  REQUIRE_FALSE(cut.ok());
  CHECK_THAT(cut.error().message, Catch::Contains("bad \\u escape"));
}

TEST_CASE("JSON: unicode escapes at each UTF-8 length boundary, the value and nesting limits exactly, the end of the text, space before a colon", "[hostile][json]") {
  // Found by the full mutation run of the file formats: no test decoded a \u
  // escape at the first code point of a 2- or 3-byte UTF-8 sequence, parsed
  // a document of exactly kMaxValues values, or read the message of a string
  // whose \u escape's four digits end the text.
  const auto str = [](const std::string& body) {
    auto v = json::Parse("\"" + body + "\"");
    return v.ok() ? v.value().string : "error: " + v.error().message;
  };
  const auto error_of = [](std::string_view text) {  // the message of a refused document ("" when it parses)
    auto v = json::Parse(text);
    return v.ok() ? std::string() : v.error().message;
  };
  CHECK(str(R"(\u007F)") == "\x7F");              // the last 1-byte one
  CHECK(str(R"(\u0080)") == "\xC2\x80");          // the first 2-byte one
  CHECK(str(R"(\u07FF)") == "\xDF\xBF");          // the last 2-byte one
  CHECK(str(R"(\u0800)") == "\xE0\xA0\x80");      // the first 3-byte one
  CHECK(str(R"(\uFFFF)") == "\xEF\xBF\xBF");      // the last 3-byte one
  // Exactly the limit: the array and kMaxValues - 1 numbers.
  std::string many = "[";
  for (std::size_t i = 0; i + 2 < json::kMaxValues; ++i) many += "0,";
  many += "0]";
  const auto v = json::Parse(many);
  INFO((v.ok() ? std::string() : v.error().message));
  REQUIRE(v.ok());
  CHECK(v.value().array.size() == json::kMaxValues - 1);
  // The four digits are there and well formed: the string is what is cut short.
  for (const char* cut : {"\"\\u0041", "\"\\uD83D\\uDE00", "[\"a\\u00e9"}) {
    INFO(cut);
    CHECK_THAT(error_of(cut), Catch::Contains("unterminated string"));
  }
  // The nesting limit counts objects as it counts arrays.
  const auto objects = [](int n) {
    std::string t;
    for (int k = 1; k < n; ++k) t += "{\"a\":";
    t += "{}";
    return t + std::string(static_cast<std::size_t>(n - 1), '}');
  };
  CHECK(json::Parse(objects(65)).ok());
  CHECK_THAT(error_of(objects(66)), Catch::Contains("nesting deeper than 64 levels"));
  // A number that ends the text ends where the text does, even when the
  // memory after the view holds more digits (a file's buffer, a fuzzer's input).
  const char digits[] = "1234";
  const auto two = json::Parse(std::string_view(digits, 2));
  REQUIRE(two.ok());
  CHECK(two.value().number == 12.0);
  const auto neg = json::Parse(std::string_view("-0.5e1999", 4));
  REQUIRE(neg.ok());
  CHECK(neg.value().number == -0.5);
  // A raw control character in a string is refused, the newline and every other one below 0x20.
  for (const char* raw : {"\"a\tb\"", "\"a\x01b\"", "\"a\x1f\"", "\"a\nb\""}) {
    INFO(raw);
    CHECK_THAT(error_of(raw), Catch::Contains("control character in a string"));
  }
  // White space between a key and its colon (RFC 8259 allows it anywhere between tokens).
  const auto spaced = json::Parse("{\"a\" : 1, \"b\"\n\t:2}");
  INFO((spaced.ok() ? std::string() : spaced.error().message));
  REQUIRE(spaced.ok());
  REQUIRE(spaced.value().Find("b"));
  CHECK(spaced.value().Find("b")->number == 2.0);
}

TEST_CASE("JSON Reader: a number at each bound is in range, a bool is only a bool, empty containers may hold space", "[hostile][json]") {
  // Found by the full mutation run of json.cpp: no test read a number equal
  // to its upper bound, none called Reader::Bool, none read "{ }", and none
  // read the message of an item followed by neither ',' nor the closer.
  const json::Reader r("r.json");
  const auto num = [](const char* text) { return json::Parse(text).value(); };
  CHECK(r.Number("x", num("2.5"), 0.0, 2.5, nullptr).value() == 2.5);
  CHECK(r.Number("x", num("0"), 0.0, 2.5, nullptr).value() == 0.0);
  CHECK_THAT(r.Number("x", num("2.5000001"), 0.0, 2.5, "in metres").error().message,
             Catch::Contains("is outside [0, 2.5]: in metres"));
  CHECK_THAT(r.Number("x", num("-1e-9"), 0.0, 2.5, nullptr).error().message, Catch::Contains("is outside [0, 2.5]"));
  CHECK(r.Integer("n", num("7"), 0, 7, nullptr).value() == 7);
  CHECK(r.Bool("b", num("true")).value());
  CHECK_FALSE(r.Bool("b", num("false")).value());
  for (const char* notbool : {"1", "\"true\"", "null", "[]"}) {
    INFO(notbool);
    CHECK_THAT(r.Bool("b", num(notbool)).error().message, Catch::Contains("expected true or false, got"));
  }
  for (const char* empty : {"{ }", "{\n\t}", "[ ]", "{}", "[]"}) {
    INFO(empty);
    CHECK(json::Parse(empty).ok());
  }
  // Found by the second shard of json.cpp: the messages of text after the
  // value and of a character that starts no value were never read.
  for (const auto& [text, expect] : {std::pair{"[1 2]", "expected ',' or ']' in an array"},
                                     std::pair{"{\"a\": 1 \"b\": 2}", "expected ',' or '}' in an object"},
                                     std::pair{"[1] 2", "unexpected text after the JSON value"},
                                     std::pair{"[x]", "unexpected character 'x'"},
                                     std::pair{"[:]", "unexpected character ':'"}}) {
    INFO(text);
    const auto v = json::Parse(text);
    REQUIRE_FALSE(v.ok());
    CHECK_THAT(v.error().message, Catch::Contains(expect));
  }
}

TEST_CASE("JSON: a document cut anywhere is refused, never read as the part before the cut", "[hostile][json]") {
  // Every strict prefix of a document that opens with '{' is incomplete: the
  // parser must refuse each one, whichever value (array item, object member,
  // string, literal, number) the cut falls in, and name a line and column.
  const std::string doc = R"({"a": [1, {"b": [true, null, "s", -2.5e3]}, []], "c": {"d": false, "e": {}}, "f": "\u00e9"})";
  REQUIRE(json::Parse(doc).ok());
  for (std::size_t n = 0; n < doc.size(); ++n) {
    const auto cut = json::Parse(doc.substr(0, n));
    INFO("prefix of " << n << " bytes: " << doc.substr(0, n));
    REQUIRE_FALSE(cut.ok());
    CHECK_THAT(cut.error().message, Catch::StartsWith("line 1, column "));
  }
  // The same inside an array at the top level.
  for (const char* text : {"[1,", "[1, [2,", "[[", "[1, {\"a\": 1},", "[\"x\", tr", "[1, 2"}) {
    INFO(text);
    CHECK_FALSE(json::Parse(text).ok());
  }
}

// The file formats' public structs start from the values their headers
// document (the full mutation run: each default could be changed unseen).
TEST_CASE("API defaults: every public file-format struct starts from its documented values", "[io][api]") {
  using namespace octoguard;
  const json::Value v;
  CHECK(v.type == json::Value::Type::kNull);
  CHECK_FALSE(v.boolean);
  CHECK(v.number == 0.0);
  CHECK(v.string.empty());
  CHECK(v.array.empty());
  CHECK(v.keys.empty());
  CHECK(v.values.empty());
  CHECK(v.line == 0);
  const PictureShape ps;
  CHECK(ps.role == PictureShape::Role::kStatic);
  CHECK(ps.extension_m == 0.0);
  const PicturePair pp;
  CHECK(pp.a == -1);
  CHECK(pp.b == -1);
  CHECK(pp.distance_m == 0.0);
  CHECK(pp.clearance_m == 0.0);
  CHECK(pp.note.empty());
  const TraceRow row;
  CHECK(row.joints.empty());
  CHECK(row.poses.empty());
  CHECK(row.time_s == 0.0);
  CHECK(row.line == 0);
  const Trace tr;
  CHECK_FALSE(tr.has_time);
  CHECK(tr.joints.empty());
  const InterpolationStats st;
  CHECK(st.waypoints == 0);
  CHECK(st.rows == 0);
  const WaypointJoint wj;
  CHECK(wj.lower == 0.0);
  CHECK(wj.upper == 0.0);
  CHECK(wj.velocity == 0.0);
  CHECK(wj.reach_m == 0.0);
  CHECK(wj.robot == 0);
  // The case file's, the replay page's and the timing model's structs (found
  // by listing the mutants of the headers: none of these defaults was read).
  const CaseOp op;
  CHECK(op.kind == CaseOp::Kind::kAdd);
  CHECK_FALSE(op.moving);
  CHECK(op.a == -1);
  CHECK(op.b == -1);
  CHECK(op.n == 0);
  const Case cs;
  CHECK(cs.property == "P4");
  CHECK(cs.seed == 0u);
  CHECK(cs.prims.empty());
  CHECK(cs.steps.empty());
  const ReplayEvent ev;
  CHECK(ev.cycle == 0u);
  CHECK(ev.kind.empty());
  CHECK(ev.a == -1);
  CHECK(ev.b == -1);
  CHECK(ev.gap_m == 0.0);
  CHECK(ev.required_m == 0.0);
  CHECK(ev.text.empty());
  const ReplayFrame fr;
  CHECK(fr.cycle == 0u);
  CHECK(fr.shapes.empty());
  CHECK(fr.leaves.empty());
  CHECK(fr.hidden.empty());
  const ReplayDivergence dv;
  CHECK(dv.cycle == 0u);
  CHECK(dv.a == -1);
  CHECK(dv.b == -1);
  CHECK_FALSE(dv.leaf.has_value());
  const ReplayPage pg;
  CHECK(pg.frames.empty());
  CHECK(pg.events.empty());
  CHECK_FALSE(pg.divergence.has_value());
  CHECK(pg.cycles == 0u);
  CHECK(pg.cycle_s == 0.01);
  const TimingModel tm;
  CHECK(tm.cycles == 0u);
  CHECK(tm.rounds == 0);
  CHECK(tm.fixed_units == 0u);
  CHECK(tm.fixed_s == 0.0);
  CHECK(tm.cost_per_unit_s == 0.0);
  CHECK(tm.mean_s == 0.0);
  CHECK(tm.worst_s == 0.0);
  CHECK(tm.predicted_step_s == 0.0);
  CHECK(tm.predicted_scene_s == 0.0);
  CHECK(tm.predicted_fallback_s == 0.0);
  CHECK(tm.peak_nodes == 0);
  CHECK(tm.peak_memberships == 0);
}

TEST_CASE("limits: each file-format limit is the number docs/formats.md gives for it", "[hostile][docs]") {
  // The tests of each limit read it from its constant, so a constant changed
  // would move its test along with it: this test holds each constant to the
  // number the manual states (found by listing the header mutants).
  std::ifstream in(std::string(OCTOGUARD_SOURCE_DIR) + "/docs/formats.md");
  REQUIRE(in);
  std::stringstream text;
  text << in.rdbuf();
  const std::string docs = text.str();
  // 1 000 000, as the manual groups digits.
  const auto grouped = [](std::uint64_t n) {
    std::string s = std::to_string(n);
    for (int at = static_cast<int>(s.size()) - 3; at > 0; at -= 3) s.insert(static_cast<std::size_t>(at), " ");
    return s;
  };
  REQUIRE((kMaxDocumentBytes & ((std::size_t{1} << 20) - 1)) == 0);  // a whole number of MiB
  REQUIRE(kMaxHoldS == static_cast<double>(static_cast<std::uint64_t>(kMaxHoldS)));  // whole seconds
  const std::vector<std::string> stated = {
      "the\n  file is larger than " + std::to_string(kMaxDocumentBytes >> 20) + " MiB\"",
      "JSON values in one document: limit: " + grouped(json::kMaxValues) + " ",
      "\"file:line: the line is longer than " + std::to_string(kMaxCsvLineBytes) + " bytes\"",
      "`hold_s`: limit: [0, " + std::to_string(static_cast<std::uint64_t>(kMaxHoldS)) + "] s",
      "whenever more than " + grouped(kReplayFramesWithoutEvents) + " of them are kept",
      "At most " + grouped(kReplayMaxFrames) + " cycles are kept",
      "at most " + grouped(kReplayMaxEvents) + ";",
  };
  for (const std::string& s : stated) {
    INFO(s);
    CHECK(docs.find(s) != std::string::npos);
  }
  // Negative control: a limit one more than its constant is not stated.
  CHECK(docs.find("\"file:line: the line is longer than " + std::to_string(kMaxCsvLineBytes + 1) + " bytes\"") == std::string::npos);
  CHECK(docs.find("JSON values in one document: limit: " + grouped(json::kMaxValues + 1) + " ") == std::string::npos);
}

TEST_CASE("scene files: an axis of unit length to 4 ulps is kept bit for bit, any other is normalized", "[hostile][json]") {
  // Found by the mutation run on ae5dfe7: no scene had an axis that is not
  // of unit length, nor one at the 4-ulp boundary of being kept.
  const std::string text = ArmScene(0.01, 2, "");
  const std::string unit = R"("axis": [0, 0, 1])";
  const auto axis_of = [&](const std::string& axis) {
    std::string t = text;
    const auto at = t.find(unit);
    REQUIRE(at != std::string::npos);
    t.replace(at, unit.size(), "\"axis\": " + axis);
    return MustParse(t).robots.at(0).joints.at(0).axis_J;
  };
  const double eps = std::numeric_limits<double>::epsilon();
  CHECK(axis_of("[0, 0, 1.0000000000000009]") == Vec3(0, 0, 1 + 4 * eps));  // 1 + 4 ulps: kept
  CHECK(axis_of("[0, 0, 1.0000000000000011]") == Vec3(0, 0, 1));            // 1 + 5 ulps: normalized
  CHECK(axis_of("[0, 0, 2]") == Vec3(0, 0, 1));
  CHECK(axis_of("[0, 3, 4]") == Vec3(0, 0.6, 0.8));
}

TEST_CASE("scene files: a rotation 1.5e-12 rad from the gimbal lock keeps its roll and yaw as roll-pitch-yaw", "[hostile][json]") {
  // Found by the mutation run on ae5dfe7: no test wrote a pose this near the
  // lock, where the general formula still holds (cos(pitch) > 1e-12).
  const double roll = 0.3, pitch = M_PI / 2 - 1.5e-12, yaw = 0.2;
  const Mat3 R = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
                  Eigen::AngleAxisd(roll, Vec3::UnitX())).toRotationMatrix();
  REQUIRE(std::hypot(R(0, 0), R(1, 0)) > 1e-12);
  REQUIRE(std::hypot(R(0, 0), R(1, 0)) < 2e-12);
  const Vec3 rpy = RpyFromRotation(R);
  CHECK(std::abs(rpy.x() - roll) < 1e-3);
  CHECK(std::abs(rpy.y() - pitch) < 1e-9);
  CHECK(std::abs(rpy.z() - yaw) < 1e-3);
  // At the lock itself only roll - yaw is defined: roll is 0.
  const Mat3 L = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()) *
                  Eigen::AngleAxisd(roll, Vec3::UnitX())).toRotationMatrix();
  CHECK(RpyFromRotation(L).x() == 0.0);
  // The lock's boundary: cos(pitch) of exactly 1e-12 is the lock (roll 0),
  // a matrix a rounding away from a rotation (R(0, 0) = 1e-12, R(1, 0) = 0).
  Mat3 B = R;
  B(0, 0) = 1e-12;
  B(1, 0) = 0.0;
  REQUIRE(std::hypot(B(0, 0), B(1, 0)) == 1e-12);
  CHECK(RpyFromRotation(B).x() == 0.0);
  B(0, 0) = std::nextafter(1e-12, 1.0);
  CHECK(std::abs(RpyFromRotation(B).x() - roll) < 1e-3);
}

TEST_CASE("trace lines: an empty line is one empty field, a leading comma an empty first field", "[hostile][trace]") {
  // Found by the mutation run on ae5dfe7: no test split a line that starts
  // with its separator, nor an empty one.
  std::vector<std::string_view> f;
  SplitCsv("", &f);
  CHECK(f == std::vector<std::string_view>{""});
  SplitCsv(",a", &f);
  CHECK(f == std::vector<std::string_view>{"", "a"});
  SplitCsv(" x ,\ty\r", &f);
  CHECK(f == std::vector<std::string_view>{"x", "y"});
}

TEST_CASE("trace lines: a line source moved into another goes on where it was", "[hostile][trace]") {
  // Found by the mutation run on ae5dfe7: no test move-assigned a line
  // source part way through, so dropping its position survived.
  LineSource a = LineSource::OfText("l1\nl2\nl3\n", "a.csv");
  std::string_view line;
  REQUIRE(a.Next(&line).value());
  CHECK(line == "l1");
  LineSource b = LineSource::OfText("other\n", "b.csv");
  b = std::move(a);
  REQUIRE(b.Next(&line).value());
  CHECK(line == "l2");
  CHECK(b.line_no() == 2);
  REQUIRE(b.Next(&line).value());
  CHECK(line == "l3");
  CHECK_FALSE(b.Next(&line).value());
  // A file's source, moved part way, reads on from the file.
  const std::string path = std::string(OCTOGUARD_BINARY_DIR) + "/moved-lines.csv";
  std::ofstream(path) << "f1\n\xEF\xBB\xBF" "f2\nf3\n";  // a byte-order mark only at the file's start is one
  auto opened = LineSource::OpenFile(path);
  REQUIRE(opened.ok());
  LineSource c = std::move(opened.value());
  REQUIRE(c.Next(&line).value());
  CHECK(line == "f1");
  LineSource d = LineSource::OfText("", "d.csv");
  d = std::move(c);
  REQUIRE(d.Next(&line).value());
  CHECK(line == "\xEF\xBB\xBF" "f2");
  REQUIRE(d.Next(&line).value());
  CHECK(line == "f3");
  CHECK(d.line_no() == 3);
  CHECK_FALSE(d.Next(&line).value());  // the end, where the file ends
  // Its errors still name its file.
  const std::string long_path = std::string(OCTOGUARD_BINARY_DIR) + "/moved-long-line.csv";
  std::ofstream(long_path) << "ok\n" << std::string(kMaxCsvLineBytes + 1, 'x') << "\n";
  auto long_opened = LineSource::OpenFile(long_path);
  REQUIRE(long_opened.ok());
  LineSource e = std::move(long_opened.value());
  REQUIRE(e.Next(&line).value());
  LineSource g = LineSource::OfText("", "g.csv");
  g = std::move(e);
  auto too_long = g.Next(&line);
  REQUIRE_FALSE(too_long.ok());
  CHECK_THAT(too_long.error().message, Catch::StartsWith(long_path + ":2: the line is longer than"));
}

TEST_CASE("trace lines: a text's last line needs no newline, and the end stays the end", "[hostile][trace]") {
  // Found by the mutation run on ae5dfe7: no test read a text whose last
  // line has no newline, nor asked for a line after the end.
  for (const char* text : {"a\nb", "a\nb\n"}) {
    INFO(text);
    LineSource src = LineSource::OfText(text, "t.csv");
    std::string_view line;
    REQUIRE(src.Next(&line).value());
    CHECK(line == "a");
    REQUIRE(src.Next(&line).value());
    CHECK(line == "b");
    for (int k = 0; k < 3; ++k) CHECK_FALSE(src.Next(&line).value());
    CHECK(src.line_no() == 2);
  }
  LineSource one = LineSource::OfText("only", "t.csv");
  std::string_view line;
  REQUIRE(one.Next(&line).value());
  CHECK(line == "only");
  CHECK_FALSE(one.Next(&line).value());
  LineSource none = LineSource::OfText("", "t.csv");
  CHECK_FALSE(none.Next(&line).value());
  CHECK_FALSE(none.Next(&line).value());
  // A byte-order mark is skipped at the start only: on a later line it is data.
  LineSource marked = LineSource::OfText("\xEF\xBB\xBFx\n\xEF\xBB\xBFy\n", "t.csv");
  REQUIRE(marked.Next(&line).value());
  CHECK(line == "x");
  REQUIRE(marked.Next(&line).value());
  CHECK(line == "\xEF\xBB\xBFy");
}

TEST_CASE("trace lines: a line of exactly the limit is read, from a file and from text, one byte more is refused", "[hostile][trace]") {
  // Found by the mutation run on ae5dfe7: no test read a line of exactly
  // kMaxCsvLineBytes, so the file reader's `>` made `>=` survived.
  const std::string at_limit(kMaxCsvLineBytes, 'x'), past(kMaxCsvLineBytes + 1, 'x');
  const std::string path = std::string(OCTOGUARD_BINARY_DIR) + "/limit-line.csv";
  std::string_view line;
  std::ofstream(path, std::ios::binary) << at_limit << "\n" << "next\n";
  auto file = LineSource::OpenFile(path);
  REQUIRE(file.ok());
  auto first = file.value().Next(&line);
  REQUIRE(first.ok());
  CHECK(line.size() == kMaxCsvLineBytes);
  REQUIRE(file.value().Next(&line).value());
  CHECK(line == "next");
  std::ofstream(path, std::ios::binary) << past << "\n";
  auto over = LineSource::OpenFile(path);
  REQUIRE(over.ok());
  CHECK_FALSE(over.value().Next(&line).ok());
  const std::string text = at_limit + "\n";
  LineSource t = LineSource::OfText(text, "t.csv");
  REQUIRE(t.Next(&line).ok());
  CHECK(line.size() == kMaxCsvLineBytes);
  const std::string text_past = past + "\n";
  LineSource tp = LineSource::OfText(text_past, "t.csv");
  CHECK_FALSE(tp.Next(&line).ok());
}
