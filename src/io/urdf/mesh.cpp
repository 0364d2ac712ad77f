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
#include <span>

namespace octoguard::urdf_detail {
namespace {

void Collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, Mesh* out) {
  const aiMatrix4x4 X = parent * node->mTransformation;
  // assimp's arrays read through spans of their stated sizes: no index to run past an end.
  for (const unsigned mesh_index : std::span(node->mMeshes, node->mNumMeshes)) {
    const aiMesh* m = scene->mMeshes[mesh_index];
    const int base = static_cast<int>(out->vertices.size());
    for (const aiVector3D& p : std::span(m->mVertices, m->mNumVertices)) {
      // The node transform in double: a 4x4 affine map of the file's points.
      Vec3 v;
      v.x() = double(X.a1) * p.x + double(X.a2) * p.y + double(X.a3) * p.z + double(X.a4);
      v.y() = double(X.b1) * p.x + double(X.b2) * p.y + double(X.b3) * p.z + double(X.b4);
      v.z() = double(X.c1) * p.x + double(X.c2) * p.y + double(X.c3) * p.z + double(X.c4);
      out->vertices.push_back(v);
    }
    for (const aiFace& face : std::span(m->mFaces, m->mNumFaces)) {
      if (face.mNumIndices != 3) continue;  // points and lines carry no area; their vertices are kept
      out->triangles.push_back({base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                                base + static_cast<int>(face.mIndices[2])});
    }
  }
  for (const aiNode* child : std::span(node->mChildren, node->mNumChildren)) Collect(scene, child, X, out);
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

// The capsule's core on direction d: on the axis through the centre of the
// smallest circle enclosing the points' projections, the shortest segment
// whose caps of that circle's radius (widened by 1e-9) hold every point.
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
  // The radius is Certified's (out is a fresh primitive, of radius 0).
  return true;
}

double PointSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();  // 0 for a point (or a segment under 1.5e-162 m)
  return l2 > 0 ? (p - (a + std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) * ab)).norm() : (p - a).norm();
}

// Point-triangle distance. The foot of p on the triangle's plane lies in the
// triangle when each edge, turned about the normal n = ab x ac, has p on its
// inner side: the distance is then p's to the plane, |n . ap| / |n|, and
// otherwise the nearest edge's. The normal is rounded by about 1e-16 of
// |ab| |ac|, so the distance to the plane is off by about 1e-16 / sin of
// |ap|, where sin is the sine of the angle at a. (Ericson's barycentric
// regions, Real-Time Collision Detection 5.1.5, divide by |n|^2 instead and
// lose about 1e-16 / sin^2: on slivers of sine 1e-7 they were off by a
// millimetre, of sine 1e-9 by metres.) A triangle whose sine is at most 1e-8
// (a repeated corner, three corners on a line, a sliver) is measured as its
// three edges: each of its points lies within 1e-8 of |ac| of them. So the
// distance is within about 1e-8 of the triangle's size, either way, and no
// division by a zero length or area is made (a repeated corner once gave
// 0/0, a NaN that the minimum over the triangles skipped).
double PointTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const Vec3 n = ab.cross(ac);
  const double area2 = n.squaredNorm();
  if (area2 > 1e-16 * ab.squaredNorm() * ac.squaredNorm()) {
    const Vec3 bc = c - b, bp = p - b, cp = p - c;
    // Inside each edge: a to b, b to c, and c to a (whose direction is -ac).
    const bool inside = n.dot(ab.cross(ap)) >= 0 && n.dot(bc.cross(bp)) >= 0 && n.dot(ac.cross(cp)) <= 0;
    if (inside) return std::abs(n.dot(ap)) / std::sqrt(area2);
  }
  // Outside (or a sliver): the nearest point of the triangle is on an edge,
  // and each edge's distance is exact to a few roundings of its length.
  return std::min({PointSegment(p, a, b), PointSegment(p, b, c), PointSegment(p, c, a)});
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

// The primitive's surface, sampled: a sphere's and each cap's by a
// Fibonacci lattice, a capsule's side by rings, a box's faces by grids.
std::vector<Vec3> SurfaceSamples(const Primitive& p) {
  std::vector<Vec3> s;
  static const std::vector<Vec3> dirs = SpherePoints(600);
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
  return s;
}

// The distance from a point to a mesh's triangles (to its vertices when it
// has none): a bounding-box tree over the triangles, searched nearest child
// first; a subtree whose box is no nearer than the best so far is skipped,
// so the result is the minimum over every triangle.
class MeshDistance {
 public:
  MeshDistance(std::span<const Vec3> v, std::span<const std::array<int, 3>> tri) : v_(v), tri_(tri.begin(), tri.end()) {
    if (tri_.empty())
      for (std::size_t i = 0; i < v.size(); ++i) tri_.push_back({int(i), int(i), int(i)});
    Build(0, static_cast<int>(tri_.size()));
  }

  double operator()(const Vec3& x) const {
    double best = INFINITY;
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (BoxDistance(n, x) >= best) continue;
      if (n.left < 0) {
        for (int t = n.begin; t < n.end; ++t)
          best = std::min(best, PointTriangle(x, v_[tri_[t][0]], v_[tri_[t][1]], v_[tri_[t][2]]));
        continue;
      }
      const bool left_first = BoxDistance(nodes_[n.left], x) <= BoxDistance(nodes_[n.right], x);
      stack[top++] = left_first ? n.right : n.left;
      stack[top++] = left_first ? n.left : n.right;
    }
    return best;
  }

 private:
  struct Node {
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    int left = -1, right = -1, begin = 0, end = 0;
  };

  static double BoxDistance(const Node& n, const Vec3& x) {
    return (n.lo - x).cwiseMax(x - n.hi).cwiseMax(0.0).norm();
  }

  int Build(int begin, int end) {
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back({});
    Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
    for (int t = begin; t < end; ++t)
      for (int k = 0; k < 3; ++k) {
        lo = lo.cwiseMin(v_[tri_[t][k]]);
        hi = hi.cwiseMax(v_[tri_[t][k]]);
      }
    nodes_[id].lo = lo;
    nodes_[id].hi = hi;
    nodes_[id].begin = begin;
    nodes_[id].end = end;
    if (end - begin <= 8) return id;
    // Median split on the widest axis of the box (depth <= log2(n / 8) + 1,
    // far below the stack's 128).
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const auto key = [&](const std::array<int, 3>& t) { return v_[t[0]][axis] + v_[t[1]][axis] + v_[t[2]][axis]; };
    const int mid = begin + (end - begin) / 2;
    std::nth_element(tri_.begin() + begin, tri_.begin() + mid, tri_.begin() + end,
                     [&](const auto& a, const auto& b) { return key(a) < key(b); });
    const int l = Build(begin, mid);
    const int r = Build(mid, end);
    nodes_[id].left = l;
    nodes_[id].right = r;
    return id;
  }

  std::span<const Vec3> v_;
  std::vector<std::array<int, 3>> tri_;
  std::vector<Node> nodes_;
};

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
  const MeshDistance dist(v, tri);
  double worst = 0;
  for (const Vec3& x : SurfaceSamples(p)) worst = std::max(worst, dist(x));
  return worst;
}

namespace {

// Whether a point is inside the mesh: its generalized winding number (the
// triangles' solid angles added, van Oosterom and Strackee) is at least 1/2,
// which also reads a triangle soup or a mesh with small holes.
bool InsideMesh(const Vec3& x, std::span<const Vec3> v, std::span<const std::array<int, 3>> tri) {
  double omega = 0;
  for (const auto& t : tri) {
    const Vec3 a = v[t[0]] - x, b = v[t[1]] - x, c = v[t[2]] - x;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    omega += 2 * std::atan2(num, den);
  }
  return omega >= 2 * M_PI;  // winding number omega / (4 pi) >= 1/2
}

// The cover's slack, part by part: a part's sampled surface points that no
// other part holds and that lie outside the mesh, and their largest distance
// to the mesh (a point inside the mesh reaches beyond nothing).
std::vector<double> PartSlacks(const std::vector<Part>& parts, const MeshDistance& dist, std::span<const Vec3> v,
                               std::span<const std::array<int, 3>> tri) {
  std::vector<double> out(parts.size(), 0.0);
  for (std::size_t i = 0; i < parts.size(); ++i)
    for (const Vec3& x : SurfaceSamples(parts[i].fit.shape)) {
      const double d = dist(x);
      if (d <= out[i]) continue;
      bool held = false;
      for (std::size_t j = 0; j < parts.size() && !held; ++j) {
        if (j == i) continue;
        Primitive pt;
        pt.a = pt.b = x;
        Primitive core = parts[j].fit.shape;
        core.radius = 0;
        held = CoreDistance(pt, core).upper < parts[j].fit.shape.radius - 1e-9;
      }
      if (!held && (parts.size() == 1 || tri.empty() || !InsideMesh(x, v, tri))) out[i] = d;
    }
  return out;
}

// What each part's radius gains beyond its certified fit: a cut triangle's
// midpoints are rounded (by under 1e-14 m within 100 m), and the margin
// holds the true pieces, so the parts hold every triangle whole.
constexpr double kMidpointMargin = 1e-9;

// The unique points of a set of vertex indices (a triangle soup repeats each
// corner): the fit's input, the same shape at a fraction of the cost.
std::vector<Vec3> UniquePoints(std::span<const Vec3> v, const std::vector<int>& idx) {
  std::vector<Vec3> pts;
  pts.reserve(idx.size());
  for (int i : idx) pts.push_back(v[i]);
  std::sort(pts.begin(), pts.end(), [](const Vec3& a, const Vec3& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  return pts;
}

// Elements are triangles, and a vertex no triangle uses is an element alone
// ({i, i, i}); a part is a list of elements, and holds their corners.
// A part of the elements `ids`: their corners, and the fit to `points` (the
// corners' unique points when not given), with kMidpointMargin when a
// triangle was cut.
Part MakePart(std::span<const Vec3> v, const std::vector<std::array<int, 3>>& elems, const std::vector<int>& ids, bool cut,
              std::span<const Vec3> points = {}) {
  Part part;
  for (int e : ids)
    for (int k = 0; k < 3; ++k) part.vertices.push_back(elems[e][k]);
  std::sort(part.vertices.begin(), part.vertices.end());
  part.vertices.erase(std::unique(part.vertices.begin(), part.vertices.end()), part.vertices.end());
  part.fit = points.empty() ? FitPrimitive(UniquePoints(v, part.vertices)) : FitPrimitive(points);
  if (cut) {
    part.fit.shape.radius += kMidpointMargin;
    part.fit.volume_m3 = Volume(part.fit.shape);
  }
  return part;
}

}  // namespace

Cover FitCover(std::span<const Vec3> mesh_v, std::span<const std::array<int, 3>> tri, double target_m, int max_parts) {
  Cover best;
  // A part holds whole triangles, so a triangle longer than the parts can be
  // is cut first: its longest edge halved until every edge is at most `edge`
  // (twice the target, and no finer than 1/64 of the mesh's extent). The
  // pieces tile the triangle; a midpoint's rounding (under 1e-14 m within
  // 100 m) is covered by each part's radius margin (kMidpointMargin).
  best.points.assign(mesh_v.begin(), mesh_v.end());
  std::vector<Vec3>& v = best.points;
  std::vector<std::array<int, 3>> elems;
  {
    Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
    for (const Vec3& x : mesh_v) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    double edge = std::max(2 * target_m, (hi - lo).norm() / 64);
    if (max_parts > 1) {
      std::vector<std::array<int, 3>> todo(tri.begin(), tri.end());
      while (!todo.empty()) {
        std::array<int, 3> t = todo.back();
        todo.pop_back();
        int k = 0;
        double longest = 0;
        for (int e = 0; e < 3; ++e) {
          const double len = (v[t[(e + 1) % 3]] - v[t[e]]).norm();
          if (len > longest) longest = len, k = e;
        }
        if (longest <= edge || elems.size() + todo.size() > 200000) {
          elems.push_back(t);
          continue;
        }
        const int a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
        v.push_back((v[a] + v[b]) / 2);
        const int m = static_cast<int>(v.size()) - 1;
        todo.push_back({a, m, c});
        todo.push_back({m, b, c});
      }
    } else {
      elems.assign(tri.begin(), tri.end());
    }
    std::vector<char> used(mesh_v.size(), 0);
    for (const auto& t : tri)
      for (int k = 0; k < 3; ++k) used[t[k]] = 1;
    for (std::size_t i = 0; i < mesh_v.size(); ++i)
      if (!used[i]) elems.push_back({int(i), int(i), int(i)});
  }
  std::vector<Vec3> centroid(elems.size());
  for (std::size_t e = 0; e < elems.size(); ++e) centroid[e] = (v[elems[e][0]] + v[elems[e][1]] + v[elems[e][2]]) / 3;
  const MeshDistance dist(mesh_v, tri);

  std::vector<std::vector<int>> groups(1);
  for (std::size_t e = 0; e < elems.size(); ++e) groups[0].push_back(static_cast<int>(e));
  const bool cut = v.size() > mesh_v.size();  // a triangle was cut: the parts gain kMidpointMargin
  // The whole mesh's part is fitted to the vertices as the file lists them
  // (the single fit, bit for bit; a cut point lies in their hull).
  std::vector<Part> parts{MakePart(v, elems, groups[0], cut, mesh_v)};
  std::vector<char> final_part{0};
  double best_slack = INFINITY;
  for (;;) {
    const std::vector<double> slack = PartSlacks(parts, dist, mesh_v, tri);
    const double worst = *std::max_element(slack.begin(), slack.end());
    // The first cover within the target; else the one of least slack (the
    // fewest parts among equals).
    if (worst < best_slack) {
      best_slack = worst;
      best.parts = parts;
      best.slack_m = worst;
    }
    if (worst <= target_m || static_cast<int>(parts.size()) >= max_parts) break;
    // Split the part of most slack that can be split.
    int pick = -1;
    for (std::size_t i = 0; i < parts.size(); ++i)
      if (!final_part[i] && slack[i] > target_m && (pick < 0 || slack[i] > slack[pick])) pick = static_cast<int>(i);
    if (pick < 0) break;
    const std::vector<int>& g = groups[pick];
    if (g.size() < 2) {
      final_part[pick] = 1;
      continue;
    }
    // Candidate planes: across each principal axis of the part's element
    // centroids, at a third, a half and two thirds of its extent.
    Vec3 c = Vec3::Zero();
    for (int e : g) c += centroid[e];
    c /= static_cast<double>(g.size());
    Mat3 cov = Mat3::Zero();
    for (int e : g) cov += (centroid[e] - c) * (centroid[e] - c).transpose();
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);
    double best_cost = INFINITY;
    std::vector<int> best_a, best_b;
    Part part_a, part_b;
    for (int k = 0; k < 3; ++k) {
      const Vec3 axis = eig.eigenvectors().col(k);
      double lo = INFINITY, hi = -INFINITY;
      for (int e : g) {
        lo = std::min(lo, axis.dot(centroid[e]));
        hi = std::max(hi, axis.dot(centroid[e]));
      }
      if (!(hi > lo)) continue;
      for (const double q : {1.0 / 3, 0.5, 2.0 / 3}) {
        const double plane = lo + q * (hi - lo);
        std::vector<int> a, b;
        for (int e : g) (axis.dot(centroid[e]) <= plane ? a : b).push_back(e);
        if (a.empty() || b.empty()) continue;
        Part pa = MakePart(v, elems, a, cut), pb = MakePart(v, elems, b, cut);
        const std::vector<double> two = PartSlacks({pa, pb}, dist, mesh_v, tri);
        const double cost = std::max(two[0], two[1]) + 1e-3 * std::cbrt(pa.fit.volume_m3 + pb.fit.volume_m3);
        if (cost < best_cost) {
          best_cost = cost;
          best_a = std::move(a);
          best_b = std::move(b);
          part_a = std::move(pa);
          part_b = std::move(pb);
        }
      }
    }
    if (best_a.empty()) {  // every centroid at one point: no plane separates them
      final_part[pick] = 1;
      continue;
    }
    groups[pick] = std::move(best_a);
    parts[pick] = std::move(part_a);
    final_part[pick] = 0;
    groups.insert(groups.begin() + pick + 1, std::move(best_b));
    parts.insert(parts.begin() + pick + 1, std::move(part_b));
    final_part.insert(final_part.begin() + pick + 1, 0);
  }
  return best;
}

}  // namespace octoguard::urdf_detail
