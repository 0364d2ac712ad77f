// URDF and SRDF import (target octoguard::urdf; docs/formats.md, "Robots
// from URDF"). The URDF is read with urdfdom, the SRDF and the line numbers
// with tinyxml2, collision meshes with assimp. The result is a kernel
// RobotSpec (a tree of links with the fixed joints merged) and the pairs that
// never warn; the scene reader (a robot with a "urdf" key) and
// `octoguard import` both call ImportUrdf.
//
// Collision geometry (conservative: every imported primitive contains the
// URDF's shape):
//   sphere, box                -> sphere, box (exact)
//   cylinder (radius r, length l) -> the capsule with the same axis, radius
//                                 and core length l (adds two caps of r)
//   Drake <capsule>            -> capsule (exact)
//   mesh (OBJ, STL, DAE, scaled) -> a cover of up to fit_max_primitives
//                                 primitives: its triangles split into
//                                 parts, each held whole by the smallest of a
//                                 capsule (on each principal axis), a box
//                                 (principal axes and the link's axes) and a
//                                 sphere, its radius raised until the
//                                 kernel's certified distance bound shows
//                                 every vertex of the part inside; parts are
//                                 split until the cover's slack is within
//                                 fit_slack_m (MeshFit).
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "octoguard/core/result.h"
#include "octoguard/core/robot.h"
#include "octoguard/core/scene.h"

namespace octoguard {

struct UrdfOptions {
  std::string robot_name;  ///< the robot's name in the scene (default: the URDF's <robot name>)
  std::string prefix;      ///< prepended to every link and joint name (like a xacro prefix)
  /// package:// roots: package name -> folder.
  std::vector<std::pair<std::string, std::string>> packages;
  std::string srdf;        ///< optional SRDF (MoveIt): its <disable_collisions> add compatible pairs
  Pose X_WB = Pose::Identity();
  double max_speed_mps = 0.0;     ///< 0: derived from the joint velocity limits
  /// Velocity limits given on import (joint name, with or without the
  /// prefix -> rad/s or m/s, finite and positive): they replace the file's,
  /// and give a joint whose file value is absent, 0 or a placeholder (at least
  /// 100 rad/s or 10 m/s) its limit. Each must name a moving joint.
  std::vector<std::pair<std::string, double>> joint_velocity;
  bool keep_mesh_vertices = false;  ///< MeshFit::vertices_L, for tests
  /// The slack a mesh's cover aims at (m, >= 0): a mesh whose one primitive
  /// reaches further beyond it is covered by several.
  double fit_slack_m = 0.01;
  /// The most primitives the meshes of one URDF link are covered by (>= 1;
  /// shared evenly among the link's meshes, at least one each). 1 (the
  /// default) gives the single smallest primitive of each mesh; a cover is
  /// asked for (docs/formats.md, "Fits within a slack target").
  int fit_max_primitives = 1;
};

/// One primitive of a mesh's cover.
struct MeshPart {
  std::string primitive;   ///< the primitive's full name
  const char* shape = "";  ///< "capsule", "box" or "sphere"
  double volume_m3 = 0.0;
  /// Indices into MeshFit::vertices_L of the vertices this primitive holds:
  /// the corners of its part of the triangles (with keep_mesh_vertices).
  std::vector<int> vertices;
};

/// One mesh collision and the primitives that replaced it.
struct MeshFit {
  std::string link;        ///< the URDF link (with the prefix)
  int collision = 0;       ///< index of the <collision> in that link
  std::string file;        ///< the resolved mesh file
  std::vector<MeshPart> parts;  ///< the cover, in order (consecutive parts are neighbours)
  std::size_t vertices = 0;
  double volume_m3 = 0.0;  ///< the parts' volumes added
  /// How far the cover reaches beyond the mesh: the largest distance from a
  /// sampled point of a part's surface that no other part holds to the
  /// mesh's triangles. The cover contains the mesh, so this is the one-sided
  /// Hausdorff distance (as sampled; the true one is at least this).
  double slack_m = 0.0;
  double target_m = 0.0;   ///< the slack aimed at (UrdfOptions::fit_slack_m)
  int max_parts = 1;       ///< the most parts this mesh was allowed
  bool met = true;         ///< slack_m <= target_m
  /// Every vertex in the link frame, then the points that cut its long
  /// triangles (with keep_mesh_vertices; MeshPart::vertices index these).
  std::vector<Vec3> vertices_L;
};

/// Where a URDF link went: fixed joints are merged into their parent.
struct UrdfLinkFrame {
  std::string urdf_link;  ///< the URDF's link name (with the prefix)
  int link = 0;           ///< index in RobotSpec::links
  Pose X_LU = Pose::Identity();  ///< the URDF link's frame in that link's frame
};

struct UrdfRobot {
  RobotSpec robot;
  /// Pairs of primitive names that never warn, beyond the automatic ones
  /// (one link; a link and its parent): SRDF <disable_collisions> and Drake
  /// collision filter groups.
  std::vector<std::pair<std::string, std::string>> compatible;
  std::vector<UrdfLinkFrame> frames;
  std::vector<MeshFit> fits;
  /// What was ignored, approximated or interpreted, one line each (e.g. a
  /// mimic joint, <self_collision_checking>, an SRDF virtual joint).
  std::vector<std::string> notes;
};

/// Reads the URDF (and the SRDF, the meshes). Errors name the file, the
/// element and its line; nothing is half-loaded.
Result<UrdfRobot> ImportUrdf(const std::string& urdf_path, const UrdfOptions& options);

/// The same over the URDF's text; `urdf_path` names it in messages and is
/// where relative mesh paths start (the fuzz target, tools that hold the
/// text already).
Result<UrdfRobot> ImportUrdfText(const std::string& text, const std::string& urdf_path, const UrdfOptions& options);

/// The scene of one imported robot alone, as `octoguard import` writes it:
/// the robot and its compatible pairs, a root cube centred on the world
/// origin holding everything the robot can reach (joint offsets, prismatic
/// travel and each primitive's extent, plus 0.5 m, rounded up to a power of
/// two metres), timing.cycle_s = cycle_s and the other timing at its
/// defaults.
Scene SceneOfUrdf(const UrdfRobot& robot, double cycle_s);

/// A URDF link name as a scene name: '%' -> "%25", '/' (octoguard's
/// separator) -> "%2F"; the identity on names holding neither. UnescapeName
/// reverses it.
std::string EscapeName(std::string_view name);
std::string UnescapeName(std::string_view name);
/// Resolves a URDF file name: package://NAME/rest through `packages`
/// (package:///NAME/rest, an empty package name, as package://NAME/rest),
/// file:///abs, or a path relative to the URDF's folder.
Result<std::string> ResolveUrdfUri(const std::string& uri, const std::string& urdf_path,
                                   const std::vector<std::pair<std::string, std::string>>& packages);

}  // namespace octoguard
