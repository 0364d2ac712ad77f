// Waypoint files (docs/formats.md, "Waypoints"): joint positions, one row per
// waypoint, with an optional pause (hold_s), and their interpolation into a
// trace whose every step keeps each joint within its velocity limit and each
// point of each link within its robot's speed bound. Streams: one waypoint
// in memory at a time, each row handed on as it is made.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "octoguard/core/monitor.h"
#include "octoguard/core/result.h"
#include "octoguard/io/trace.h"

namespace octoguard {

/// The longest pause at a waypoint (hold_s), seconds: anything longer is not a pause.
inline constexpr double kMaxHoldS = 86400;

/// Receives the rows of the trace, one call per row: the row's time (its
/// index times the scene's cycle) and the joint positions in the scene's
/// joint order (WaypointJointNames).
using TraceRowSink = std::function<void(double time_s, const std::vector<double>& q)>;

struct InterpolationStats {
  long waypoints = 0;  ///< waypoint rows read
  long rows = 0;       ///< trace rows made
};

/// A joint as the interpolation paces it.
struct WaypointJoint {
  std::string name;  ///< "robot/joint": the column of the waypoint file and of the trace
  double lower = 0, upper = 0;
  double velocity = 0;  ///< its limit, rad/s or m/s
  double reach_m = 0;   ///< how fast a point of the robot moves per unit of joint speed (1 for prismatic)
  int robot = 0;        ///< index in Scene::robots
};

/// The scene's joints in its joint order.
std::vector<WaypointJoint> WaypointJoints(const Scene& s);

/// The joint column names of the scene ("robot/joint"), in its joint order:
/// the waypoint file's columns (with hold_s) and the trace's.
std::vector<std::string> WaypointJointNames(const Scene& s);

/// Reads waypoints from `in`, whose messages name `source` ("source:L: ..."),
/// and hands the trace's rows to `sink`. `cycles` > 0: exactly that many rows
/// (cut, or padded with the last row); 0: as many as the waypoints make. A
/// bad waypoint, a bad header or no waypoint at all is a located error; the
/// rows handed on before it are the caller's to discard.
Result<InterpolationStats> InterpolateWaypoints(const Scene& s, LineSource& in, const std::string& source, long cycles,
                                                const TraceRowSink& sink);

}  // namespace octoguard
