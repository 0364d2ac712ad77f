// Timing evidence for the compute budget (docs/safety-buffer.md, "The
// compute budget"): a scene's work bound of one cycle (contract X8,
// proofs/work-bound.md) times this machine's measured cost per work unit.
// Used by `octoguard budget` and the benchmark. Reads the steady clock, or
// the clock a caller gives (a test's, to check the model's arithmetic).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "octoguard/core/monitor.h"

namespace octoguard {

/// The work units of a cycle: every counted operation, plus `fixed` (one
/// per joint and per moving primitive: forward kinematics and the input
/// checks, which the bound does not count).
std::uint64_t WorkUnits(const Counters& c, std::uint64_t fixed) noexcept;

/// A calibration of the cost model t <= t0 + c W over a motion.
struct TimingModel {
  std::size_t cycles = 0;            ///< cycles measured (each motion's first left out)
  int rounds = 0;
  std::uint64_t fixed_units = 0;      ///< joints + moving primitives
  double fixed_s = 0;                 ///< t0: the cheapest cycle after the first
  double cost_per_unit_s = 0;         ///< c: the largest (t - t0) / W over the cycles after the first
  double mean_s = 0, worst_s = 0;     ///< measured, after the first cycle (each cycle's fastest round)
  double predicted_step_s = 0;        ///< the largest t0 + c W_bound(step inputs) over the cycles
  double predicted_scene_s = 0;       ///< t0 + c W_bound(SceneWork()): the compute budget it implies
  double predicted_fallback_s = 0;    ///< the same once the budget has been reached (SceneWork(true))
  WorkInputs scene_work;
  WorkBound scene_bound;
  std::int64_t peak_nodes = 0, peak_memberships = 0;  ///< the structure's largest size over the motion
};

/// Runs the motion `rounds` times through fresh monitors of the scene, keeps
/// each cycle's fastest round (an interrupt on a shared machine does not set
/// the cost), and fits the model over the cycles after the first.
TimingModel CalibrateTiming(const Scene& scene, const MonitorOptions& options,
                            const std::vector<std::vector<double>>& rows, int rounds);
/// The same over several motions, each from a fresh monitor (its first
/// cycle, which places everything, left out), fitted as one model.
TimingModel CalibrateTiming(const Scene& scene, const MonitorOptions& options,
                            const std::vector<std::vector<std::vector<double>>>& motions, int rounds);

/// A clock in seconds: CalibrateTiming reads it just before and just after
/// each Monitor::Step, and the difference is that cycle's time.
using TimingClock = std::function<double()>;
/// The steady clock, in seconds (what the overloads above read).
double SteadySeconds();
/// The same as the one above, timed by `clock`.
TimingModel CalibrateTiming(const Scene& scene, const MonitorOptions& options,
                            const std::vector<std::vector<std::vector<double>>>& motions, int rounds,
                            const TimingClock& clock);

/// Every joint sweeping its range (at most one turn) at 90 % of its
/// velocity limit, with a 1 nrad dither so that every link changes every
/// cycle: the calibration motion when no trace is given. Joint k (counted
/// over the robots in order) at cycle t of the scene's cycle dt is
/// clamp(mid + amp sin(w t dt + 0.7 k) + d, lo, hi), with [lo, hi] its
/// limits ([-pi, pi] for an infinite one), mid = (lo + hi) / 2, amp = 0.95
/// min((hi - lo) / 2, pi), w = 0.9 v / amp (0 when amp is 0), v its velocity
/// limit (0.5 when it is not positive and finite), d = -1e-9 at even t and
/// +1e-9 at odd. No rows for cycles <= 0.
std::vector<std::vector<double>> SweepMotion(const Scene& scene, int cycles);

}  // namespace octoguard
