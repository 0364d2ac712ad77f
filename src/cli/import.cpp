// `octoguard import URDF [--srdf FILE] [--package NAME=DIR]... -o SCENE`:
// writes the scene that a robot entry {"urdf": ...} in a scene file reads to
// (the same ImportUrdf), with the robot written out link by link, and prints
// what was approximated: each mesh's primitive and its slack.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <vector>

#include "commands.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/urdf.h"

namespace octoguard::cli {
namespace {

int Fail(const std::string& m) {
  std::fprintf(stderr, "octoguard: %s\n", m.c_str());
  return 2;
}

}  // namespace

int RunImport(const ImportOptions& o) {
  UrdfOptions u;
  u.robot_name = o.name;
  u.prefix = o.prefix;
  u.srdf = o.srdf;
  for (const std::string& p : o.packages) {
    const std::size_t eq = p.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == p.size())
      return Fail("--package \"" + p + "\": expected NAME=DIR, e.g. --package drake=../drake");
    u.packages.emplace_back(p.substr(0, eq), p.substr(eq + 1));
  }
  for (const std::string& p : o.joint_velocity) {
    const std::size_t eq = p.find('=');
    double v = 0;
    const std::string value = eq == std::string::npos ? "" : p.substr(eq + 1);
    char* end = nullptr;
    if (!value.empty()) v = std::strtod(value.c_str(), &end);
    if (eq == std::string::npos || eq == 0 || value.empty() || end != value.c_str() + value.size() || !(v > 0) ||
        !std::isfinite(v))
      return Fail("--joint-velocity \"" + p + "\": expected NAME=V with V a positive number in rad/s or m/s, e.g. "
                  "--joint-velocity head_pan=2.0");
    u.joint_velocity.emplace_back(p.substr(0, eq), v);
  }
  u.max_speed_mps = o.max_speed_mps;
  u.fit_slack_m = o.fit_slack_m;
  u.fit_max_primitives = o.fit_max_primitives;
  auto imported = ImportUrdf(o.urdf, u);
  if (!imported) return Fail(imported.error().message);
  const UrdfRobot& r = imported.value();
  Scene s = SceneOfUrdf(r, o.cycle_s);
  s.source = o.out;
  std::size_t prims = 0;
  for (const LinkSpec& l : r.robot.links) prims += l.primitives.size();
  std::printf("import %s: robot \"%s\", %zu links (fixed joints merged), %zu joints, %zu primitives, %zu compatible pairs\n",
              o.urdf.c_str(), r.robot.name.c_str(), r.robot.links.size(), r.robot.joints.size(), prims, r.compatible.size());
  for (const MeshFit& f : r.fits) {
    const MeshPart& first = f.parts.front();
    if (f.parts.size() == 1)
      std::printf("  mesh %s: %zu vertices -> %s %s", f.file.c_str(), f.vertices, first.shape, first.primitive.c_str());
    else
      std::printf("  mesh %s: %zu vertices -> %zu primitives %s .. %s", f.file.c_str(), f.vertices, f.parts.size(),
                  first.primitive.c_str(), f.parts.back().primitive.c_str());
    std::printf(", volume %.6g m^3, slack %.4f m", f.volume_m3, f.slack_m);
    if (!f.met)
      std::printf(" (over the target %.4f m within %d primitives)", f.target_m, f.max_parts);
    std::printf("\n");
  }
  for (const std::string& n : r.notes) std::printf("  note: %s\n", n.c_str());
  // Written whole to a temporary name, then renamed: no half-written scene.
  if (!WriteWhole(o.out, WriteScene(s))) return Fail(o.out + ": cannot write the file");
  std::printf("written to %s (workspace %g m cube; timing.cycle_s %g s: set the timing of your cell)\n", o.out.c_str(), s.edge_m,
              o.cycle_s);
  return 0;
}

}  // namespace octoguard::cli
