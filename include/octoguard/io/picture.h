// Pictures of a workspace (SVG; docs/formats.md, "Pictures"): three
// orthographic views (top, front, side) and one oblique view, every primitive
// drawn to scale (an orthographic view of a sphere, capsule or rounded box is
// exactly a disc, a stroked segment with round caps, or a polygon stroked
// with round joins), optionally octree leaves, and the pairs to look at with
// their distance and clearance; a legend and a scale bar.
#pragma once

#include <string>
#include <vector>

#include "octoguard/core/geometry.h"

namespace octoguard {

class Monitor;
struct CycleReport;
struct Scene;

struct PictureShape {
  enum class Role { kStatic, kMoving, kHighlight, kLeaf };  ///< kLeaf: a cell drawn as a shape (outline only)
  std::string name;
  Primitive shape;  ///< world frame, unextended
  Role role = Role::kStatic;
  double extension_m = 0.0;  ///< its safety buffer: drawn as a faint halo around the pair shown
};

struct PicturePair {
  int a = -1, b = -1;          ///< indices into Picture::shapes
  double distance_m = 0.0;     ///< gap between the (unextended) shapes
  double clearance_m = 0.0;    ///< the separation required (sum of the extensions)
  std::string note;            ///< e.g. the exact squared distance
};

struct Picture {
  std::string title, subtitle;
  std::vector<PictureShape> shapes;
  std::vector<Cell> cells;            ///< octree leaves, drawn thin
  std::vector<Cell> marked_cells;     ///< leaves to look at (the pair's), drawn bold
  std::vector<PicturePair> pairs;
  /// The robots' kinematic trees: a segment from each link's parent frame
  /// origin to its own (drawn thin; links without collision geometry show too).
  std::vector<std::pair<Vec3, Vec3>> skeleton;
};

/// The SVG document. Element classes and ids (for tools and tests):
/// g.view#view-top|front|side|oblique, .primitive (.moving, .static,
/// .highlight; data-name), .cell, .marked-cell, g.pair, g#legend, g#scale-bar.
std::string RenderSvg(const Picture& picture);

/// The monitor's world after a cycle: every primitive, the robots'
/// skeletons, the imminent pairs of `report` (or, when pair_a/pair_b name
/// primitives, that pair) highlighted, and with `octree` the leaves that hold
/// a primitive. `scene` is the scene the monitor was made from.
Picture PictureOfMonitor(const Monitor& monitor, const Scene& scene, const CycleReport* report, bool octree, int pair_a = -1,
                         int pair_b = -1);

/// Escapes &, <, >, " and ' for XML text and attributes.
std::string XmlEscape(const std::string& s);

}  // namespace octoguard
