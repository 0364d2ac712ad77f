// libFuzzer target: a trace for a fixed two-arm scene with a movable object.
// Never a crash; every rejection names the file and line; every accepted row
// has every joint and is replayed by the monitor.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_check.h"
#include "octoguard/core/monitor.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/trace.h"

using namespace octoguard;

namespace {

const char* kScene = R"({"workspace": {"origin_m": [-4, -4, -4], "edge_m": 8}, "timing": {"cycle_s": 0.01},
  "octree": {"node_budget": 256, "entry_budget": 1024},
  "robots": [{"name": "a", "max_speed_mps": 1,
    "links": [{"name": "base"}, {"name": "l1", "primitives": [{"type": "capsule", "a_m": [0, 0, 0], "b_m": [1, 0, 0], "radius_m": 0.05}]}],
    "joints": [{"name": "j1", "type": "revolute", "parent": "base", "child": "l1", "axis": [0, 0, 1], "lower": -3, "upper": 3, "velocity": 1}]},
   {"name": "b", "base": {"xyz_m": [0, 1, 0]}, "max_speed_mps": 1,
    "links": [{"name": "base"}, {"name": "l1", "primitives": [{"type": "sphere", "center_m": [0.5, 0, 0], "radius_m": 0.1}]}],
    "joints": [{"name": "j1", "type": "prismatic", "parent": "base", "child": "l1", "axis": [1, 0, 0], "lower": -1, "upper": 1, "velocity": 1}]}],
  "objects": [{"name": "crate", "movable": true, "shape": {"type": "box", "half_extents_m": [0.1, 0.1, 0.1]}}]})";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Scene scene = ParseScene(kScene, "scene.json").value();
  auto m = Monitor::Create(scene).value();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto reader = TraceReader::FromText(text, "fuzz.csv", m.JointNames(), m.MovableObjects());
  if (!reader) {
    fuzzing::CheckLocated(reader.error().message, "fuzz.csv");
    return 0;
  }
  TraceRow row;
  for (;;) {
    auto more = reader.value().Next(&row);
    if (!more) {
      fuzzing::CheckLocated(more.error().message, "fuzz.csv");
      return 0;
    }
    if (!more.value()) break;
    if (row.joints.size() != m.JointNames().size()) fuzzing::Finding("a row without every joint");
    for (const double v : row.joints)
      if (!std::isfinite(v)) fuzzing::Finding("a non-finite joint value was accepted");
    std::vector<ObjectPose> poses;
    for (std::size_t k = 0; k < row.poses.size(); ++k) {
      const auto& p = row.poses[k];
      poses.push_back({reader.value().object_ids()[k], PoseFromXyzRpy(Vec3(p[0], p[1], p[2]), Vec3(p[3], p[4], p[5]))});
    }
    (void)m.Step(row.joints, poses, reader.value().has_time() ? row.time_s : Monitor::kNoTime);
  }
  // The whole-trace reader agrees with the streaming one.
  auto whole = ParseTrace(text, "fuzz.csv", m.JointNames(), m.MovableObjects());
  if (whole && whole.value().rows() != reader.value().rows()) fuzzing::Finding("ParseTrace and TraceReader disagree on the rows");
  return 0;
}
