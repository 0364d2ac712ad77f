// The scene a monitor watches (robots, objects, timing; SI units) and the
// safety buffer and minimum node edge derived from speed and latency
// (docs/safety-buffer.md). Kernel: no file format here; the scene file
// reader is octoguard/io/scene_file.h (target octoguard::io).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "octoguard/core/geometry.h"
#include "octoguard/core/result.h"
#include "octoguard/core/robot.h"

namespace octoguard {

/// The loop's timing (ISO/TS 15066 speed-and-separation terms, robot side).
struct Timing {
  double cycle_s = 0.03;                  ///< monitor cycle (sampling period)
  double latency_s = 0.0;                 ///< controller -> monitor delay of a sample
  double stop_issue_s = 0.0;              ///< monitor decision -> stop command at the robot
  /// The declared compute budget of one cycle: the most time Monitor::Step
  /// may take from a sample's arrival to its report. Counted in T_r; a cycle
  /// that takes longer raises a deadline event (docs/safety-buffer.md,
  /// "The compute budget"). 0: not declared, T_r then assumes an instant
  /// check and the deadline is the cycle itself. At most cycle_s.
  double compute_budget_s = 0.0;
  double braking_s = 0.0;                 ///< stop command -> standstill (stopping time T_s)
  double position_uncertainty_m = 0.0;    ///< Z_r: error of the modelled position
  double time_tolerance = 0.5;            ///< a time step off the cycle by more than this share is a fault
};

struct SceneObject {
  std::string name;
  Primitive shape_O;          ///< in the object's own frame
  Pose X_WO = Pose::Identity();
  bool movable = false;       ///< moved by the input or attachable: indexed as moving
  double max_speed_mps = 0.0; ///< movable objects: speed bound (0: the robots' largest)
};

struct Attachment {
  std::string object, robot, link;
};

struct Scene {
  std::string source;  ///< file name, for messages
  Vec3 origin_m = Vec3::Constant(-4);
  double edge_m = 8.0;
  int split_threshold = 10;
  std::optional<double> min_edge_m;  ///< fixed by hand; else derived
  std::optional<double> buffer_m;    ///< fixed by hand; else derived
  int node_budget = 0;               ///< octree.node_budget (0: the default, docs/formats.md)
  int entry_budget = 0;              ///< octree.entry_budget (0: the default)
  /// The file line of each field the user set, by its JSON path (for
  /// messages about values derived from it); 0 when absent.
  std::vector<std::pair<std::string, int>> lines;
  [[nodiscard]] int LineOf(std::string_view path) const {
    for (const auto& [p, l] : lines)
      if (p == path) return l;
    return 0;
  }
  Timing timing;
  std::vector<RobotSpec> robots;
  std::vector<SceneObject> objects;
  std::vector<Attachment> attachments;
  std::vector<std::pair<std::string, std::string>> compatible;  ///< primitive names
  /// What the reader approximated or ignored (e.g. a URDF's meshes, mimic
  /// joints), one line each, for the user; no bearing on the monitor.
  std::vector<std::string> notes;
};

/// The derived quantities of docs/safety-buffer.md, with each term.
struct SafetyBudget {
  struct PerRobot {
    std::string name;
    double speed_mps = 0;         ///< v_r (given or derived)
    double derived_speed_mps = 0; ///< from joint velocity limits (K2); 0 when a joint has none (the robot's bound is used)
    double reaction_m = 0;        ///< S_r = v_r * T_r, T_r = latency + cycle + compute budget + stop issue
    double stopping_m = 0;        ///< S_s = v_r * braking time
    double uncertainty_m = 0;     ///< Z_r
    double buffer_m = 0;          ///< S_r + S_s + Z_r
  };
  std::vector<PerRobot> robots;
  double derived_buffer_m = 0;    ///< the largest per-robot buffer
  double buffer_m = 0;            ///< the buffer in use (derived, or fixed and >= derived)
  double max_step_m = 0;          ///< largest displacement in one cycle
  double speed_min_edge_m = 0;    ///< smallest root/2^k >= max_step_m (or fixed): what completeness needs
  double min_edge_m = 0;          ///< the edge in use: speed_min_edge_m, or coarser to fit the node budget (Monitor)
  double max_speed_mps = 0;       ///< the largest speed bound of anything that moves
  double reaction_s = 0;          ///< T_r = latency + cycle + compute budget + stop issue
  /// The deadline Monitor::Step is held to when it is given a clock: the
  /// declared compute budget, or the cycle when none is declared (the
  /// monitor must at least keep up with its input).
  double deadline_s = 0;
  bool compute_budget_declared = false;  ///< timing.compute_budget_s > 0
};

/// Derives the safety buffer and minimum node edge; an error when a fixed
/// buffer is below the derived one, or a fixed edge below the largest step.
Result<SafetyBudget> DeriveSafetyBudget(const Scene& scene);

/// The most primitives a scene may hold (docs/formats.md, "Limits").
inline constexpr std::size_t kMaxScenePrimitives = 65536;

}  // namespace octoguard
