// Joint-angle trace files (CSV, like the paper's joint-angle files; see
// docs/formats.md): a header naming each column, then one row per cycle.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "octoguard/result.h"

namespace octoguard {

struct Trace {
  std::string source;
  bool has_time = false;
  /// Per row: the joint positions in the monitor's joint order.
  std::vector<std::vector<double>> joints;
  /// Per row: the time stamp (s), if the trace has a time_s column.
  std::vector<double> time_s;
  /// Movable objects whose pose the trace gives: their index in `objects`
  /// of the scene, and per row their pose (x, y, z, roll, pitch, yaw).
  std::vector<int> object_ids;
  std::vector<std::vector<std::array<double, 6>>> object_poses;  // [row][k]
  std::vector<int> line;  ///< file line of each row
  [[nodiscard]] std::size_t rows() const { return joints.size(); }
};

/// Parses a trace for a monitor whose joints are named `joint_names` (e.g.
/// "left/j3") and whose movable objects are named `movable_objects` (with
/// their scene object index). Every joint must have a column.
Result<Trace> ParseTrace(std::string_view text, const std::string& source, const std::vector<std::string>& joint_names,
                         const std::vector<std::pair<std::string, int>>& movable_objects);
Result<Trace> LoadTrace(const std::string& path, const std::vector<std::string>& joint_names,
                        const std::vector<std::pair<std::string, int>>& movable_objects);

}  // namespace octoguard
