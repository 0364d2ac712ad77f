// libFuzzer target: two primitives, a threshold and a cell from the bytes.
// Checks the conservative guarantees (G2, G3, G6, G7 of geometry.h) against
// the independent reference, and that bad input is rejected, never crashes.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>

#include "octoguard/core/geometry.h"
#include "support/reference_geometry.h"

using namespace octoguard;

namespace {

class Bytes {
 public:
  Bytes(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  std::uint8_t U8() { return i_ < n_ ? d_[i_++] : 0; }
  std::int16_t I16() { return static_cast<std::int16_t>(U8() | (U8() << 8)); }
  double Raw() {
    std::uint64_t bits = 0;
    for (int k = 0; k < 8; ++k) bits |= std::uint64_t(U8()) << (8 * k);
    double x;
    std::memcpy(&x, &bits, sizeof x);
    return x;
  }
  // Mostly dyadic values (exact, near-touching cases), sometimes any double.
  double Value() {
    const std::uint8_t tag = U8();
    if (tag % 8 == 7) return Raw();
    return I16() / 4096.0;  // +-8 m on a 1/4096 m grid
  }
  Vec3 Point() {
    const double x = Value(), y = Value();
    return Vec3(x, y, Value());
  }

 private:
  const std::uint8_t* d_;
  std::size_t n_;
  std::size_t i_ = 0;
};

[[noreturn]] void Fail(const char* what, double x, double y) {
  std::fprintf(stderr, "geometry_fuzz: %s (%.17g vs %.17g)\n", what, x, y);
  std::abort();
}

void Check(bool ok, const char* what, double x = 0, double y = 0) {
  if (!ok) Fail(what, x, y);
}

std::optional<Primitive> MakePrimitive(Bytes& in) {
  const int kind = in.U8() % 3;
  const Vec3 p = in.Point();
  const double r = std::abs(in.Value()) * (in.U8() % 4 == 0 ? 0.0 : 1.0);
  Result<Primitive> res = Error{"unset"};
  if (kind == 0) {
    res = Primitive::Sphere(p, r);
  } else if (kind == 1) {
    res = Primitive::Capsule(p, in.Point(), r);
  } else {
    Vec3 h = in.Point().cwiseAbs();
    for (int j = 0; j < 3; ++j)
      if (in.U8() % 5 == 0) h[j] = 0;  // flat and degenerate boxes
    // Reads sequenced (z, y, x, w: the order GCC gave the committed corpus);
    // the order of a call's arguments is unspecified, and clang's differs.
    const double qz = static_cast<std::int8_t>(in.U8()), qy = static_cast<std::int8_t>(in.U8());
    const double qx = static_cast<std::int8_t>(in.U8()), qw = static_cast<std::int8_t>(in.U8());
    Eigen::Quaterniond q(qw, qx, qy, qz);
    Mat3 R = Mat3::Identity();
    if (q.norm() > 0) R = q.normalized().toRotationMatrix();
    if (in.U8() % 16 == 0) R(0, 0) += 1e-3;  // not a rotation: must be rejected
    res = Primitive::Box(p, R, h, in.U8() % 2 ? 0.0 : r);
  }
  if (!res.ok()) {
    Check(!res.error().message.empty(), "rejection without a message");
    return std::nullopt;
  }
  Check(res.value().IsWellFormed(), "factory accepted a malformed primitive");
  return res.value();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const auto a = MakePrimitive(in);
  const auto b = MakePrimitive(in);
  const double threshold = in.U8() / 64.0;
  const int k = in.U8() % 8;
  const double edge = std::ldexp(1.0, 2 - k);
  const Cell cell{Vec3(in.I16() % 64, in.I16() % 64, in.I16() % 64) * edge, edge};
  if (!a || !b) return 0;

  const DistanceResult r = CoreDistance(*a, *b);
  const DistanceResult s = CoreDistance(*b, *a);
  const double scale = a->a.cwiseAbs().sum() + a->b.cwiseAbs().sum() + b->a.cwiseAbs().sum() +
                       b->b.cwiseAbs().sum() + a->half.sum() + b->half.sum() + 1.0;
  const double tol = 256.0 * kUnitRoundoff * scale;

  // G3: ordered, finite interval; G1: symmetric.
  Check(std::isfinite(r.distance) && std::isfinite(r.lower) && std::isfinite(r.upper), "non-finite result");
  Check(0.0 <= r.lower && r.lower <= r.distance && r.distance <= r.upper, "interval out of order", r.lower,
        r.upper);
  Check(r.distance == s.distance && r.lower == s.lower, "asymmetric", r.distance, s.distance);
  // Witnesses lie on their cores.
  Check(reference::PointToCore(r.p_WA, *a) <= tol, "witness A off its core", reference::PointToCore(r.p_WA, *a), tol);
  Check(reference::PointToCore(r.p_WB, *b) <= tol, "witness B off its core", reference::PointToCore(r.p_WB, *b), tol);

  // G2: the certified lower bound never exceeds a realized distance.
  const reference::Sampled ref = reference::SampledDistance(*a, *b, 33, 5);
  Check(r.lower <= ref.d + tol, "lower bound above a realized distance", r.lower, ref.d);
  Check(r.distance <= ref.d + tol, "estimate worse than samples", r.distance, ref.d);

  // G6: never 'apart' when a realized pair is within the threshold.
  const bool close = MayBeWithin(*a, *b, threshold);
  if (ref.d - a->radius - b->radius <= threshold - tol) Check(close, "predicate missed a close pair", ref.d, threshold);
  if (r.distance - a->radius - b->radius <= threshold - tol) Check(close, "predicate missed its own witness");

  // G7: a primitive that meets the cell is never reported outside.
  const bool meets = MayIntersectCell(*a, cell);
  const reference::Sampled rc = reference::SampledDistance(*a, CellAsBox(cell), 33, 5);
  if (rc.d <= a->radius - tol) Check(meets, "cell test missed a meeting primitive", rc.d, a->radius);
  if (AabbInsideCell(BoundsOf(*a), cell)) Check(meets, "inside but not meeting");
  // The cell test's cheap decisions (ends, balls, separating axes) are
  // certain: an accept is a certain meet, so the certified test accepts too;
  // a reject is a certain miss, so the certified upper bound of the distance
  // exceeds the radius. (Where the certified lower bound is loose, a cheap
  // reject is the more precise answer.)
  const DistanceResult dc = CoreDistance(*a, CellAsBox(cell));
  const bool cheap = MayIntersectCell(*a, cell, false);
  if (cheap) Check(dc.lower <= a->radius * (1.0 + 2.0 * kUnitRoundoff), "cheap cell accept, certified reject", dc.lower, a->radius);
  else Check(dc.upper > a->radius * (1.0 - 2.0 * kUnitRoundoff), "cheap cell reject of a certain meet", dc.upper, a->radius);
  return 0;
}
