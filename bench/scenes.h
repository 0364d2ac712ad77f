// Scenes and motions the benchmark builds from the paper's workspace: the
// crowded cell (four copies of the paper's pair of arms, 8 arms and 56 moving
// links, with static primitives spread far from the arms or packed near them)
// and the paper's Fig. 5 workspace (the arms, the front table, and primitives
// added near the arms). Deterministic for a given seed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "octoguard/core/scene.h"
#include "octoguard/io/trace.h"

namespace octoguard::bench {

/// Joint samples in the monitor's joint order, one row per cycle, and the
/// time of each row.
struct Motion {
  std::vector<std::vector<double>> q;
  std::vector<double> time_s;
};

Motion FromTrace(const Trace& t);

enum class Placement { kSpread, kPacked };
const char* ToString(Placement p);

/// `pairs` copies (1-4) of the paper's two arms, each pair shifted to its own
/// corner of the workspace, plus `statics` small spheres and boxes: kSpread
/// anywhere in the workspace but at least 0.15 m beyond every arm's reach,
/// kPacked within the arms' reach. No table, floor or pedestal.
Scene CrowdedScene(const Scene& paper, int pairs, int statics, Placement placement, std::uint32_t seed);

/// Each pair of arms replays one paper task (pair k: task k mod 3, started
/// 97 k rows late, holding its last row), `cycles` rows.
Motion CrowdedMotion(const std::vector<Trace>& paper_tasks, int pairs, int cycles);

/// The paper's two arms and front table (15 primitives) and `total - 15`
/// small static spheres and boxes placed near the arms (within their reach,
/// above the floor).
Scene NearArmsScene(const Scene& paper, int total, std::uint32_t seed);

/// Every joint offset by +-amp rad on alternate rows, so that every link
/// changes every cycle (no primitive's pairs can be carried): the cost when
/// every arm moves. 1e-9 rad moves a point 1.9 m out by 2 nm, far inside the
/// speed check's tolerance.
Motion Dithered(const Motion& m, double amp = 1e-9);

/// Every joint of every robot in continuous motion: q_j(t) = A sin(w_j t +
/// phase_j), amplitude A (clamped to the joint's limits), with the joint
/// speeds A w_j split so that sum_j A w_j R_j = speed_fraction * the robot's
/// speed bound (R_j: JointReach), so no point moves faster than that. Starts
/// at q = 0 when phase = 0; `phase` offsets the robots (robot k: k * phase).
Motion AllJointsMoving(const Scene& scene, int cycles, double amplitude_rad, double speed_fraction, double phase);

/// One scene of a seeded family of users' cells: 1-4 arms of 3-7
/// capsule links whose consecutive links overlap at every joint, 5-30 static
/// boxes, capsules and spheres near the arms, a third of them overlapping the
/// one before and some at an arm's base; cycles of 1-10 ms; N = 2, 4 or 10
/// by the seed. The workload on which the old split rule subdivided every
/// overlap to the minimum edge.
Scene OverlapFamilyScene(std::uint32_t seed);

/// `arms` copies of the paper's left arm (7 links) on a square grid 1.6 m
/// apart in a 32 m root: the scaling workload (2 to 64 arms, up to 448
/// moving links).
Scene ScalingScene(const Scene& paper, int arms);

/// The pair offsets CrowdedScene uses (for the text).
std::string CrowdedLayout();

}  // namespace octoguard::bench
