// Generators for geometry properties. Coordinates lie on a dyadic grid (k/64 m)
// so that every generated value is exact in double and in an exact oracle.
#pragma once

#include <rapidcheck.h>

#include <ostream>

#include "octoguard/core/geometry.h"

namespace octoguard {

inline void showValue(const Primitive& p, std::ostream& os) {
  os.precision(17);
  os << ToString(p.kind) << "{a=(" << p.a.transpose() << ") b=(" << p.b.transpose() << ") half=("
     << p.half.transpose() << ") r=" << p.radius << " R=[" << p.R.row(0) << "; " << p.R.row(1) << "; "
     << p.R.row(2) << "]}";
}

inline void showValue(const Cell& c, std::ostream& os) {
  os.precision(17);
  os << "Cell{lo=(" << c.lo.transpose() << ") edge=" << c.edge << "}";
}

namespace gen {

/// An integer uniform in [lo, hi), whatever rapidcheck's size (its inRange
/// scales the range with size, which biases small runs towards lo).
inline rc::Gen<int> Uniform(int lo, int hi) { return rc::gen::resize(100, rc::gen::inRange(lo, hi)); }

/// A dyadic value k/64, uniform in [lo, hi]; shrinks towards 0 when 0 is in range.
inline rc::Gen<double> Dyadic(double lo, double hi) {
  const int klo = static_cast<int>(lo * 64), khi = static_cast<int>(hi * 64);
  if (klo >= 0) return rc::gen::map(Uniform(klo, khi + 1), [](int k) { return k / 64.0; });
  return rc::gen::exec([klo, khi] {
    const bool neg = *rc::gen::resize(100, rc::gen::inRange(0, khi - klo + 1)) < -klo;
    const int mag = neg ? *Uniform(0, -klo + 1) : *Uniform(0, khi + 1);
    return (neg ? -mag : mag) / 64.0;
  });
}

inline rc::Gen<Vec3> Point(double extent) {
  return rc::gen::map(rc::gen::tuple(Dyadic(-extent, extent), Dyadic(-extent, extent), Dyadic(-extent, extent)),
                      [](const std::tuple<double, double, double>& t) {
                        return Vec3(std::get<0>(t), std::get<1>(t), std::get<2>(t));
                      });
}

/// A rotation from a random quaternion (an axis-aligned one a quarter of the time,
/// which exercises the parallel and touching cases).
inline rc::Gen<Mat3> Rotation() {
  return rc::gen::exec([] {
    if (*Uniform(0, 4) == 0) {
      const int k = *Uniform(0, 4);
      return Eigen::AngleAxisd(k * M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
    }
    Eigen::Quaterniond q(*Uniform(-64, 65), *Uniform(-64, 65), *Uniform(-64, 65),
                         *Uniform(-64, 65));
    if (q.norm() == 0) return Mat3::Identity().eval();
    q.normalize();
    return q.toRotationMatrix();
  });
}

/// Any primitive kind, within `extent` of the origin; sizes up to `size`.
/// Zero radii, zero lengths and zero half-extents occur on purpose.
inline rc::Gen<Primitive> AnyPrimitive(double extent = 1.0, double size = 0.5) {
  return rc::gen::exec([extent, size] {
    const int kind = *Uniform(0, 3);
    const Vec3 c = *Point(extent);
    const double r = *Uniform(0, 4) == 0 ? 0.0 : *Dyadic(0, size * 0.5);
    if (kind == 0) return Primitive::Sphere(c, r).value();
    if (kind == 1) {
      const Vec3 d = *Uniform(0, 8) == 0 ? Vec3::Zero().eval() : *Point(size * 2);
      return Primitive::Capsule(c, c + d, r).value();
    }
    Vec3 h = *Point(size).as("half");
    h = h.cwiseAbs();
    const double rb = *Uniform(0, 2) == 0 ? 0.0 : r;
    return Primitive::Box(c, *Rotation(), h, rb).value();
  });
}

/// The same primitive translated so that its centre (start) is at `at`.
inline Primitive TranslatedTo(Primitive p, const Vec3& at) {
  const Vec3 t = at - p.a;
  p.a += t;
  p.b += t;
  return p;
}

/// Two primitives whose reference points are at most `spread` apart on each
/// axis: close often enough that overlapping and apart cases both occur.
inline rc::Gen<std::pair<Primitive, Primitive>> NearPair(double spread) {
  return rc::gen::exec([spread] {
    const Primitive a = *AnyPrimitive();
    const Primitive b = TranslatedTo(*AnyPrimitive(), a.a + *Point(spread));
    return std::make_pair(a, b);
  });
}

/// A dyadic cell (edge 2^-k m, lo on its own grid) at or next to the cell
/// holding `p`'s reference point.
inline rc::Gen<Cell> CellNear(const Vec3& p) {
  return rc::gen::exec([p] {
    const int k = *Uniform(0, 4);
    const double edge = std::ldexp(1.0, -k);
    Vec3 lo;
    for (int i = 0; i < 3; ++i) lo[i] = (std::floor(p[i] / edge) + *rc::gen::element(-1, 0, 0, 1)) * edge;
    return Cell{lo, edge};
  });
}

}  // namespace gen
}  // namespace octoguard
