// The false-alarm cost of the fitted collision models (docs/benchmarks.md,
// "False alarms of the fitted models against the meshes"): over the same
// random configurations of each shared robot, the fraction where the fitted
// model reports a self-collision (two incompatible primitives within the
// clearance the monitor requires, MayBeWithin) against the fraction where
// the URDF's own collision geometry comes within that clearance (meshes as
// FCL's OBBRSS mesh BVH, the other shapes as FCL's shapes), for one
// primitive per mesh and for a cover of up to 16 per link; and the cycle
// time of each model over a sweep of every joint within its limits.
//   octoguard_false_alarm [--samples N] [--cycles N] [--stride K] [--quick]   (from the repository root)
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include "octoguard/core/monitor.h"
#include "octoguard/io/json.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/trace.h"
#include "octoguard/io/urdf.h"
#include "urdf/mesh.h"  // src/io: the meshes as read for the fit

using namespace octoguard;

namespace {

struct RobotRow {
  const char* label;
  std::string urdf, srdf;
  std::vector<std::pair<std::string, std::string>> packages;
};

// One piece of the reference geometry: a whole mesh, or a primitive that did
// not come from a mesh (a URDF sphere or box exactly; a cylinder as its
// capsule, the only shape here that is not the URDF's own).
struct Element {
  int link = 0;
  std::string name;  // a primitive of it, for the compatible pairs
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  fcl::Transform3d X_LG = fcl::Transform3d::Identity();
  Vec3 c_L = Vec3::Zero();  // a sphere that holds it, in the link frame
  double r = 0;
};

// A sphere holding a primitive.
void SphereOf(const Primitive& p, Vec3* c, double* r) {
  *c = (p.a + p.b) / 2;
  *r = (p.b - p.a).norm() / 2 + p.radius + (p.kind == CoreKind::kBox ? p.half.norm() : 0.0);
}

// Whether two held spheres are farther apart than the clearance: FCL's
// distance is then not needed (it would be larger still).
bool Apart(const Vec3& ca, double ra, const Vec3& cb, double rb, double clearance) {
  return (ca - cb).norm() - ra - rb > clearance;
}

std::shared_ptr<fcl::CollisionGeometryd> ShapeOf(const Primitive& p, fcl::Transform3d* X_LG) {
  X_LG->setIdentity();
  switch (p.kind) {
    case CoreKind::kPoint:
      X_LG->translation() = p.a;
      return std::make_shared<fcl::Sphered>(p.radius);
    case CoreKind::kSegment: {
      const Vec3 ax = p.b - p.a;
      const double len = ax.norm();
      X_LG->translation() = (p.a + p.b) / 2;
      if (len > 0) X_LG->linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), ax / len).toRotationMatrix();
      return std::make_shared<fcl::Capsuled>(p.radius, len);
    }
    case CoreKind::kBox:
      X_LG->translation() = p.a;
      X_LG->linear() = p.R;
      return std::make_shared<fcl::Boxd>(2 * (p.half + Vec3::Constant(p.radius)));
  }
  return nullptr;
}

struct Model {
  UrdfRobot robot;
  std::vector<const LinkPrimitive*> prims;
  std::vector<int> prim_link;
  std::set<std::pair<std::string, std::string>> compatible;
};

bool Adjacent(const RobotSpec& r, int a, int b) {
  if (a == b) return true;
  for (std::size_t j = 0; j < r.joints.size(); ++j) {
    const int child = static_cast<int>(j) + 1, parent = ParentLink(r, j);
    if ((child == a && parent == b) || (child == b && parent == a)) return true;
  }
  return false;
}

bool Compatible(const Model& m, int la, int lb, const std::string& a, const std::string& b) {
  return Adjacent(m.robot.robot, la, lb) || m.compatible.count({std::min(a, b), std::max(a, b)}) > 0;
}

Model Import(const RobotRow& row, int max_primitives) {
  UrdfOptions o;
  o.packages = row.packages;
  o.srdf = row.srdf;
  o.keep_mesh_vertices = true;
  o.fit_max_primitives = max_primitives;
  auto r = ImportUrdf(row.urdf, o);
  if (!r) {
    std::fprintf(stderr, "false_alarm: %s\n", r.error().message.c_str());
    std::exit(2);
  }
  Model m{std::move(r).value(), {}, {}, {}};
  for (std::size_t l = 0; l < m.robot.robot.links.size(); ++l)
    for (const LinkPrimitive& p : m.robot.robot.links[l].primitives) {
      m.prims.push_back(&p);
      m.prim_link.push_back(static_cast<int>(l));
    }
  for (const auto& c : m.robot.compatible) m.compatible.insert(c);
  return m;
}

int LinkOfPrimitive(const Model& m, const std::string& name) {
  for (std::size_t i = 0; i < m.prims.size(); ++i)
    if (m.prims[i]->name == name) return m.prim_link[i];
  return -1;
}

std::vector<Element> Reference(const Model& m) {
  std::vector<Element> out;
  std::set<std::string> from_mesh;
  for (const MeshFit& f : m.robot.fits) {
    auto mesh = urdf_detail::LoadMesh(f.file);
    if (!mesh) std::exit(2);
    auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    std::vector<Vec3> pts(f.vertices_L.begin(), f.vertices_L.begin() + static_cast<long>(f.vertices));
    std::vector<fcl::Triangle> tris;
    for (const auto& t : mesh.value().triangles) tris.emplace_back(t[0], t[1], t[2]);
    if (tris.empty())
      for (std::size_t i = 0; i < pts.size(); ++i) tris.emplace_back(i, i, i);
    bvh->beginModel();
    bvh->addSubModel(pts, tris);
    bvh->endModel();
    Element e;
    e.link = LinkOfPrimitive(m, f.parts[0].primitive);
    e.name = f.parts[0].primitive;
    e.geometry = bvh;
    for (const Vec3& x : pts) e.c_L += x;
    e.c_L /= static_cast<double>(pts.size());
    for (const Vec3& x : pts) e.r = std::max(e.r, (x - e.c_L).norm());
    out.push_back(e);
    for (const MeshPart& p : f.parts) from_mesh.insert(p.primitive);
  }
  for (std::size_t i = 0; i < m.prims.size(); ++i) {
    if (from_mesh.count(m.prims[i]->name)) continue;
    Element e;
    e.link = m.prim_link[i];
    e.name = m.prims[i]->name;
    e.geometry = ShapeOf(m.prims[i]->shape_L, &e.X_LG);
    SphereOf(m.prims[i]->shape_L, &e.c_L, &e.r);
    out.push_back(e);
  }
  return out;
}

std::vector<double> RandomQ(const RobotSpec& r, std::mt19937_64& rng) {
  std::vector<double> q;
  for (const JointSpec& j : r.joints) {
    const double lo = std::isfinite(j.lower) ? j.lower : -M_PI, hi = std::isfinite(j.upper) ? j.upper : M_PI;
    q.push_back(std::uniform_real_distribution<double>(lo, hi)(rng));
  }
  return q;
}

// The element each primitive stands for: a mesh's parts its mesh, any
// other primitive itself.
std::vector<int> ElementOf(const Model& m, const std::vector<Element>& els) {
  std::map<std::string, int> by_name;
  for (std::size_t e = 0; e < els.size(); ++e) by_name[els[e].name] = static_cast<int>(e);
  for (std::size_t f = 0; f < m.robot.fits.size(); ++f)
    for (const MeshPart& p : m.robot.fits[f].parts) by_name[p.primitive] = by_name.at(m.robot.fits[f].parts[0].primitive);
  std::vector<int> out;
  for (const LinkPrimitive* p : m.prims) out.push_back(by_name.at(p->name));
  return out;
}

// Per incompatible pair of elements (e1 < e2), whether the fitted model warns
// for it: some primitive of one within the clearance of some of the other.
std::set<std::pair<int, int>> FittedPairs(const Model& m, const std::vector<int>& elem, const std::vector<Pose>& X,
                                          double clearance) {
  std::vector<Primitive> w(m.prims.size());
  for (std::size_t i = 0; i < m.prims.size(); ++i) w[i] = Transformed(m.prims[i]->shape_L, X[m.prim_link[i]]);
  std::set<std::pair<int, int>> out;
  for (std::size_t i = 0; i < w.size(); ++i)
    for (std::size_t j = i + 1; j < w.size(); ++j) {
      if (Compatible(m, m.prim_link[i], m.prim_link[j], m.prims[i]->name, m.prims[j]->name)) continue;
      const std::pair<int, int> key{std::min(elem[i], elem[j]), std::max(elem[i], elem[j])};
      if (!out.count(key) && MayBeWithin(w[i], w[j], clearance)) out.insert(key);
    }
  return out;
}

// Per incompatible pair of elements, whether the URDF's geometry is within
// the clearance.
std::set<std::pair<int, int>> MeshPairs(const Model& m, const std::vector<Element>& els, const std::vector<Pose>& X,
                                        double clearance) {
  std::set<std::pair<int, int>> out;
  for (std::size_t i = 0; i < els.size(); ++i)
    for (std::size_t j = i + 1; j < els.size(); ++j) {
      if (Compatible(m, els[i].link, els[j].link, els[i].name, els[j].name)) continue;
      if (Apart(X[els[i].link] * els[i].c_L, els[i].r, X[els[j].link] * els[j].c_L, els[j].r, clearance)) continue;
      const fcl::Transform3d Xi = fcl::Transform3d(X[els[i].link].matrix()) * els[i].X_LG;
      const fcl::Transform3d Xj = fcl::Transform3d(X[els[j].link].matrix()) * els[j].X_LG;
      fcl::DistanceRequestd req;
      fcl::DistanceResultd res;
      fcl::distance(els[i].geometry.get(), Xi, els[j].geometry.get(), Xj, req, res);
      if (res.min_distance < clearance) out.insert({static_cast<int>(i), static_cast<int>(j)});
    }
  return out;
}

// Mean cycle time (us) of the monitor over a sweep of every joint at half its
// velocity limit (at most 1 rad/s or 0.25 m/s where the file gives none).
double CycleMicros(const Model& m, int cycles) {
  Scene s = SceneOfUrdf(m.robot, 0.01);
  RobotSpec& r = s.robots[0];
  if (!(r.max_speed_mps > 0)) r.max_speed_mps = 5.0;
  auto mon = Monitor::Create(s);
  if (!mon) {
    std::fprintf(stderr, "false_alarm: %s\n", mon.error().message.c_str());
    std::exit(2);
  }
  std::vector<double> q(r.joints.size());
  double total = 0;
  for (int c = 0; c < cycles; ++c) {
    for (std::size_t j = 0; j < r.joints.size(); ++j) {
      const JointSpec& js = r.joints[j];
      const double lo = std::isfinite(js.lower) ? js.lower : -M_PI, hi = std::isfinite(js.upper) ? js.upper : M_PI;
      const double v = std::isfinite(js.velocity) ? std::min(js.velocity, 1.0) : 1.0;
      const double amp = 0.45 * (hi - lo), w = 0.5 * v / std::max(amp, 1e-9);
      q[j] = (lo + hi) / 2 + amp * std::sin(w * 0.01 * c + static_cast<double>(j));
    }
    const auto t0 = std::chrono::steady_clock::now();
    (void)mon.value().Step(q);
    total += std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  }
  return total / cycles;
}

// A whole-arm scene over its trace: its robots as their URDFs give them (the
// scene's own entries re-imported, one primitive per mesh and a cover of up
// to 16 per link), its static objects as they are. Per trace row, the pairs
// of elements (a mesh, a primitive not from a mesh, an object) the fitted
// model warns for against those the URDF's geometry is within the clearance
// for (twice the buffer between robots, the buffer against a static).
struct SceneRow {
  std::size_t rows = 0, prims = 0;
  long fitted_rows = 0, mesh_rows = 0, fitted_pairs = 0, mesh_pairs = 0, both = 0;
  double slack = 0;
};

SceneRow SceneOverTrace(const std::string& scene_path, const std::string& trace_path, int max_primitives, int stride) {
  namespace fs = std::filesystem;
  auto scene = LoadScene(scene_path);
  if (!scene) {
    std::fprintf(stderr, "false_alarm: %s\n", scene.error().message.c_str());
    std::exit(2);
  }
  const Scene& S = scene.value();
  std::ifstream in(scene_path);
  std::stringstream text;
  text << in.rdbuf();
  auto doc = json::Parse(text.str());
  if (!doc) std::exit(2);
  const fs::path dir = fs::path(scene_path).parent_path();
  const json::Value* robots_v = doc.value().Find("robots");
  std::vector<Model> models;
  for (std::size_t r = 0; r < S.robots.size(); ++r) {
    const json::Value& rv = robots_v->array[r];
    RobotRow row{"", (dir / rv.Find("urdf")->string).string(), "", {}};
    if (const json::Value* sv = rv.Find("srdf")) row.srdf = (dir / sv->string).string();
    if (const json::Value* pk = rv.Find("packages"))
      for (std::size_t k = 0; k < pk->keys.size(); ++k) row.packages.emplace_back(pk->keys[k], (dir / pk->values[k].string).string());
    models.push_back(Import(row, max_primitives));
  }
  // Link-level pairs the scene itself names compatible (by its single-fit
  // primitive names): (robot, link) with (robot, link), or with an object.
  std::map<std::string, std::pair<int, int>> where;  // primitive name -> (robot, link)
  for (std::size_t r = 0; r < S.robots.size(); ++r)
    for (std::size_t l = 0; l < S.robots[r].links.size(); ++l)
      for (const LinkPrimitive& p : S.robots[r].links[l].primitives) where[p.name] = {int(r), int(l)};
  std::map<std::string, int> object_of;
  for (std::size_t o = 0; o < S.objects.size(); ++o) object_of[S.objects[o].name] = static_cast<int>(o);
  // An entity: robot r's link l as (r, l), object o as (-1, o).
  using Entity = std::pair<int, int>;
  const auto entity_of = [&](const std::string& n) -> Entity {
    if (auto it = where.find(n); it != where.end()) return it->second;
    return {-1, object_of.at(n)};
  };
  std::set<std::pair<Entity, Entity>> scene_pairs;
  for (const auto& [a, b] : S.compatible) {
    const Entity ea = entity_of(a), eb = entity_of(b);
    scene_pairs.insert({std::min(ea, eb), std::max(ea, eb)});
  }
  struct Item {
    Entity ent;
    std::string name;  // in the import's naming, for the robot's own pairs
    int robot = -1;
  };
  // Fitted primitives and reference elements of every robot and object.
  std::vector<Item> prim_items, elem_items;
  std::vector<Primitive> prims_L;  // robot primitives in the link frame, objects in W
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> geoms;
  std::vector<fcl::Transform3d> X_LG;
  std::vector<Vec3> centre_L;
  std::vector<double> radius;
  std::vector<int> elem_of_prim;
  SceneRow out;
  for (std::size_t r = 0; r < models.size(); ++r) {
    const Model& m = models[r];
    const std::vector<Element> els = Reference(m);
    const std::vector<int> elem = ElementOf(m, els);
    const int base = static_cast<int>(elem_items.size());
    for (const Element& e : els) {
      elem_items.push_back({{int(r), e.link}, e.name, int(r)});
      geoms.push_back(e.geometry);
      X_LG.push_back(e.X_LG);
      centre_L.push_back(e.c_L);
      radius.push_back(e.r);
    }
    for (std::size_t i = 0; i < m.prims.size(); ++i) {
      prim_items.push_back({{int(r), m.prim_link[i]}, m.prims[i]->name, int(r)});
      prims_L.push_back(m.prims[i]->shape_L);
      elem_of_prim.push_back(base + elem[i]);
    }
    for (const MeshFit& f : m.robot.fits) out.slack = std::max(out.slack, f.slack_m);
  }
  for (std::size_t o = 0; o < S.objects.size(); ++o) {
    const Primitive w = Transformed(S.objects[o].shape_O, S.objects[o].X_WO);
    const int e = static_cast<int>(elem_items.size());
    elem_items.push_back({{-1, int(o)}, S.objects[o].name, -1});
    fcl::Transform3d X;
    geoms.push_back(ShapeOf(w, &X));
    X_LG.push_back(X);
    Vec3 c;
    double rr;
    SphereOf(w, &c, &rr);
    centre_L.push_back(c);
    radius.push_back(rr);
    prim_items.push_back({{-1, int(o)}, S.objects[o].name, -1});
    prims_L.push_back(w);
    elem_of_prim.push_back(e);
  }
  out.prims = prims_L.size();
  const auto compatible = [&](const Item& a, const Item& b) {
    if (a.robot >= 0 && a.robot == b.robot &&
        Compatible(models[a.robot], a.ent.second, b.ent.second, a.name, b.name))
      return true;
    if (a.robot < 0 && b.robot < 0) return true;  // two statics never warn
    return scene_pairs.count({std::min(a.ent, b.ent), std::max(a.ent, b.ent)}) > 0;
  };
  auto budget = DeriveSafetyBudget(S);
  if (!budget) std::exit(2);
  const double buffer = budget.value().buffer_m;
  std::vector<std::string> joint_names;
  for (const RobotSpec& r : S.robots)
    for (const JointSpec& j : r.joints) joint_names.push_back(r.name + "/" + j.name);
  auto trace = LoadTrace(trace_path, joint_names, {});
  if (!trace) {
    std::fprintf(stderr, "false_alarm: %s\n", trace.error().message.c_str());
    std::exit(2);
  }
  std::vector<std::vector<Pose>> X(models.size());
  for (std::size_t r = 0; r < models.size(); ++r) X[r].resize(models[r].robot.robot.links.size());
  std::vector<Primitive> w(prims_L.size());
  for (std::size_t row = 0; row < trace.value().rows(); row += static_cast<std::size_t>(stride)) {
    ++out.rows;
    std::size_t at = 0;
    for (std::size_t r = 0; r < models.size(); ++r) {
      const RobotSpec& rs = models[r].robot.robot;
      std::vector<double> q(trace.value().joints[row].begin() + static_cast<long>(at),
                            trace.value().joints[row].begin() + static_cast<long>(at + rs.joints.size()));
      at += rs.joints.size();
      RobotSpec placed = rs;
      placed.X_WB = S.robots[r].X_WB;
      Forward(placed, q, X[r]);
    }
    for (std::size_t i = 0; i < prims_L.size(); ++i)
      w[i] = prim_items[i].robot >= 0 ? Transformed(prims_L[i], X[prim_items[i].robot][prim_items[i].ent.second]) : prims_L[i];
    std::set<std::pair<int, int>> fp, mp;
    for (std::size_t i = 0; i < w.size(); ++i)
      for (std::size_t j = i + 1; j < w.size(); ++j) {
        if (compatible(prim_items[i], prim_items[j])) continue;
        const std::pair<int, int> key{std::min(elem_of_prim[i], elem_of_prim[j]), std::max(elem_of_prim[i], elem_of_prim[j])};
        const double c = (prim_items[i].robot >= 0 ? buffer : 0) + (prim_items[j].robot >= 0 ? buffer : 0);
        if (!fp.count(key) && MayBeWithin(w[i], w[j], c)) fp.insert(key);
      }
    for (std::size_t i = 0; i < elem_items.size(); ++i)
      for (std::size_t j = i + 1; j < elem_items.size(); ++j) {
        if (compatible(elem_items[i], elem_items[j])) continue;
        const auto pose = [&](std::size_t e) {
          const Item& it = elem_items[e];
          return it.robot >= 0 ? fcl::Transform3d(X[it.robot][it.ent.second].matrix()) * X_LG[e] : X_LG[e];
        };
        const double c = (elem_items[i].robot >= 0 ? buffer : 0) + (elem_items[j].robot >= 0 ? buffer : 0);
        const auto centre = [&](std::size_t e) {
          const Item& it = elem_items[e];
          return it.robot >= 0 ? Vec3(X[it.robot][it.ent.second] * centre_L[e]) : centre_L[e];
        };
        if (Apart(centre(i), radius[i], centre(j), radius[j], c)) continue;
        fcl::DistanceRequestd req;
        fcl::DistanceResultd res;
        fcl::distance(geoms[i].get(), pose(i), geoms[j].get(), pose(j), req, res);
        if (res.min_distance < c) mp.insert({int(i), int(j)});
      }
    out.fitted_rows += !fp.empty();
    out.mesh_rows += !mp.empty();
    out.fitted_pairs += static_cast<long>(fp.size());
    out.mesh_pairs += static_cast<long>(mp.size());
    for (const auto& p : mp) out.both += fp.count(p) > 0;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int samples = 2000, cycles = 2000, stride = 2;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--samples") && i + 1 < argc) samples = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--cycles") && i + 1 < argc) cycles = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--stride") && i + 1 < argc) stride = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--quick")) samples = 200, cycles = 300, stride = 10;
  }
  const std::string robots = "scenarios/robots";
  const std::string panda = robots + "/franka_panda/moveit_resources/";
  const std::vector<RobotRow> rows = {
      {"iiwa14 (primitive collision model)", robots + "/kuka_iiwa14/manipulation/models/iiwa_description/urdf/iiwa14_primitive_collision.urdf",
       "", {{"drake", robots + "/kuka_iiwa14"}}},
      {"Panda (MoveIt, with its SRDF)", panda + "panda_description/urdf/panda.urdf", panda + "panda_moveit_config/config/panda.srdf",
       {{"moveit_resources_panda_description", panda + "panda_description"}}},
      {"UR10e", robots + "/ur10e/ur_description/ur10e.urdf", "", {}},
  };
  std::printf("## False alarms of the fitted models against the meshes\n\n");
  std::printf("Each shared robot alone, %d random configurations within its joint limits (seed 1), the same for "
              "every model. *Fitted*: the configurations where two incompatible primitives are within the clearance "
              "the monitor requires (twice the robot's buffer, `MayBeWithin`). *Meshes*: those where the URDF's own "
              "collision geometry comes within that clearance (meshes as FCL's OBBRSS mesh BVH, spheres and boxes as "
              "FCL's shapes, a cylinder as its capsule). The compatible pairs are the monitor's: one link, a link and "
              "its parent, the SRDF's. *Ratio*: fitted configurations over mesh configurations. At this clearance some "
              "incompatible pairs are within it in nearly every configuration for any model (the iiwa's link 0 and link 2, "
              "the Panda's link 5 and link 7), so the configuration rates saturate; *pairs ratio* counts each "
              "configuration's incompatible pairs (of URDF collision elements) instead: the pairs the fitted model warns "
              "for over the pairs the meshes are within the clearance for, the false-alarm ratio the target of at most 1.5 "
              "is judged on. *Mesh pairs the fitted model warns for* must be all of them (the fitted model contains the "
              "meshes). *Cycle* is the monitor's mean cycle over %d cycles of every joint sweeping within its limits "
              "(this machine, one run).\n\n",
              samples, cycles);
  std::printf("| robot | model | primitives | largest mesh slack (m) | clearance (m) | configurations, fitted | "
              "configurations, meshes | ratio | pairs ratio | pairs ratio <= 1.5 | mesh pairs the fitted model warns "
              "for | cycle (us) |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|\n");
  // Each row at the monitor's clearance, and the same configurations at
  // contact (clearance 0), printed after as a second table.
  std::string contact;
  for (const RobotRow& row : rows) {
    for (const int maxp : {1, 16}) {
      const Model m = Import(row, maxp);
      const std::vector<Element> els = Reference(m);
      Scene s = SceneOfUrdf(m.robot, 0.01);
      if (!(s.robots[0].max_speed_mps > 0)) s.robots[0].max_speed_mps = 5.0;
      auto budget = DeriveSafetyBudget(s);
      if (!budget) {
        std::fprintf(stderr, "false_alarm: %s\n", budget.error().message.c_str());
        return 2;
      }
      const double clearance = 2 * budget.value().buffer_m;
      const std::vector<int> elem = ElementOf(m, els);
      double slack = 0;
      for (const MeshFit& f : m.robot.fits) slack = std::max(slack, f.slack_m);
      const auto ratio_of = [](double a, double b) { return b > 0 ? a / b : (a > 0 ? INFINITY : 1.0); };
      const char* model = maxp == 1 ? "one primitive per mesh" : "cover, up to 16 per link";
      for (const double c : {clearance, 0.0}) {
        std::mt19937_64 rng(1);
        int fitted = 0, meshes = 0;
        long fitted_pairs = 0, mesh_pairs = 0, both = 0;
        std::vector<Pose> X(m.robot.robot.links.size());
        for (int k = 0; k < samples; ++k) {
          const std::vector<double> q = RandomQ(m.robot.robot, rng);
          Forward(m.robot.robot, q, X);
          const auto fp = FittedPairs(m, elem, X, c);
          const auto mp = MeshPairs(m, els, X, c);
          fitted += !fp.empty();
          meshes += !mp.empty();
          fitted_pairs += static_cast<long>(fp.size());
          mesh_pairs += static_cast<long>(mp.size());
          for (const auto& p : mp) both += fp.count(p) > 0;
        }
        const double ratio = ratio_of(fitted, meshes), pair_ratio = ratio_of(double(fitted_pairs), double(mesh_pairs));
        if (c > 0) {
          std::printf("| %s | %s | %zu | %.4f | %.4f | %.1f %% | %.1f %% | %.2f | %.2f | %s | %ld of %ld | %.1f |\n", row.label,
                      model, m.prims.size(), slack, c, 100.0 * fitted / samples, 100.0 * meshes / samples, ratio, pair_ratio,
                      pair_ratio <= 1.5 ? "met" : "**missed**", both, mesh_pairs, CycleMicros(m, cycles));
          std::fflush(stdout);
        } else {
          char line[512];
          std::snprintf(line, sizeof line, "| %s | %s | %.1f %% | %.1f %% | %.2f | %ld | %ld | %.2f | %ld of %ld |\n", row.label,
                        model, 100.0 * fitted / samples, 100.0 * meshes / samples, ratio, fitted_pairs, mesh_pairs,
                        pair_ratio, both, mesh_pairs);
          contact += line;
        }
      }
    }
  }
  std::printf("\nThe same configurations at contact (clearance 0: the fitted primitives overlap, the URDF's geometry "
              "touches), for reference; no target.\n\n| robot | model | configurations, fitted | configurations, "
              "meshes | ratio | pairs, fitted | pairs, meshes | pairs ratio | mesh pairs the fitted model warns for "
              "|\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n%s",
              contact.c_str());
  std::printf("\nThe two whole-arm showcase scenes over their traces (one row in %d), the same measure per row: the scene's own "
              "robots (re-imported from their entries, one primitive per mesh and a cover of up to 16 per link), its "
              "static objects, its compatible pairs (by link), the clearance twice the buffer between moving primitives "
              "and the buffer against a static one.\n\n", stride);
  std::printf("| scene | model | primitives | largest mesh slack (m) | rows, fitted | rows, meshes | ratio | pairs ratio | "
              "pairs ratio <= 1.5 | mesh pairs the fitted model warns for |\n|---|---|---:|---:|---:|---:|---:|---:|---|---:|\n");
  for (const char* name : {"two_iiwa", "panda_ur10e"}) {
    const std::string d = std::string("scenarios/") + name;
    for (const int maxp : {1, 16}) {
      const SceneRow r = SceneOverTrace(d + "/scene.json", d + "/shared.csv", maxp, stride);
      const auto ratio_of = [](double a, double b) { return b > 0 ? a / b : (a > 0 ? INFINITY : 1.0); };
      const double pr = ratio_of(double(r.fitted_pairs), double(r.mesh_pairs));
      std::printf("| `%s` | %s | %zu | %.4f | %.1f %% | %.1f %% | %.2f | %.2f | %s | %ld of %ld |\n", d.c_str(),
                  maxp == 1 ? "one primitive per mesh" : "cover, up to 16 per link", r.prims, r.slack,
                  100.0 * double(r.fitted_rows) / double(r.rows), 100.0 * double(r.mesh_rows) / double(r.rows),
                  ratio_of(double(r.fitted_rows), double(r.mesh_rows)), pr, pr <= 1.5 ? "met" : "**missed**", r.both,
                  r.mesh_pairs);
      std::fflush(stdout);
    }
  }
  std::printf("\n");
  return 0;
}
