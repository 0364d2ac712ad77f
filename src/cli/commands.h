// Subcommands of the octoguard command line. Each returns the process exit
// code: 0 clean, 1 an imminent collision or a fault was seen (run) or a check
// failed, 2 bad usage or bad input (with a message on stderr).
#pragma once

#include <string>
#include <vector>

#include "octoguard/core/monitor.h"
#include "octoguard/io/trace.h"

namespace octoguard::cli {

/// Writes the file whole (to a temporary name, then renamed): no half-written
/// file is left; false on any failure.
bool WriteWhole(const std::string& path, const std::string& text);

/// The movable objects' poses of a trace row (resized; no allocation once sized).
void PosesOfRow(const TraceReader& t, const TraceRow& row, std::vector<ObjectPose>* poses);

int RunSelfCheck(bool verbose);

struct RunOptions {
  std::string scene, trace;
  std::string index = "octree";
  std::string format = "text";
  bool stop_at_first = false;
  bool quiet = false;  ///< summary only
  std::string pictures;  ///< a folder: an SVG of the first cycle of each new imminent pair
  std::string clock = "steady";  ///< the deadline check's clock (M6): steady, or none
  std::string view;              ///< an interactive replay page (HTML) of the run
  bool view_only = false;        ///< `octoguard view`: the page, a line, exit 0
};
int RunTrace(const RunOptions& o);

struct InterpolateOptions {
  std::string scene, waypoints, out;
  int cycles = 0;  ///< pad or cut to this many rows (0: as many as the motion takes)
};
int RunInterpolate(const InterpolateOptions& o);

struct CheckOptions {
  std::string scene;
  int samples = 1000;
  unsigned long long seed = 1;
};
/// Checks a scene: overlaps in the home pose, pairs that always collide.
int RunCheck(const CheckOptions& o);

/// Replays a case file with the core and the exact oracle side by side;
/// with `shrink_out`, minimizes it and writes the smaller case.
struct ImportOptions {
  std::string urdf, srdf, out, name, prefix;
  std::vector<std::string> packages;  ///< NAME=DIR
  std::vector<std::string> joint_velocity;  ///< NAME=V (rad/s or m/s)
  double max_speed_mps = 0.0;  ///< the robot's speed bound (0: derived)
  double fit_slack_m = 0.01;   ///< UrdfOptions::fit_slack_m
  int fit_max_primitives = 1;  ///< UrdfOptions::fit_max_primitives
  double cycle_s = 0.01;
};
/// Writes the scene equivalent to a robot entry {"urdf": ...} (ImportUrdf).
int RunImport(const ImportOptions& o);

int RunReproduce(const std::string& case_path, const std::string& shrink_out, const std::string& picture,
                 const std::string& view);

struct BudgetOptions {
  std::string scene, trace;
  int cycles = 2000;  ///< the calibration sweep's length (without a trace)
  int rounds = 5;     ///< each cycle's fastest round is kept
};
/// The work bound of one cycle, this machine's cost per work unit, and the
/// compute budget they imply (docs/safety-buffer.md).
int RunBudget(const BudgetOptions& o);

struct RenderOptions {
  std::string scene, trace, out;
  long cycle = -1;          ///< -1: the first imminent collision (or the last row)
  bool octree = false;
  std::vector<std::string> pair;  ///< two primitive names
};
/// An SVG picture of the workspace at a cycle.
int RunRender(const RenderOptions& o);

}  // namespace octoguard::cli
