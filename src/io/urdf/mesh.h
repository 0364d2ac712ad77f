// Collision meshes for the URDF import: reading (assimp) and the
// conservative primitive fitted to the vertices (see include/octoguard/io/urdf.h).
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "octoguard/core/geometry.h"
#include "octoguard/core/result.h"

namespace octoguard::urdf_detail {

struct Mesh {
  std::vector<Vec3> vertices;               ///< every vertex, node transforms applied (file units)
  std::vector<std::array<int, 3>> triangles;
};

/// OBJ, STL (ASCII or binary), DAE and what else assimp reads. An error when
/// the file is missing, unreadable, or holds no vertex.
Result<Mesh> LoadMesh(const std::string& path);

struct Fit {
  Primitive shape;         ///< contains every vertex (certified: see FitPrimitive)
  const char* kind = "";   ///< "capsule", "box" or "sphere"
  double volume_m3 = 0.0;
};

/// The smallest of several candidate primitives that contain every vertex:
/// capsules on the principal and the frame's axes, boxes on the same axes, a
/// sphere. Each candidate's radius is raised to the kernel's certified upper
/// bound of every vertex's distance to its core, so the exact distance of
/// every vertex is at most the radius. @pre !vertices.empty(), all finite.
Fit FitPrimitive(std::span<const Vec3> vertices);

/// The largest distance from a sampled point of the primitive's surface to
/// the mesh's triangles (to its vertices when it has no triangles).
double Slack(const Primitive& p, std::span<const Vec3> vertices, std::span<const std::array<int, 3>> triangles);

/// One primitive of a mesh's cover and the vertices it holds.
struct Part {
  Fit fit;                   ///< contains every vertex of `vertices` (certified, as FitPrimitive)
  std::vector<int> vertices; ///< indices into Cover::points: the corners of the part's triangles
};

/// A cover of a mesh by at most `max_parts` primitives (docs/formats.md,
/// "Fits within a slack target"). The triangles are split into parts, each
/// held whole by its own primitive (so the union holds every triangle, and
/// every vertex); the part with the largest slack is split in two across one
/// of its principal axes, at the split that leaves the least volume, until
/// every part is within `target_m` or `max_parts` is reached.
struct Cover {
  std::vector<Part> parts;
  /// The mesh's vertices, then the points that cut its long triangles (the
  /// parts' vertices index these).
  std::vector<Vec3> points;
  /// The cover's slack: the largest distance from a sampled point of a
  /// part's surface that no other part holds to the mesh's triangles.
  double slack_m = 0.0;
};
/// @pre !vertices.empty(), all finite; max_parts >= 1; triangles index vertices.
Cover FitCover(std::span<const Vec3> vertices, std::span<const std::array<int, 3>> triangles, double target_m,
               int max_parts);

}  // namespace octoguard::urdf_detail
