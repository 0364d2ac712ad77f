// `octoguard interpolate SCENE WAYPOINTS -o TRACE`: joint-space linear
// interpolation between waypoints, each segment slow enough that no point of
// any link exceeds its robot's speed bound and no joint its velocity limit.
// The reading and the interpolation are octoguard::io's
// (octoguard/io/waypoints.h); this writes the rows as they are made.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "commands.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/waypoints.h"

namespace octoguard::cli {
namespace {

int Fail(const std::string& message) {
  std::fprintf(stderr, "octoguard: %s\n", message.c_str());
  return 2;
}

}  // namespace

int RunInterpolate(const InterpolateOptions& o) {
  auto scene = LoadScene(o.scene);
  if (!scene) return Fail(scene.error().message);
  const Scene& s = scene.value();
  if (auto budget = DeriveSafetyBudget(s); !budget) return Fail(budget.error().message);
  auto src = LineSource::OpenFile(o.waypoints);
  if (!src) return Fail(src.error().message);
  std::FILE* out = std::fopen(o.out.c_str(), "wb");
  if (!out) return Fail(o.out + ": cannot write the file: " + std::strerror(errno));
  std::fputs("time_s", out);
  for (const auto& n : WaypointJointNames(s)) std::fprintf(out, ",%s", n.c_str());
  std::fputc('\n', out);
  const auto stats = InterpolateWaypoints(s, src.value(), o.waypoints, o.cycles, [out](double t, const std::vector<double>& q) {
    std::fprintf(out, "%.17g", t);
    for (const double v : q) std::fprintf(out, ",%.17g", v);
    std::fputc('\n', out);
  });
  const bool write_failed = std::ferror(out) != 0;
  const int saved = errno;
  if (std::fclose(out) != 0 || write_failed || !stats) {
    std::remove(o.out.c_str());  // nothing half-written is left behind
    if (!stats) return Fail(stats.error().message);
    return Fail(o.out + ": writing the trace failed: " + std::strerror(write_failed ? saved : errno));
  }
  const double dt = s.timing.cycle_s;
  std::printf("interpolate: %ld waypoints -> %ld cycles (%.2f s) in %s\n", stats.value().waypoints, stats.value().rows,
              static_cast<double>(stats.value().rows) * dt, o.out.c_str());
  if (std::fflush(stdout) != 0) return Fail(std::string("writing to standard output failed: ") + std::strerror(errno));
  return 0;
}

}  // namespace octoguard::cli
