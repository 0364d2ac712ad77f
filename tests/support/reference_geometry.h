// An independent, slow reference for the geometry: plain closed-form
// point-to-core distances and dense samples of a core. Written separately from
// src/core so that the two can be compared (tests, properties, fuzzers).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "octoguard/core/geometry.h"

namespace octoguard::reference {

inline double PointToCore(const Vec3& x, const Primitive& p) {
  switch (p.kind) {
    case CoreKind::kPoint: return (x - p.a).norm();
    case CoreKind::kSegment: {
      const Vec3 d = p.b - p.a;
      double t = d.squaredNorm() > 0 ? (x - p.a).dot(d) / d.squaredNorm() : 0.0;
      t = std::min(1.0, std::max(0.0, t));
      return (x - (p.a + t * d)).norm();
    }
    case CoreKind::kBox: {
      const Vec3 l = p.R.transpose() * (x - p.a);
      Vec3 out;
      for (int i = 0; i < 3; ++i) out[i] = std::max(0.0, std::abs(l[i]) - p.half[i]);
      return out.norm();
    }
  }
  return 0;
}

/// Samples of a core; every core point is within `cover` of a sample.
struct Samples {
  std::vector<Vec3> pts;
  double cover = 0;
};

/// segment_n samples along a segment; box: an m x m grid on each face.
inline Samples SampleCore(const Primitive& p, int segment_n = 257, int m = 13) {
  Samples s;
  if (p.kind == CoreKind::kPoint) {
    s.pts.push_back(p.a);
  } else if (p.kind == CoreKind::kSegment) {
    for (int i = 0; i < segment_n; ++i) s.pts.push_back(p.a + (double(i) / (segment_n - 1)) * (p.b - p.a));
    s.cover = (p.b - p.a).norm() / (2.0 * (segment_n - 1));
  } else {
    for (int f = 0; f < 3; ++f) {
      const int g = (f + 1) % 3, k = (f + 2) % 3;
      for (double side : {-1.0, 1.0}) {
        for (int i = 0; i < m; ++i) {
          for (int j = 0; j < m; ++j) {
            Vec3 u;
            u[f] = side * p.half[f];
            u[g] = (-1.0 + 2.0 * i / (m - 1)) * p.half[g];
            u[k] = (-1.0 + 2.0 * j / (m - 1)) * p.half[k];
            s.pts.push_back(p.a + p.R * u);
          }
        }
      }
    }
    const Vec3 step = 2.0 * p.half / (m - 1);
    s.cover = 0.5 * step.norm();
  }
  return s;
}

/// Sampled distance between two cores: `d` is realized by sample points (so
/// it is >= the exact distance, up to rounding) and exact >= d - cover.
struct Sampled {
  double d;
  double cover;
};

inline Sampled SampledDistance(const Primitive& a, const Primitive& b, int segment_n = 257, int m = 13) {
  const Samples sa = SampleCore(a, segment_n, m), sb = SampleCore(b, segment_n, m);
  double da = std::numeric_limits<double>::infinity(), db = da;
  for (const Vec3& x : sa.pts) da = std::min(da, PointToCore(x, b));
  for (const Vec3& x : sb.pts) db = std::min(db, PointToCore(x, a));
  return da <= db ? Sampled{da, sa.cover} : Sampled{db, sb.cover};
}

}  // namespace octoguard::reference
