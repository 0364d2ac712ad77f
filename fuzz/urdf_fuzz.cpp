// libFuzzer target: a URDF (the import of octoguard::urdf). Never a crash, a
// hang or unbounded memory; every rejection names the file first; a robot
// that imports is written as a scene file that the scene reader reads back
// to the same robot (forward kinematics equal to 1e-9 m), and a monitor over
// it steps and keeps its invariants. Mesh files are resolved as for any URDF
// (relative to the working folder): the corpus has none, so meshes exercise
// the resolution and its errors.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_check.h"
#include "octoguard/core/monitor.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/urdf.h"

using namespace octoguard;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1 << 20)) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto imported = ImportUrdfText(text, "fuzz.urdf", {});
  if (!imported) {
    fuzzing::CheckLocated(imported.error().message, "fuzz.urdf");
    return 0;
  }
  const UrdfRobot& u = imported.value();
  Scene s;
  s.source = "fuzz.urdf";
  s.timing.cycle_s = 0.01;
  s.robots.push_back(u.robot);
  s.compatible = u.compatible;
  // What the importer accepts, the scene writer writes and the reader reads.
  const std::string written = WriteScene(s);
  auto back = ParseScene(written, "written.json");
  if (!back) fuzzing::Finding("the scene written for an imported robot does not read back: " + back.error().message);
  const RobotSpec& a = s.robots[0];
  const RobotSpec& b = back.value().robots.at(0);
  if (a.links.size() != b.links.size() || a.joints.size() != b.joints.size())
    fuzzing::Finding("the written robot has other links or joints");
  std::vector<double> q(a.joints.size());
  for (std::size_t j = 0; j < q.size(); ++j) {
    const JointSpec& js = a.joints[j];
    q[j] = std::isfinite(js.lower) ? 0.5 * (js.lower + js.upper) : 0.3;
  }
  std::vector<Pose> xa(a.links.size()), xb(b.links.size());
  Forward(a, q, xa);
  Forward(b, q, xb);
  for (std::size_t l = 0; l < xa.size(); ++l)
    if ((xa[l].matrix() - xb[l].matrix()).cwiseAbs().maxCoeff() > 1e-9)
      fuzzing::Finding("the written robot's forward kinematics differ at link " + a.links[l].name);
  if (back.value().compatible != s.compatible) fuzzing::Finding("the written compatible pairs differ");
  // A monitor over it (a scene may still be refused, with a located message).
  auto m = Monitor::Create(s);
  if (!m) {
    fuzzing::CheckLocated(m.error().message, "fuzz.urdf");
    return 0;
  }
  for (int k = 0; k < 3; ++k) {
    for (std::size_t j = 0; j < q.size(); ++j) q[j] += 0.001 * k;
    (void)m.value().Step(q, {}, s.timing.cycle_s * k);
  }
  std::string why;
  if (!m.value().index().Validate(&why)) fuzzing::Finding("the index's invariants fail: " + why);
  return 0;
}
