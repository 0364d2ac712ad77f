// The structured decoding of the fuzz targets that build worlds from bytes
// (index_ops, monitor_motion). Past the end every read gives 0. Each read
// must be its own statement: the order in which a call's arguments are
// evaluated is unspecified (GCC, which builds the replay, and clang, which
// builds the fuzzer, differ), and an input must decode to one world.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "octoguard/core/geometry.h"

namespace octoguard::fuzzing {

class Bytes {
 public:
  Bytes(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  [[nodiscard]] bool empty() const { return i_ >= n_; }
  std::uint8_t U8() { return i_ < n_ ? d_[i_++] : 0; }
  int Int(int lo, int hi) { return lo + static_cast<int>(U8() % static_cast<unsigned>(hi - lo + 1)); }
  /// A dyadic value in [-range, range] on a 1/256 m grid (two bytes, low first).
  double Coord256(double range) {
    const int v = static_cast<std::int16_t>(U8() | (U8() << 8));
    return std::fmod(v / 256.0, range);
  }
  /// A dyadic value in [-range, range] on a 1/64 m grid (one byte).
  double Coord64(double range) { return std::fmod(static_cast<std::int8_t>(U8()) / 64.0, range); }
  Vec3 Point256(double range) {
    const double x = Coord256(range), y = Coord256(range);
    return Vec3(x, y, Coord256(range));
  }

 private:
  const std::uint8_t* d_;
  std::size_t n_, i_ = 0;
};

}  // namespace octoguard::fuzzing
