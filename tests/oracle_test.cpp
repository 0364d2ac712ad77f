// The exact oracle on hand-computed rational answers.
#include <catch2/catch.hpp>

#include <cmath>

#include "oracle.h"

using namespace octoguard;

namespace {
Primitive S(double x, double y, double z, double r = 0) { return Primitive::Sphere(Vec3(x, y, z), r).value(); }
Primitive C(const Vec3& a, const Vec3& b, double r = 0) { return Primitive::Capsule(a, b, r).value(); }
Primitive B(const Vec3& c, const Vec3& h, const Mat3& R = Mat3::Identity()) { return Primitive::Box(c, R, h).value(); }
}  // namespace

TEST_CASE("oracle: exact squared distances of every pair type", "[oracle]") {
  // CGAL's own Polytope_distance_d example: the cubes [0,1]^3 and [2,3]^3 are sqrt(3) apart.
  CHECK(oracle::CoreSquaredDistance(B(Vec3(0.5, 0.5, 0.5), Vec3::Constant(0.5)), B(Vec3(2.5, 2.5, 2.5), Vec3::Constant(0.5))).approx == 3.0);
  CHECK(oracle::CoreSquaredDistance(S(0, 0, 0), S(3, 4, 0)).approx == 25.0);
  CHECK(oracle::CoreSquaredDistance(S(0, 1, 0), C(Vec3(-1, 0, 0), Vec3(1, 0, 0))).approx == 1.0);
  CHECK(oracle::CoreSquaredDistance(C(Vec3(-1, 0, 0), Vec3(1, 0, 0)), C(Vec3(0, -1, 1), Vec3(0, 1, 1))).approx == 1.0);
  CHECK(oracle::CoreSquaredDistance(C(Vec3(0, 0, 0), Vec3(1, 0, 0)), C(Vec3(2, 1, 0), Vec3(3, 1, 0))).approx == 2.0);
  CHECK(oracle::CoreSquaredDistance(S(2, 2, 2), B(Vec3(0, 0, 0), Vec3(1, 1, 1))).approx == 3.0);
  CHECK(oracle::CoreSquaredDistance(C(Vec3(3, 0, 0), Vec3(0, 3, 0)), B(Vec3(0, 0, 0), Vec3(1, 1, 1))).approx == 0.5);
  CHECK(oracle::CoreSquaredDistance(C(Vec3(-5, 0, 0), Vec3(5, 0, 0)), B(Vec3(0, 0, 0), Vec3(1, 1, 1))).approx == 0.0);
  CHECK(oracle::CoreSquaredDistance(B(Vec3(0, 0, 0), Vec3(5, 0.5, 0.5)), B(Vec3(0, 0, 0), Vec3(0.5, 5, 0.5))).approx == 0.0);
  // Zero-length segment: a point.
  CHECK(oracle::CoreSquaredDistance(C(Vec3(0, 3, 4), Vec3(0, 3, 4)), C(Vec3(0, 0, 0), Vec3(0, 0, 0))).approx == 25.0);
  // Exact text: 1/64 m on a dyadic grid squared is 1/4096.
  CHECK(oracle::CoreSquaredDistance(S(0, 0, 0), S(0.015625, 0, 0)).exact.find("/") != std::string::npos);
  CHECK(oracle::CoreSquaredDistance(S(0, 0, 0), S(0.015625, 0, 0)).approx == 1.0 / 4096);
}

TEST_CASE("oracle: comparisons are exact at the boundary", "[oracle]") {
  // Touching exactly (all values dyadic).
  CHECK(oracle::Within(S(0, 0, 0, 0.5), S(2, 0, 0, 0.5), 1.0));
  CHECK_FALSE(oracle::Within(S(0, 0, 0, 0.5), S(2, 0, 0, 0.5), std::nextafter(1.0, 0.0)));
  CHECK(oracle::CompareCoreDistance(S(0, 0, 0), S(3, 4, 0), 5.0) == 0);
  CHECK(oracle::CompareCoreDistance(S(0, 0, 0), S(3, 4, 0), std::nextafter(5.0, 0.0)) == 1);
  CHECK(oracle::CompareCoreDistance(S(0, 0, 0), S(3, 4, 0), std::nextafter(5.0, 9.0)) == -1);
  // A cell touched exactly, and missed by 2^-40 m.
  const Cell cell{Vec3(0, 0, 0), 1.0};
  CHECK(oracle::MeetsCell(S(1.5, 0.5, 0.5, 0.5), cell));
  CHECK_FALSE(oracle::MeetsCell(S(1.5, 0.5, 0.5, 0.5 - std::ldexp(1.0, -40)), cell));
  // Rotated box: the core's value 3 - sqrt(2) lies within 1e-15 of the exact one.
  const Primitive rb = B(Vec3(0, 0, 0), Vec3(1, 1, 1), Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()).toRotationMatrix());
  CHECK(oracle::CompareCoreDistance(S(3, 0, 0), rb, 3.0 - std::sqrt(2.0) - 1e-15) == 1);
  CHECK(oracle::CompareCoreDistance(S(3, 0, 0), rb, 3.0 - std::sqrt(2.0) + 1e-15) == -1);
}

TEST_CASE("oracle: the imminent pairs of a small world", "[oracle]") {
  const std::vector<Primitive> w{S(0, 0, 0, 0.5), S(0.9, 0, 0, 0.5), S(5, 0, 0, 0.5), S(0, 0.9, 0, 0.5)};
  const bool moving[] = {true, false, true, false};
  const auto pairs = oracle::ImminentPairs(w, moving, [](int a, int b) { return a == 0 && b == 3; });
  REQUIRE(pairs.size() == 1);  // (0, 1); (1, 3) is static-static; (0, 3) compatible
  CHECK(pairs[0] == std::make_pair(0, 1));
}
