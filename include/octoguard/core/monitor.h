// The safety monitor (the paper's system): each cycle takes the robots' joint
// positions (and the poses of movable objects), runs forward kinematics,
// updates the index and reports every imminent collision, speed-bound
// violation and input fault.
//
// Contracts:
//   M1  Step is noexcept and allocates nothing (after Create), even in the
//       cycle with the most events (every pair imminent, every primitive too
//       fast and outside the cube), given at most one ObjectPose per object.
//   M2  Deterministic: identical inputs give identical reports, byte for byte.
//   M3  An input fault (NaN, a joint beyond its limits, a time step far from
//       the cycle) is reported as loudly as a collision and never corrupts the
//       index: a robot with a non-finite joint keeps its last pose.
//   M4  Cycle 0 (the first Step) places everything; it performs no speed
//       check (there is no previous sample).
//   M5  Every pose is a rigid motion (IsRigid): Create refuses a robot base,
//       joint origin or object pose that is not, and Step reports an object
//       pose that is not as an input fault and keeps the object's last pose.
//   M6  Given a clock (MonitorOptions::clock), a Step whose own computation
//       takes longer than SafetyBudget::deadline_s ends with a deadline
//       event, reported as loudly as a collision: T_r no longer holds and
//       the caller stops the robot. The event changes nothing else: the
//       index and the cycle's other events are those of an unclocked Step.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "octoguard/core/index.h"
#include "octoguard/core/result.h"
#include "octoguard/core/robot.h"
#include "octoguard/core/scene.h"

namespace octoguard {

enum class MonitorEventKind : std::uint8_t {
  kImminentCollision,  ///< two incompatible primitives within the required clearance
  kSpeedBound,         ///< a primitive moved faster than its robot's speed bound
  kInputFault,         ///< NaN, a joint beyond its limits, a bad time step
  kOutsideWorkspace,   ///< a moving primitive left the workspace cube
  kIndexBudget,        ///< the index reached its resource budget; the check fell back to a complete, slower path
  kDeadline,           ///< the cycle's computation took longer than its deadline (M6): stop the robot
};
const char* ToString(MonitorEventKind k) noexcept;

struct MonitorEvent {
  MonitorEventKind kind = MonitorEventKind::kInputFault;
  int a = -1, b = -1;        ///< primitives (Monitor::PrimitiveName), a < b for collisions
  int joint = -1;            ///< joint (Monitor::JointNames) for joint faults
  double distance_m = 0.0;   ///< collision: estimated distance between the unextended primitives
  double clearance_m = 0.0;  ///< collision: the clearance required (sum of the buffers)
  double value = 0.0;        ///< speed (m/s), joint value, or time step (s)
  double bound = 0.0;        ///< the bound it broke
  const char* detail = "";   ///< a static description
  const char* unit = "";     ///< the unit of value and bound ("m/s", "m", "s", "rad"; "" for a count)
};

struct CycleReport {
  std::uint64_t cycle = 0;
  std::span<const MonitorEvent> events;  ///< valid until the next Step
  Counters counters;
  /// The cycle's computation as the clock measured it (M6); -1 without a clock.
  std::int64_t elapsed_ns = -1;
  [[nodiscard]] bool Any(MonitorEventKind k) const noexcept {
    for (const auto& e : events)
      if (e.kind == k) return true;
    return false;
  }
};

struct ObjectPose {
  int object = -1;             ///< index in the scene's objects
  Pose X_WO = Pose::Identity();
};

/// A monotonic clock passed in by the caller (M6), so that the kernel reads
/// no clock of its own and tests can inject any time they need. now_ns is
/// called twice a cycle, at the start and at the end of Monitor::Step; it
/// must not throw. Without now_ns no deadline is checked.
struct MonitorClock {
  std::int64_t (*now_ns)(void* context) noexcept = nullptr;
  void* context = nullptr;
  [[nodiscard]] bool Set() const noexcept { return now_ns != nullptr; }
};

struct MonitorOptions {
  Strategy strategy = Strategy::kOctree;
  MonitorClock clock;  ///< M6: the deadline check's clock (none: unchecked)
  Optimizations optimizations;
  int grid_cells = 16;  ///< G, for Strategy::kGrid
  /// Test-only, the planted bug of IndexConfig (the octree's update skips
  /// edge and corner neighbours): the negative control of the monitor_motion
  /// fuzz target. Never set in production.
  bool planted_skip_diagonal_neighbours = false;
  /// Test-only, the planted bug of IndexConfig (the restructuring ignores
  /// its allowance): the negative control of the work bound's counting
  /// test. Never set in production.
  bool planted_ignore_allowance = false;
};

/// The default resource budget for a scene of this many primitives
/// (docs/formats.md, "Limits"): nodes 64 per primitive, memberships 256 per
/// primitive, at least 4096 and 16384, at most 2^22 and 2^24.
int DefaultNodeBudget(std::size_t primitives);
int DefaultEntryBudget(std::size_t primitives);

class Monitor {
 public:
  static constexpr double kNoTime = std::numeric_limits<double>::quiet_NaN();

  static Result<Monitor> Create(const Scene& scene, const MonitorOptions& options = {});
  Monitor(Monitor&&) noexcept;
  Monitor& operator=(Monitor&&) noexcept;
  ~Monitor();

  /// One cycle. q holds every joint in JointNames() order.
  CycleReport Step(std::span<const double> q, std::span<const ObjectPose> poses = {},
                   double time_s = kNoTime) noexcept;

  /// Attaches a movable object to a link (it keeps its current relative pose)
  /// and makes them compatible; Detach leaves it where it is.
  Result<bool> Attach(const std::string& object, const std::string& robot, const std::string& link);
  Result<bool> Detach(const std::string& object);

  [[nodiscard]] const std::vector<std::string>& JointNames() const noexcept;
  [[nodiscard]] const std::vector<std::string>& PrimitiveNames() const noexcept;
  [[nodiscard]] const std::string& PrimitiveName(int id) const;
  /// Movable objects (name, scene object index), for traces.
  [[nodiscard]] std::vector<std::pair<std::string, int>> MovableObjects() const;
  [[nodiscard]] const SafetyBudget& Budget() const noexcept;
  [[nodiscard]] const Index& index() const noexcept;
  /// The current world-frame shape (unextended) of a primitive.
  [[nodiscard]] const Primitive& ShapeOf(int id) const;
  /// The current pose of a robot's link (robot and link indices of the scene).
  [[nodiscard]] const Pose& LinkPose(int robot, int link) const;

 private:
  CycleReport StepUnclocked(std::span<const double> q, std::span<const ObjectPose> poses, double time_s) noexcept;
  struct Impl;
  explicit Monitor(std::unique_ptr<Impl>);
  std::unique_ptr<Impl> impl_;
};

}  // namespace octoguard
