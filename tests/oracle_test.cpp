// The exact oracle on hand-computed rational answers.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>

#include "octoguard/core/index.h"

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

namespace {

// X7: a mover sweeping through a row of statics under a membership budget
// that cannot hold all its leaves. Returns the number of steps whose pairs
// differ from the exact oracle; counts the steps on the fallback.
int SweepUnderBudget(bool fallback, int entry_budget, int* fallback_steps, int* recovered_steps) {
  IndexConfig c;
  c.origin_m = Vec3(0, 0, 0);
  c.root_edge_m = 8;
  c.min_edge_m = 0.125;
  c.split_threshold = 1;
  c.buffer_m = 0.02;
  c.entry_budget = entry_budget;  // set-up takes 200 memberships; the sweeping capsule needs up to 244 more
  c.budget_fallback = fallback;
  // The split rule without (d): its deep tree around the row is what the
  // budget must refuse (the paying rule keeps the row in a few leaves; the
  // X7 property worlds run both rules).
  c.optimizations.split_must_pay = false;
  auto ix = Index::Create(c).value();
  std::vector<Primitive> shapes;
  std::vector<bool> moving;
  const auto mover_at = [](double y) { return C(Vec3(0.3, y, 4.0), Vec3(7.7, y, 4.0), 0.05); };
  shapes.push_back(mover_at(7.5));
  moving.push_back(true);
  REQUIRE(ix.Add(shapes[0], Mobility::kMoving).ok());
  for (int i = 0; i < 24; ++i) {  // a row of small spheres along x at y = 4
    shapes.push_back(S(0.5 + 0.3 * i, 4.0, 4.0, 0.1));
    moving.push_back(false);
    REQUIRE(ix.Add(shapes.back(), Mobility::kStatic).ok());
  }
  int wrong = 0;
  bool was_on = false;
  for (int t = 0; t < 60; ++t) {
    const double y = 7.5 - 0.1 * t;  // from y = 7.5 down to 1.6: across the row and away
    shapes[0] = mover_at(y);
    const Move mv{0, shapes[0]};
    const StepReport r = ix.Step({&mv, 1});
    std::string why;
    REQUIRE(ix.Validate(&why));
    const bool on = r.counters.fallback_prims > 0;
    *fallback_steps += on;
    if (was_on && !on) ++*recovered_steps;
    was_on = on;
    if (on) CHECK(std::any_of(r.events.begin(), r.events.end(), [](const IndexEvent& e) { return e.kind == EventKind::kBudget; }));
    std::vector<Primitive> ext;
    for (PrimId id = 0; id < ix.NumPrimitives(); ++id) ext.push_back(ix.Shape(id));
    std::unique_ptr<bool[]> mv_flags(new bool[ext.size()]);
    for (std::size_t i = 0; i < ext.size(); ++i) mv_flags[i] = moving[i];
    const auto exact = oracle::ImminentPairs(ext, std::span<const bool>(mv_flags.get(), ext.size()),
                                             [](int, int) { return false; });
    std::vector<std::pair<int, int>> got;
    for (const PairHit& h : r.pairs) got.emplace_back(h.a, h.b);
    // The core may report a pair within its documented band that the oracle
    // calls apart; it may never miss an exact one.
    for (const auto& p : exact)
      if (std::find(got.begin(), got.end(), p) == got.end()) {
        ++wrong;
        break;
      }
  }
  return wrong;
}

}  // namespace

TEST_CASE("X7: on the membership fallback no exact pair is missed, and the index recovers", "[oracle][budget]") {
  int on = 0, recovered = 0;
  for (int budget = 210; budget <= 450; budget += 20) CHECK(SweepUnderBudget(true, budget, &on, &recovered) == 0);
  INFO("steps on the fallback " << on << ", recoveries " << recovered);
  CHECK(on > 0);         // the budget was reached
  CHECK(recovered > 0);  // and left again once the mover moved away
}

TEST_CASE("X7 negative control: with the fallback switched off, exact pairs are missed", "[oracle][budget][negative]") {
  int on = 0, recovered = 0, wrong = 0;
  for (int budget = 210; budget <= 450; budget += 20) wrong += SweepUnderBudget(false, budget, &on, &recovered);
  CHECK(wrong > 0);
  CHECK(on > 0);
}

// oracle::Inside against an axis-aligned box of radius 0 (the octree's
// membership boxes): a sphere, a capsule and a rotated box that fit
// exactly are inside, and one a double's step too wide is not.
TEST_CASE("oracle: Inside an axis-aligned box decides thicker shapes exactly", "[oracle]") {
  const Primitive box = Primitive::Box(Vec3(1, 2, 3), Mat3::Identity(), Vec3(0.5, 0.25, 0.125)).value();
  const double r = 0.125;
  CHECK(oracle::Inside(Primitive::Sphere(Vec3(1, 2, 3.0), r).value(), box));
  CHECK(oracle::Inside(Primitive::Sphere(Vec3(1.375, 2.125, 3.0), r).value(), box));  // touches three faces
  CHECK_FALSE(oracle::Inside(Primitive::Sphere(Vec3(1, 2, 3.0), std::nextafter(r, 1.0)).value(), box));
  CHECK_FALSE(oracle::Inside(Primitive::Sphere(Vec3(std::nextafter(1.375, 2.0), 2, 3), r).value(), box));
  const Primitive cap = Primitive::Capsule(Vec3(0.75, 2, 3), Vec3(1.25, 2, 3), 0.125).value();
  CHECK(oracle::Inside(cap, box));
  CHECK_FALSE(oracle::Inside(Primitive::Capsule(Vec3(0.75, 2, 3), Vec3(1.4, 2, 3), 0.125).value(), box));
  const Mat3 Rz = Eigen::AngleAxisd(0.5, Vec3::UnitZ()).toRotationMatrix();
  CHECK(oracle::Inside(Primitive::Box(Vec3(1, 2, 3), Rz, Vec3(0.1, 0.1, 0.1), 0.01).value(), box));
  CHECK_FALSE(oracle::Inside(Primitive::Box(Vec3(1, 2, 3), Rz, Vec3(0.1, 0.3, 0.1), 0.01).value(), box));
}
