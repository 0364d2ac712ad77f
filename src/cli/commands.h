// Subcommands of the octoguard command line. Each returns the process exit
// code: 0 clean, 1 an imminent collision or a fault was seen (run) or a check
// failed, 2 bad usage or bad input (with a message on stderr).
#pragma once

#include <string>

namespace octoguard::cli {

int RunSelfCheck(bool verbose);

struct RunOptions {
  std::string scene, trace;
  std::string index = "octree";
  std::string format = "text";
  bool stop_at_first = false;
  bool quiet = false;  ///< summary only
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
int RunReproduce(const std::string& case_path, const std::string& shrink_out);

}  // namespace octoguard::cli
