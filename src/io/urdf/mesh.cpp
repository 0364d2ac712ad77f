// Collision meshes: assimp reads them, and a primitive that contains every
// vertex replaces them (docs/formats.md, "Robots from URDF").
#include "mesh.h"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>

namespace octoguard::urdf_detail {
namespace {

void Collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, Mesh* out) {
  const aiMatrix4x4 X = parent * node->mTransformation;
  for (unsigned k = 0; k < node->mNumMeshes; ++k) {
    const aiMesh* m = scene->mMeshes[node->mMeshes[k]];
    const int base = static_cast<int>(out->vertices.size());
    for (unsigned i = 0; i < m->mNumVertices; ++i) {
      const aiVector3D& p = m->mVertices[i];
      // The node transform in double: a 4x4 affine map of the file's points.
      Vec3 v;
      v.x() = double(X.a1) * p.x + double(X.a2) * p.y + double(X.a3) * p.z + double(X.a4);
      v.y() = double(X.b1) * p.x + double(X.b2) * p.y + double(X.b3) * p.z + double(X.b4);
      v.z() = double(X.c1) * p.x + double(X.c2) * p.y + double(X.c3) * p.z + double(X.c4);
      out->vertices.push_back(v);
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no area; their vertices are kept
      out->triangles.push_back({base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                                base + static_cast<int>(face.mIndices[2])});
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) Collect(scene, node->mChildren[c], X, out);
}

// Smallest enclosing circle (Welzl, iterative with a shuffle: expected linear).
struct Circle {
  double x = 0, y = 0, r = 0;
};

bool InCircle(const Circle& c, double x, double y) { return std::hypot(x - c.x, y - c.y) <= c.r * (1 + 1e-12) + 1e-15; }

Circle From2(double ax, double ay, double bx, double by) {
  return {(ax + bx) / 2, (ay + by) / 2, std::hypot(ax - bx, ay - by) / 2};
}

Circle From3(double ax, double ay, double bx, double by, double cx, double cy) {
  const double d = 2 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by));
  if (std::abs(d) < 1e-300) {  // collinear: the widest pair
    Circle c = From2(ax, ay, bx, by);
    for (const Circle& o : {From2(ax, ay, cx, cy), From2(bx, by, cx, cy)})
      if (o.r > c.r) c = o;
    return c;
  }
  const double a2 = ax * ax + ay * ay, b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  const double ux = (a2 * (by - cy) + b2 * (cy - ay) + c2 * (ay - by)) / d;
  const double uy = (a2 * (cx - bx) + b2 * (ax - cx) + c2 * (bx - ax)) / d;
  return {ux, uy, std::hypot(ax - ux, ay - uy)};
}

Circle EnclosingCircle(std::vector<std::pair<double, double>> p) {
  std::mt19937 rng(12345);  // deterministic
  std::shuffle(p.begin(), p.end(), rng);
  Circle c{p[0].first, p[0].second, 0};
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (InCircle(c, p[i].first, p[i].second)) continue;
    c = {p[i].first, p[i].second, 0};
    for (std::size_t j = 0; j < i; ++j) {
      if (InCircle(c, p[j].first, p[j].second)) continue;
      c = From2(p[i].first, p[i].second, p[j].first, p[j].second);
      for (std::size_t k = 0; k < j; ++k)
        if (!InCircle(c, p[k].first, p[k].second))
          c = From3(p[i].first, p[i].second, p[j].first, p[j].second, p[k].first, p[k].second);
    }
  }
  return c;
}

// Raises the radius until the kernel's certified bound shows every vertex
// within it: exact distance <= upper <= radius.
Primitive Certified(Primitive p, std::span<const Vec3> v) {
  double r = p.radius;
  for (const Vec3& x : v) {
    Primitive pt;
    pt.a = pt.b = x;
    r = std::max(r, CoreDistance(pt, p).upper);
  }
  p.radius = r;
  return p;
}

double Volume(const Primitive& p) {
  const double r = p.radius;
  const double sphere = 4.0 / 3.0 * M_PI * r * r * r;
  switch (p.kind) {
    case CoreKind::kPoint: return sphere;
    case CoreKind::kSegment: return M_PI * r * r * (p.b - p.a).norm() + sphere;
    case CoreKind::kBox: {
      const Vec3 e = 2 * p.half;
      return e.prod() + 2 * r * (e.x() * e.y() + e.y() * e.z() + e.x() * e.z()) + M_PI * r * r * e.sum() + sphere;
    }
  }
  return 0;
}

Mat3 RightHanded(Mat3 R) {
  if (R.determinant() < 0) R.col(2) = -R.col(2);
  return R;
}

Primitive BoxOn(const Mat3& R, std::span<const Vec3> v) {
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (const Vec3& x : v) {
    const Vec3 l = R.transpose() * x;
    lo = lo.cwiseMin(l);
    hi = hi.cwiseMax(l);
  }
  Primitive p;
  p.kind = CoreKind::kBox;
  p.R = R;
  p.a = p.b = R * ((lo + hi) / 2);
  p.half = (hi - lo) / 2;
  return p;
}

// The capsule on direction d: the axis through the centre of the smallest
// circle enclosing the points' projections, its radius that circle's, and
// the shortest segment whose caps still hold every point.
bool CapsuleOn(const Vec3& d, const Vec3& c, std::span<const Vec3> v, Primitive* out) {
  Vec3 e1 = d.unitOrthogonal();
  const Vec3 e2 = d.cross(e1);
  std::vector<std::pair<double, double>> q;
  q.reserve(v.size());
  for (const Vec3& x : v) q.emplace_back(e1.dot(x - c), e2.dot(x - c));
  const Circle circ = EnclosingCircle(q);
  const Vec3 base = c + circ.x * e1 + circ.y * e2;
  const double r = circ.r * (1 + 1e-9);
  double s0 = INFINITY, s1 = -INFINITY;
  for (const Vec3& x : v) {
    const Vec3 rel = x - base;
    const double t = d.dot(rel);
    const double perp2 = std::max(0.0, rel.squaredNorm() - t * t);
    const double h = std::sqrt(std::max(0.0, r * r - perp2));
    s1 = std::max(s1, t - h);
    s0 = std::min(s0, t + h);
  }
  if (!(s0 <= s1)) return false;  // shorter than its caps: the sphere candidate covers it
  out->kind = CoreKind::kSegment;
  out->a = base + s0 * d;
  out->b = base + s1 * d;
  out->radius = r;
  return true;
}

// Point-triangle distance (Ericson, Real-Time Collision Detection, 5.1.5).
double PointTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double den = va + vb + vc;
  if (!(std::abs(den) > 0)) return std::min({ap.norm(), bp.norm(), cp.norm()});  // degenerate triangle
  return (p - (a + ab * (vb / den) + ac * (vc / den))).norm();
}

// Points on a unit sphere (Fibonacci lattice).
std::vector<Vec3> SpherePoints(int n) {
  std::vector<Vec3> pts;
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, rr = std::sqrt(1 - z * z), phi = golden * i;
    pts.emplace_back(rr * std::cos(phi), rr * std::sin(phi), z);
  }
  return pts;
}

}  // namespace

Result<Mesh> LoadMesh(const std::string& path) {
  Assimp::Importer importer;
  // Like ROS's mesh loader: a Collada file's up axis is not applied (its
  // <unit> is); the URDF's <origin> places the mesh.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate);
  if (!scene || !scene->mRootNode)
    return Error{path + ": cannot read the mesh: " + std::string(importer.GetErrorString())};
  Mesh m;
  Collect(scene, scene->mRootNode, aiMatrix4x4(), &m);
  if (m.vertices.empty()) return Error{path + ": the mesh holds no vertex"};
  for (const Vec3& v : m.vertices)
    if (!v.allFinite()) return Error{path + ": the mesh holds a vertex that is not a finite number"};
  return m;
}

Fit FitPrimitive(std::span<const Vec3> v) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : v) c += x;
  c /= static_cast<double>(v.size());
  Mat3 cov = Mat3::Zero();
  for (const Vec3& x : v) cov += (x - c) * (x - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);
  const Mat3 pca = RightHanded(eig.eigenvectors());

  std::vector<std::pair<Primitive, const char*>> candidates;
  // Boxes: principal axes, and the frame's own (meshes are often drawn on them).
  // Each also rounded: the core shrunk by a share of its smallest half-extent,
  // the radius then raised to hold every vertex (rounded meshes fit closer).
  for (const Mat3& R : {pca, Mat3(Mat3::Identity())}) {
    const Primitive box = BoxOn(R, v);
    candidates.emplace_back(box, "box");
    for (const double share : {0.25, 0.5, 0.75, 1.0}) {
      Primitive rounded = box;
      const double r = share * box.half.minCoeff();
      rounded.half = (box.half.array() - r).max(0.0).matrix();
      candidates.emplace_back(rounded, "box");
    }
  }
  // Capsules on each of those six directions.
  for (int k = 0; k < 3; ++k)
    for (const Vec3& d : {Vec3(pca.col(k)), Vec3(Vec3::Unit(k))}) {
      Primitive cap;
      if (CapsuleOn(d, c, v, &cap)) candidates.emplace_back(cap, "capsule");
    }
  // A sphere: Badoiu-Clarkson steps towards the farthest point, then the
  // radius that holds them all.
  {
    Vec3 s = c;
    for (int k = 1; k <= 200; ++k) {
      const Vec3* far = &v[0];
      for (const Vec3& x : v)
        if ((x - s).squaredNorm() > (*far - s).squaredNorm()) far = &x;
      s += (*far - s) / (k + 1.0);
    }
    Primitive sp;
    sp.a = sp.b = s;
    candidates.emplace_back(sp, "sphere");
  }
  Fit best;
  best.volume_m3 = INFINITY;
  for (auto& [p, kind] : candidates) {
    const Primitive q = Certified(p, v);
    const double vol = Volume(q);
    if (vol < best.volume_m3) best = {q, kind, vol};
  }
  return best;
}

double Slack(const Primitive& p, std::span<const Vec3> v, std::span<const std::array<int, 3>> tri) {
  // Surface samples of the primitive.
  std::vector<Vec3> s;
  const std::vector<Vec3> dirs = SpherePoints(600);
  if (p.kind == CoreKind::kPoint) {
    for (const Vec3& d : dirs) s.push_back(p.a + p.radius * d);
  } else if (p.kind == CoreKind::kSegment) {
    const Vec3 ax = p.b - p.a;
    const Vec3 u = ax.norm() > 0 ? Vec3(ax.normalized()) : Vec3::UnitZ();
    for (const Vec3& d : dirs) s.push_back((d.dot(u) >= 0 ? p.b : p.a) + p.radius * d);  // the caps
    const Vec3 e1 = u.unitOrthogonal(), e2 = u.cross(e1);
    for (int i = 0; i <= 16; ++i)
      for (int k = 0; k < 32; ++k) {
        const double phi = 2 * M_PI * k / 32;
        s.push_back(p.a + ax * (i / 16.0) + p.radius * (std::cos(phi) * e1 + std::sin(phi) * e2));
      }
  } else {
    for (int f = 0; f < 3; ++f)
      for (int sign : {-1, 1})
        for (int i = 0; i <= 10; ++i)
          for (int j = 0; j <= 10; ++j) {
            Vec3 l;
            const int g = (f + 1) % 3, h = (f + 2) % 3;
            l[f] = sign * (p.half[f] + p.radius);
            l[g] = p.half[g] * (2 * i / 10.0 - 1);
            l[h] = p.half[h] * (2 * j / 10.0 - 1);
            s.push_back(p.a + p.R * l);
          }
  }
  double worst = 0;
  for (const Vec3& x : s) {
    double best = INFINITY;
    if (tri.empty()) {
      for (const Vec3& y : v) best = std::min(best, (x - y).norm());
    } else {
      for (const auto& t : tri) best = std::min(best, PointTriangle(x, v[t[0]], v[t[1]], v[t[2]]));
    }
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace octoguard::urdf_detail
