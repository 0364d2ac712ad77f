// libFuzzer target: a waypoint file (octoguard interpolate) for a fixed scene
// of two robots (a revolute arm, a prismatic slide). Never a crash; every
// rejection names the file; every accepted file makes a trace that keeps
// the interpolation's promises, checked row by row:
//   - the rows' times are the cycle times, the count is the cycles asked for;
//   - every joint stays within its limits;
//   - from row to row no joint moves faster than its velocity limit and no
//     robot's points faster than its speed bound (sum_j |dq_j| R_j <= v dt);
//   - the trace, written as `octoguard interpolate` writes it, reads back
//     through the trace reader bit for bit, and written again is the same text.
// Negative control: with OCTOGUARD_FUZZ_PLANTED set, the checks use limits
// 10 % tighter than the interpolation's, and the corpus must be caught
// moving too fast (fuzz:waypoints:negative:tighter-limits-are-caught).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_check.h"
#include "octoguard/core/monitor.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/trace.h"
#include "octoguard/io/waypoints.h"

using namespace octoguard;

namespace {

const char* kScene = R"({"workspace": {"origin_m": [-4, -4, -4], "edge_m": 8}, "timing": {"cycle_s": 0.01},
  "robots": [{"name": "a", "max_speed_mps": 1,
    "links": [{"name": "base"}, {"name": "l1", "primitives": [{"type": "capsule", "a_m": [0, 0, 0], "b_m": [1, 0, 0], "radius_m": 0.05}]},
              {"name": "l2", "primitives": [{"type": "sphere", "center_m": [0.3, 0, 0], "radius_m": 0.05}]}],
    "joints": [{"name": "j1", "type": "revolute", "parent": "base", "child": "l1", "axis": [0, 0, 1], "lower": -3, "upper": 3, "velocity": 2},
               {"name": "j2", "type": "revolute", "parent": "l1", "child": "l2", "origin": {"xyz_m": [1, 0, 0]}, "axis": [0, 1, 0], "lower": -1.5, "upper": 1.5, "velocity": 0.5}]},
   {"name": "b", "base": {"xyz_m": [0, 1, 0]}, "max_speed_mps": 0.25,
    "links": [{"name": "base"}, {"name": "l1", "primitives": [{"type": "sphere", "center_m": [0.5, 0, 0], "radius_m": 0.1}]}],
    "joints": [{"name": "j1", "type": "prismatic", "parent": "base", "child": "l1", "axis": [1, 0, 0], "lower": -1, "upper": 1, "velocity": 1}]}]})";

// At most this many rows per input (the interpolation cuts there): a pause
// may be a day long, the fuzzer's inputs must not be.
constexpr long kCycles = 3000;

std::string Row(double t, const std::vector<double>& q) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", t);
  std::string s = b;
  for (const double v : q) {
    std::snprintf(b, sizeof b, ",%.17g", v);
    s += b;
  }
  return s + "\n";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Scene scene = ParseScene(kScene, "scene.json").value();
  static const SafetyBudget budget = DeriveSafetyBudget(scene).value();
  static const std::vector<std::string> names = WaypointJointNames(scene);
  const double dt = scene.timing.cycle_s;
  static const double tighter = std::getenv("OCTOGUARD_FUZZ_PLANTED") ? 0.9 : 1.0;
  static const std::vector<WaypointJoint> joints = WaypointJoints(scene);

  const std::string_view text(reinterpret_cast<const char*>(data), size);
  LineSource in = LineSource::OfText(text, "fuzz.csv");
  std::string trace = "time_s";
  for (const auto& n : names) trace += "," + n;
  trace += "\n";
  std::vector<std::vector<double>> rows;
  long index = 0;
  const auto stats = InterpolateWaypoints(scene, in, "fuzz.csv", kCycles, [&](double t, const std::vector<double>& q) {
    if (t != static_cast<double>(index) * dt) fuzzing::Finding("row " + std::to_string(index) + " has the time " + std::to_string(t));
    if (q.size() != names.size()) fuzzing::Finding("a row without every joint");
    for (std::size_t j = 0; j < q.size(); ++j)
      if (!(q[j] >= joints[j].lower && q[j] <= joints[j].upper))
        fuzzing::Finding("row " + std::to_string(index) + ": " + names[j] + " = " + std::to_string(q[j]) + " is beyond its limits");
    if (!rows.empty()) {
      const std::vector<double>& p = rows.back();
      std::vector<double> path(scene.robots.size(), 0.0);
      for (std::size_t j = 0; j < q.size(); ++j) {
        const double d = std::abs(q[j] - p[j]);
        if (d > tighter * joints[j].velocity * dt * (1 + 1e-12))
          fuzzing::Finding("row " + std::to_string(index) + ": " + names[j] + " moves faster than its velocity limit");
        path[joints[j].robot] += d * joints[j].reach_m;
      }
      for (std::size_t r = 0; r < path.size(); ++r)
        if (path[r] > tighter * budget.robots[r].speed_mps * dt * (1 + 1e-12))
          fuzzing::Finding("row " + std::to_string(index) + ": robot " + scene.robots[r].name + " moves faster than its speed bound");
    }
    trace += Row(t, q);
    rows.push_back(q);
    ++index;
  });
  if (!stats) {
    fuzzing::CheckLocated(stats.error().message, "fuzz.csv");
    return 0;
  }
  if (stats.value().rows != kCycles || index != kCycles)
    fuzzing::Finding("asked for " + std::to_string(kCycles) + " cycles, made " + std::to_string(stats.value().rows));
  if (stats.value().waypoints < 1) fuzzing::Finding("a trace from no waypoint");

  // The trace as written reads back bit for bit, and writes again the same.
  auto m = Monitor::Create(scene);
  if (!m) fuzzing::Finding("the fixed scene has no monitor: " + m.error().message);
  auto back = ParseTrace(trace, "trace.csv", m.value().JointNames(), m.value().MovableObjects());
  if (!back) fuzzing::Finding("the written trace does not read back: " + back.error().message);
  if (back.value().rows() != rows.size()) fuzzing::Finding("the written trace reads back with another number of rows");
  std::string again = "time_s";
  for (const auto& n : names) again += "," + n;
  again += "\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (back.value().joints[i] != rows[i]) fuzzing::Finding("row " + std::to_string(i) + " reads back with other values");
    again += Row(back.value().time_s[i], back.value().joints[i]);
  }
  if (again != trace) fuzzing::Finding("the trace written, read and written again is not the same text");
  return 0;
}
