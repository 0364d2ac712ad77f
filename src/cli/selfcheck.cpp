// `octoguard selfcheck`: every core pair type on cases with known answers,
// through the same calls the monitor makes. Prints a table and a summary.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "commands.h"
#include "octoguard/core/geometry.h"

namespace octoguard::cli {
namespace {

struct Case {
  std::string name;
  Primitive a, b;
  double expected_m;  // exact core distance
};

Mat3 Rz(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

std::vector<Case> Cases() {
  const auto S = [](Vec3 c, double r) { return Primitive::Sphere(c, r).value(); };
  const auto C = [](Vec3 a, Vec3 b, double r) { return Primitive::Capsule(a, b, r).value(); };
  const auto B = [](Vec3 c, Vec3 h, Mat3 R) { return Primitive::Box(c, R, h).value(); };
  const Vec3 u(1, 1, 1);
  const Mat3 I = Mat3::Identity();
  return {
      {"point-point", S({0, 0, 0}, 0.1), S({3, 4, 0}, 0.1), 5.0},
      {"point-segment", S({0, 1, 0}, 0), C({-1, 0, 0}, {1, 0, 0}, 0), 1.0},
      {"segment-segment crossing", C({-1, 0, 0}, {1, 0, 0}, 0), C({0, -1, 1}, {0, 1, 1}, 0), 1.0},
      {"segment-segment parallel", C({0, 0, 0}, {2, 0, 0}, 0), C({1, 1, 0}, {3, 1, 0}, 0), 1.0},
      {"point-box vertex region", S({2, 2, 2}, 0), B({0, 0, 0}, u, I), std::sqrt(3.0)},
      {"point-box rotated", S({3, 0, 0}, 0), B({0, 0, 0}, u, Rz(M_PI / 4)), 3.0 - std::sqrt(2.0)},
      {"segment-box on a face", C({1, 0, 0}, {3, 0, 0}, 0), B({0, 0, 0}, u, I), 0.0},
      {"segment-box past an edge", C({3, 0, 0}, {0, 3, 0}, 0), B({0, 0, 0}, u, I), 1.0 / std::sqrt(2.0)},
      {"segment-box 10 mm over a face", C({-1, 0, 0.51}, {1, 0, 0.51}, 0.02), B({0, 0, 0}, u * 0.5, I), 0.01},
      {"box-box face to face", B({0, 0, 0}, u, I), B({3, 0.5, 0.25}, u, I), 1.0},
      {"box-box edge to edge", B({0, 0, 0}, u, I), B({2, 2, 0}, u, I), 0.0},
      {"box-box cross", B({0, 0, 0}, {5, 0.5, 0.5}, I), B({0, 0, 0}, {0.5, 5, 0.5}, I), 0.0},
  };
}

}  // namespace

int RunSelfCheck(bool verbose) {
  int failed = 0;
  const auto cases = Cases();
  std::printf("octoguard selfcheck: %zu cases, every core pair type\n", cases.size());
  for (const Case& c : cases) {
    const DistanceResult r = CoreDistance(c.a, c.b);
    const bool sound = r.lower <= c.expected_m && c.expected_m <= r.upper;
    const bool accurate = std::abs(r.distance - c.expected_m) <= 1e-12;
    const bool close = MayBeWithin(c.a, c.b, std::max(0.0, c.expected_m - c.a.radius - c.b.radius));
    const bool ok = sound && accurate && close;
    if (!ok) ++failed;
    if (verbose || !ok) {
      std::printf("  %-32s %s  expected %.12f m  got %.12f m  [%.3e, %.3e]\n", c.name.c_str(), ok ? "ok  " : "FAIL",
                  c.expected_m, r.distance, r.lower - c.expected_m, r.upper - c.expected_m);
    }
  }
  std::printf("selfcheck: %zu passed, %d failed\n", cases.size() - failed, failed);
  return failed == 0 ? 0 : 1;
}

}  // namespace octoguard::cli
