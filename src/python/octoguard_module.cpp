// The Python module `octoguard` (docs/python.md): scenes, the monitor and
// its reports, with numpy arrays in and out. Built by pybind11 for Debian's
// python3; errors become octoguard.Error carrying the command line's located
// messages.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <cstdint>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "octoguard/core/monitor.h"
#include "octoguard/io/picture.h"
#include "octoguard/io/report.h"
#include "octoguard/io/scene_file.h"
#ifdef OCTOGUARD_HAVE_URDF
#include "octoguard/io/urdf.h"
#endif
#ifdef OCTOGUARD_PYTHON_ORACLE

#include "replay.h"
#include "shrink.h"
#include "oracle.h"
#endif

namespace py = pybind11;
using namespace octoguard;

namespace {

py::object ErrorType;  // octoguard.Error

[[noreturn]] void Raise(const std::string& message) {
  PyErr_SetString(ErrorType.ptr(), message.c_str());
  throw py::error_already_set();
}

Strategy StrategyOf(const std::string& name) {
  if (name == "octree") return Strategy::kOctree;
  if (name == "rebuild") return Strategy::kRebuild;
  if (name == "reinsert") return Strategy::kReinsert;
  if (name == "naive") return Strategy::kNaive;
  if (name == "grid") return Strategy::kGrid;
  Raise("index \"" + name + "\": expected octree, rebuild, reinsert, naive or grid");
}

py::dict EventDict(const Monitor& m, const MonitorEvent& e) {
  py::dict d;
  d["kind"] = ToString(e.kind);
  d["a"] = e.a >= 0 ? py::object(py::str(m.PrimitiveName(e.a))) : py::object(py::none());
  d["b"] = e.b >= 0 ? py::object(py::str(m.PrimitiveName(e.b))) : py::object(py::none());
  d["joint"] = e.joint >= 0 ? py::object(py::str(m.JointNames()[static_cast<std::size_t>(e.joint)])) : py::object(py::none());
  if (e.kind == MonitorEventKind::kImminentCollision) {
    d["gap_m"] = e.distance_m;
    d["required_m"] = e.clearance_m;
  } else {
    d["value"] = e.value;
    d["bound"] = e.bound;
    d["unit"] = e.unit;
    d["detail"] = e.detail;
  }
  return d;
}

// A scene as read from a file or imported from a URDF.
struct PyScene {
  Scene scene;
  std::vector<py::dict> fits;  // a URDF's mesh fits (load_urdf)
};

const char* KindName(const Primitive& p) {
  return p.kind == CoreKind::kBox ? "box" : p.kind == CoreKind::kSegment ? "capsule" : "sphere";
}

// The scene's poses of movable objects, {name: 4 x 4 X_WO}, as ObjectPoses.
std::vector<ObjectPose> PosesOf(const Monitor& m, const py::object& poses) {
  std::vector<ObjectPose> out;
  if (poses.is_none()) return out;
  const auto movable = m.MovableObjects();
  for (const auto& [key, value] : poses.cast<py::dict>()) {
    const std::string name = key.cast<std::string>();
    int object = -1;
    for (const auto& [n, k] : movable)
      if (n == name) object = k;
    if (object < 0) {
      std::string known;
      for (const auto& [n, k] : movable) known += (known.empty() ? "" : ", ") + n;
      Raise("step: poses[\"" + name + "\"]: no movable object of that name (movable: " + (known.empty() ? "none" : known) +
            ")");
    }
    auto X = py::reinterpret_borrow<py::object>(value).cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
    if (X.ndim() != 2 || X.shape(0) != 4 || X.shape(1) != 4)
      Raise("step: poses[\"" + name + "\"] must be a 4 x 4 homogeneous transform X_WO");
    Pose P = Pose::Identity();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) P.linear()(i, j) = X.at(i, j);
      P.translation()[i] = X.at(i, 3);
    }
    out.push_back(ObjectPose{object, P});
  }
  return out;
}

class PyMonitor {
 public:
  PyMonitor(const PyScene& s, const std::string& index) : scene_(s.scene), monitor_(Create(s.scene, index)) {}

  std::size_t Joints() const { return monitor_.JointNames().size(); }

  // One cycle: q of shape (joints,); returns {"cycle", "pairs", "events"}.
  py::dict Step(py::array_t<double, py::array::c_style | py::array::forcecast> q, py::object poses, py::object t) {
    if (q.ndim() != 1 || static_cast<std::size_t>(q.shape(0)) != Joints())
      Raise("step: q must have shape (" + std::to_string(Joints()) + ",), one value per joint (Monitor.joint_names)");
    const double time = t.is_none() ? Monitor::kNoTime : t.cast<double>();
    const std::vector<ObjectPose> X = PosesOf(monitor_, poses);
    const CycleReport r = monitor_.Step(std::span<const double>(q.data(), Joints()), X, time);
    Keep(r);
    py::list pairs, events;
    for (const MonitorEvent& e : r.events) {
      if (e.kind == MonitorEventKind::kImminentCollision)
        pairs.append(py::make_tuple(monitor_.PrimitiveName(e.a), monitor_.PrimitiveName(e.b), e.distance_m, e.clearance_m));
      else
        events.append(EventDict(monitor_, e));
    }
    py::dict d;
    d["cycle"] = r.cycle;
    d["pairs"] = pairs;
    d["events"] = events;
    return d;
  }

  // Every row of Q (cycles x joints) without a Python call per cycle:
  // per cycle the number of imminent pairs, the smallest gap (inf without a
  // pair) and the number of other events; and every imminent pair as rows
  // (cycle, a, b) of int arrays with their gaps.
  py::dict Run(py::array_t<double, py::array::c_style | py::array::forcecast> Q, py::object times) {
    if (Q.ndim() != 2 || static_cast<std::size_t>(Q.shape(1)) != Joints())
      Raise("run: Q must have shape (cycles, " + std::to_string(Joints()) + ")");
    const auto n = static_cast<std::size_t>(Q.shape(0));
    const double* t = nullptr;
    py::array_t<double, py::array::c_style | py::array::forcecast> tarr;
    if (!times.is_none()) {
      tarr = times.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
      if (tarr.ndim() != 1 || static_cast<std::size_t>(tarr.shape(0)) != n) Raise("run: times must have shape (cycles,)");
      t = tarr.data();
    }
    py::array_t<std::int64_t> npairs(static_cast<py::ssize_t>(n)), nevents(static_cast<py::ssize_t>(n));
    py::array_t<double> gap(static_cast<py::ssize_t>(n));
    auto np = npairs.mutable_unchecked<1>();
    auto ne = nevents.mutable_unchecked<1>();
    auto g = gap.mutable_unchecked<1>();
    std::vector<std::int64_t> pc, pa, pb;
    std::vector<double> pg, preq;
    const double* rows = Q.data();
    {
      py::gil_scoped_release release;  // the loop touches no Python object
      for (std::size_t i = 0; i < n; ++i) {
        const CycleReport r = monitor_.Step(std::span<const double>(rows + i * Joints(), Joints()), {},
                                            t ? t[i] : Monitor::kNoTime);
        Keep(r, i + 1 == n);
        std::int64_t k = 0, other = 0;
        double best = INFINITY;
        for (const MonitorEvent& e : r.events) {
          if (e.kind == MonitorEventKind::kImminentCollision) {
            ++k;
            best = std::min(best, e.distance_m);
            pc.push_back(static_cast<std::int64_t>(i));
            pa.push_back(e.a);
            pb.push_back(e.b);
            pg.push_back(e.distance_m);
            preq.push_back(e.clearance_m);
          } else {
            ++other;
          }
        }
        np(static_cast<py::ssize_t>(i)) = k;
        ne(static_cast<py::ssize_t>(i)) = other;
        g(static_cast<py::ssize_t>(i)) = best;
      }
    }
    py::dict d;
    d["pair_count"] = npairs;
    d["event_count"] = nevents;
    d["min_gap_m"] = gap;
    d["pair_cycle"] = py::array_t<std::int64_t>(static_cast<py::ssize_t>(pc.size()), pc.data());
    py::array_t<std::int64_t> ab({static_cast<py::ssize_t>(pa.size()), py::ssize_t{2}});
    auto abm = ab.mutable_unchecked<2>();
    for (std::size_t k = 0; k < pa.size(); ++k) {
      abm(static_cast<py::ssize_t>(k), 0) = pa[k];
      abm(static_cast<py::ssize_t>(k), 1) = pb[k];
    }
    d["pairs"] = ab;
    d["pair_gap_m"] = py::array_t<double>(static_cast<py::ssize_t>(pg.size()), pg.data());
    d["pair_required_m"] = py::array_t<double>(static_cast<py::ssize_t>(preq.size()), preq.data());
    d["primitive_names"] = monitor_.PrimitiveNames();
    return d;
  }

  // The report hash of every event since the monitor was made (step and run
  // alike): `octoguard run`'s "report hash" over the same cycles.
  void Flush() const {
    for (const auto& [cycle, e] : pending_) {
      hash_.Update(FormatEventRecord(monitor_, cycle, e));
      hash_.Update("\n");
    }
    pending_.clear();
  }
  std::string ReportHash() const {
    Flush();
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash_.value()));
    return text;
  }

  // The world after the last cycle as SVG (docs/formats.md, "Pictures"): the
  // imminent pairs of that cycle highlighted, or the pair named.
  std::string Render(bool octree, py::object pair, py::object path) {
    int a = -1, b = -1;
    if (!pair.is_none()) {
      const auto ab = pair.cast<std::pair<std::string, std::string>>();
      const auto& names = monitor_.PrimitiveNames();
      for (std::size_t k = 0; k < names.size(); ++k) {
        if (names[k] == ab.first) a = static_cast<int>(k);
        if (names[k] == ab.second) b = static_cast<int>(k);
      }
      if (a < 0 || b < 0) Raise("render: pair names no primitive: \"" + (a < 0 ? ab.first : ab.second) + "\" (Monitor.primitive_names)");
    }
    CycleReport r;
    r.cycle = last_cycle_;
    r.events = last_events_;
    Picture pic = PictureOfMonitor(monitor_, scene_, cycles_ ? &r : nullptr, octree, a, b);
    pic.title = cycles_ ? "cycle " + std::to_string(last_cycle_) : "before the first cycle";
    pic.subtitle = scene_.source;
    std::string svg = RenderSvg(pic);
    if (!path.is_none()) {
      const std::string file = path.cast<std::string>();
      std::ofstream f(file, std::ios::binary);
      if (!(f << svg)) Raise(file + ": cannot write the picture");
    }
    return svg;
  }

  // The plain C++ loop over the same rows (Monitor::Step, nothing kept): the
  // reference run()'s overhead is measured against (bench/python_overhead.py).
  double CppLoopSeconds(py::array_t<double, py::array::c_style | py::array::forcecast> Q) {
    if (Q.ndim() != 2 || static_cast<std::size_t>(Q.shape(1)) != Joints())
      Raise("_cpp_loop_seconds: Q must have shape (cycles, " + std::to_string(Joints()) + ")");
    const auto n = static_cast<std::size_t>(Q.shape(0));
    const double* rows = Q.data();
    std::size_t sink = 0;
    py::gil_scoped_release release;
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < n; ++i)
      sink += monitor_.Step(std::span<const double>(rows + i * Joints(), Joints())).events.size();
    const auto t1 = std::chrono::steady_clock::now();
    if (sink == static_cast<std::size_t>(-1)) Raise("unreachable");
    return std::chrono::duration<double>(t1 - t0).count();
  }

  const Monitor& monitor() const { return monitor_; }

 private:
  // The hash and the last cycle's events (for render), as `octoguard run` keeps them.
  // The events are hashed when the hash is asked for (the records'
  // formatting would double run()'s cost per cycle), in their order; at most
  // kPending are held, then hashed.
  static constexpr std::size_t kPending = 1 << 20;
  void Keep(const CycleReport& r, bool last = true) {
    for (const MonitorEvent& e : r.events) pending_.emplace_back(r.cycle, e);
    if (pending_.size() >= kPending) Flush();
    ++cycles_;
    if (!last) return;
    last_cycle_ = r.cycle;
    last_events_.assign(r.events.begin(), r.events.end());
  }

  static Monitor Create(const Scene& s, const std::string& index) {
    MonitorOptions o;
    o.strategy = StrategyOf(index);
    auto m = Monitor::Create(s, o);
    if (!m) Raise(m.error().message);
    return std::move(m).value();
  }
  Scene scene_;
  Monitor monitor_;
  mutable StreamHash hash_;
  mutable std::vector<std::pair<std::uint64_t, MonitorEvent>> pending_;
  std::uint64_t last_cycle_ = 0;
  std::vector<MonitorEvent> last_events_;
  std::size_t cycles_ = 0;
};

Vec3 V3(const py::object& o, const char* what) {
  auto a = o.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
  if (a.ndim() != 1 || a.shape(0) != 3) Raise(std::string(what) + " must be three numbers");
  return Vec3(a.data()[0], a.data()[1], a.data()[2]);
}

py::array_t<double> Arr(const Vec3& v) {
  py::array_t<double> a(3);
  for (int k = 0; k < 3; ++k) a.mutable_data()[k] = v[k];
  return a;
}

Primitive Made(Result<Primitive> r) {
  if (!r) Raise(r.error().message);
  return std::move(r).value();
}

// A direct index over primitives (the kernel's Index).
class PyIndex {
 public:
  PyIndex(py::object origin, double edge, double min_edge, double buffer, const std::string& strategy, int split,
          bool planted_skip_diagonal, py::object fat_margin_edges, bool optimizations_off) {
    if (optimizations_off) {  // every optimization off, as a case file without "optimizations" reads
      Optimizations& o = cfg_.optimizations;
      o.redundant_test_elimination = o.direction_filter = o.inside_node_check = o.bbox_prefilter = false;
      o.carry_unchanged = o.split_must_pay = o.candidate_cache = false;
      o.moving_membership_weight = 1;  // the least a case file reads (split_must_pay off: unused)
      o.fat_margin_edges = 0.0;
      o.restructure_allowance = 0;
    }
    if (!fat_margin_edges.is_none()) cfg_.optimizations.fat_margin_edges = fat_margin_edges.cast<double>();
    cfg_.origin_m = V3(origin, "origin");
    cfg_.root_edge_m = edge;
    cfg_.min_edge_m = min_edge;
    cfg_.buffer_m = buffer;
    cfg_.strategy = StrategyOf(strategy);
    cfg_.split_threshold = split;
    cfg_.planted_skip_diagonal_neighbours = planted_skip_diagonal;
    auto ix = Index::Create(cfg_);
    if (!ix) Raise(ix.error().message);
    index_ = std::make_unique<Index>(std::move(ix).value());
  }
  int Add(const Primitive& p, bool moving) {
    auto id = index_->Add(p, moving ? Mobility::kMoving : Mobility::kStatic);
    if (!id) Raise(id.error().message);
    shapes_.push_back({p, moving});
    return id.value();
  }
  void SetCompatible(int a, int b) {
    auto r = index_->SetCompatible(a, b);
    if (!r) Raise(r.error().message);
    compatible_.emplace_back(a, b);
  }
  // One step: {id: new unextended shape}; returns [(a, b, distance_m)] sorted.
  py::list Step(const std::map<int, Primitive>& moves) {
    std::vector<Move> mv;
    for (const auto& [id, shape] : moves) mv.push_back(Move{id, shape});
    steps_.push_back(mv);
    const StepReport r = index_->Step(mv);
    py::list out;
    for (const PairHit& h : r.pairs) out.append(py::make_tuple(h.a, h.b, h.distance_m));
    return out;
  }
  bool Validate() const { return index_->Validate(); }
  const IndexConfig& config() const { return cfg_; }
  const std::vector<std::pair<Primitive, bool>>& shapes() const { return shapes_; }
  const std::vector<std::pair<int, int>>& compatible() const { return compatible_; }
  const std::vector<std::vector<Move>>& steps() const { return steps_; }

 private:
  IndexConfig cfg_;
  std::unique_ptr<Index> index_;
  std::vector<std::pair<Primitive, bool>> shapes_;
  std::vector<std::pair<int, int>> compatible_;
  std::vector<std::vector<Move>> steps_;
};

}  // namespace

PYBIND11_MODULE(_octoguard, mod) {
  mod.doc() = "octoguard: the real-time collision monitor of robot arms (docs/python.md)";
  ErrorType = py::reinterpret_borrow<py::object>(PyErr_NewExceptionWithDoc(
      "octoguard.Error", "A refused input, with the command line's located message.", PyExc_ValueError, nullptr));
  mod.attr("Error") = ErrorType;

  py::class_<PyScene>(mod, "Scene", "A scene: robots, objects, timing and the derived safety budget.")
      .def_property_readonly("source", [](const PyScene& s) { return s.scene.source; })
      .def_property_readonly("robots", [](const PyScene& s) {
        std::vector<std::string> out;
        for (const RobotSpec& r : s.scene.robots) out.push_back(r.name);
        return out;
      }, "The robots' names.")
      .def_property_readonly("joint_names", [](const PyScene& s) {
        std::vector<std::string> out;
        for (const RobotSpec& r : s.scene.robots)
          for (const JointSpec& j : r.joints) out.push_back(r.name + "/" + j.name);
        return out;
      }, "robot/joint for every joint, in the order of a trace's columns.")
      .def_property_readonly("joints", [](const PyScene& s) {
        py::list out;
        for (const RobotSpec& r : s.scene.robots)
          for (const JointSpec& j : r.joints) {
            py::dict d;
            d["name"] = r.name + "/" + j.name;
            d["type"] = j.type == JointType::kPrismatic ? "prismatic" : "revolute";
            d["lower"] = j.lower;
            d["upper"] = j.upper;
            d["velocity"] = std::isnan(j.velocity) ? py::object(py::none()) : py::object(py::float_(j.velocity));
            out.append(d);
          }
        return out;
      }, "Every joint: {'name', 'type', 'lower', 'upper' (rad or m), 'velocity' (rad/s or m/s; None: not known)}.")
      .def_property_readonly("primitives", [](const PyScene& s) {
        py::list out;
        for (const RobotSpec& r : s.scene.robots)
          for (const LinkSpec& l : r.links)
            for (const LinkPrimitive& p : l.primitives) {
              py::dict d;
              d["name"] = p.name;
              d["kind"] = KindName(p.shape_L);
              d["owner"] = r.name + "/" + l.name;
              d["moving"] = true;
              out.append(d);
            }
        for (const SceneObject& o : s.scene.objects) {
          py::dict d;
          d["name"] = o.name;
          d["kind"] = KindName(o.shape_O);
          d["owner"] = py::none();
          d["moving"] = o.movable;
          out.append(d);
        }
        return out;
      }, "Every primitive: {'name', 'kind', 'owner' (robot/link, None for an object), 'moving'}.")
      .def_property_readonly("notes", [](const PyScene& s) { return s.scene.notes; },
                             "What the reader approximated or ignored, a line each.")
      .def_property_readonly("mesh_fits", [](const PyScene& s) { return s.fits; },
                             "load_urdf: each mesh's primitive {'link', 'file', 'primitive', 'shape', 'vertices', 'volume_m3', 'slack_m'}.")
      .def_property_readonly("cycle_s", [](const PyScene& s) { return s.scene.timing.cycle_s; })
      .def_property_readonly("buffer_m", [](const PyScene& s) {
        auto b = DeriveSafetyBudget(s.scene);
        if (!b) Raise(b.error().message);
        return b.value().buffer_m;
      }, "The safety buffer in use (derived from speed and latency, or fixed and at least that).")
      .def("__repr__", [](const PyScene& s) {
        return "<octoguard.Scene " + s.scene.source + ": " + std::to_string(s.scene.robots.size()) + " robot(s), " +
               std::to_string(s.scene.objects.size()) + " object(s)>";
      });

  py::class_<Primitive>(mod, "Primitive", "A sphere, capsule or box, swept by its radius (metres, frame W).")
      .def_property_readonly("kind", [](const Primitive& p) { return KindName(p); })
      .def_property_readonly("a", [](const Primitive& p) { return Arr(p.a); })
      .def_property_readonly("b", [](const Primitive& p) { return Arr(p.b); })
      .def_property_readonly("radius", [](const Primitive& p) { return p.radius; })
      .def_property_readonly("half", [](const Primitive& p) { return Arr(p.half); })
      .def("__repr__", [](const Primitive& p) {
        std::ostringstream o;
        o << "<octoguard.Primitive " << (p.kind == CoreKind::kBox ? "box" : p.kind == CoreKind::kSegment ? "capsule" : "sphere")
          << " a=(" << p.a.x() << ", " << p.a.y() << ", " << p.a.z() << ") r=" << p.radius << ">";
        return o.str();
      });
  mod.def("sphere", [](py::object c, double r) { return Made(Primitive::Sphere(V3(c, "centre"), r)); }, py::arg("centre"),
          py::arg("radius"));
  mod.def("capsule", [](py::object a, py::object b, double r) { return Made(Primitive::Capsule(V3(a, "a"), V3(b, "b"), r)); },
          py::arg("a"), py::arg("b"), py::arg("radius"));
  mod.def("box", [](py::object c, py::object half, double r, py::object rotation) {
    Mat3 R = Mat3::Identity();
    if (!rotation.is_none()) {
      auto m = rotation.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
      if (m.ndim() != 2 || m.shape(0) != 3 || m.shape(1) != 3) Raise("rotation must be a 3 x 3 matrix");
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) R(i, j) = m.at(i, j);
    }
    return Made(Primitive::Box(V3(c, "centre"), R, V3(half, "half"), r));
  }, py::arg("centre"), py::arg("half"), py::arg("radius") = 0.0, py::arg("rotation") = py::none());
  mod.def("may_be_within", [](const Primitive& a, const Primitive& b, double t) { return MayBeWithin(a, b, t); },
          py::arg("a"), py::arg("b"), py::arg("threshold_m"),
          "The kernel's conservative predicate (G6): never False when the exact distance is at most the threshold.");
  mod.def("core_distance", [](const Primitive& a, const Primitive& b) { return ProximityOf(a, b, INFINITY, false).distance_m; },
          py::arg("a"), py::arg("b"), "The kernel's estimate of the distance between the primitives (negative: overlapping).");
#ifdef OCTOGUARD_PYTHON_ORACLE
  mod.def("oracle_within", [](const Primitive& a, const Primitive& b, double t) { return oracle::Within(a, b, t); },
          py::arg("a"), py::arg("b"), py::arg("threshold_m"),
          "The exact oracle (CGAL): is the distance between the primitives at most the threshold?");
  mod.def("oracle_distance", [](const Primitive& a, const Primitive& b) {
    const auto d = oracle::CoreSquaredDistance(a, b);
    py::dict out;
    out["distance_m"] = std::sqrt(d.approx) - a.radius - b.radius;
    out["core_squared_exact"] = d.exact;
    return out;
  }, py::arg("a"), py::arg("b"),
     "The exact oracle's distance: the cores' squared distance as an exact rational, and the distance rounded.");
#endif

  py::class_<PyIndex>(mod, "Index", "The kernel's index over primitives, for direct use.")
      .def(py::init<py::object, double, double, double, const std::string&, int, bool, py::object, bool>(), py::arg("origin"),
           py::arg("edge"), py::arg("min_edge"), py::arg("buffer_m") = 0.0, py::arg("strategy") = "octree",
           py::arg("split_threshold") = 10, py::arg("planted_skip_diagonal_neighbours") = false,
           py::arg("fat_margin_edges") = py::none(), py::arg("optimizations_off") = false,
           "fat_margin_edges: the membership margin in minimum edges (Optimizations; None: the default, 0: exact shapes).")
      .def("add", &PyIndex::Add, py::arg("shape"), py::arg("moving") = false, "Adds a primitive; returns its id.")
      .def("set_compatible", &PyIndex::SetCompatible, py::arg("a"), py::arg("b"))
      .def("step", &PyIndex::Step, py::arg("moves"), "{id: new shape}; returns [(a, b, distance_m)], a < b, sorted.")
      .def("validate", &PyIndex::Validate)
      .def("__repr__", [](const PyIndex& ix) {
        return "<octoguard.Index " + std::to_string(ix.shapes().size()) + " primitives, " +
               std::to_string(ix.steps().size()) + " steps>";
      })
#ifdef OCTOGUARD_PYTHON_ORACLE
      .def("write_case", [](const PyIndex& ix, const std::string& path, const std::string& property, std::uint64_t seed) {
        oracle::Case c;
        c.property = property;
        c.seed = seed;
        c.config = ix.config();
        c.prims = ix.shapes();
        c.compatible = ix.compatible();
        c.steps = ix.steps();
        std::ofstream(path) << oracle::WriteCase(c);
      }, py::arg("path"), py::arg("property") = "X1", py::arg("seed") = 0,
         "Writes the index's set-up and every step so far as a case file (octoguard reproduce replays it).")
#endif
      ;

#ifdef OCTOGUARD_PYTHON_ORACLE
  py::class_<oracle::Case>(mod, "Case", "A counterexample case file (docs/formats.md, octoguard-case/1).")
      .def_readonly("property", &oracle::Case::property)
      .def_property_readonly("cycles", [](const oracle::Case& c) { return c.steps.size(); })
      .def_property_readonly("primitives", [](const oracle::Case& c) { return c.prims.size(); })
      .def("replay", [](const oracle::Case& c) -> py::object {
        const auto d = oracle::Replay(c);
        if (!d) return py::none();
        py::dict out;
        out["cycle"] = d->cycle;
        out["what"] = d->what;
        return out;
      }, "The first divergence between the core and the exact oracle, or None.")
      .def("shrink", [](const oracle::Case& c) { return oracle::Shrink(c); }, "A smaller case that diverges the same way.")
      .def("to_json", [](const oracle::Case& c) { return oracle::WriteCase(c); })
      .def("__repr__", [](const oracle::Case& c) {
        return "<octoguard.Case " + c.property + ": " + std::to_string(c.prims.size()) + " primitives, " +
               std::to_string(c.steps.size()) + " cycles>";
      })
      .def("write", [](const oracle::Case& c, const std::string& path) { std::ofstream(path) << oracle::WriteCase(c); },
           py::arg("path"));
  mod.def("read_case", [](const std::string& path) {
    std::ifstream f(path);
    if (!f) Raise(path + ": cannot open the file");
    std::stringstream ss;
    ss << f.rdbuf();
    auto c = oracle::ParseCase(ss.str(), path);
    if (!c) Raise(c.error().message);
    return std::move(c).value();
  }, py::arg("path"), "Reads a case file; raises octoguard.Error with the located message.");
#endif

#ifdef OCTOGUARD_PYTHON_PLANTED_VIEW
  // The sanitizer build's negative control (ctest
  // python:negative:asan-catches-a-dangling-view): a view whose owner is
  // freed, then read by the module's (instrumented) code, the defect the
  // module's arrays must not have. ASan sees the reads of instrumented code
  // only: numpy's own reads of such a view would pass unseen, which is why
  // every array the module returns owns its memory (python:module checks
  // OWNDATA).
  mod.def("_planted_dangling_view", [] {
    auto* rows = new std::vector<double>(8, 1.0);
    py::array_t<double> view(static_cast<py::ssize_t>(rows->size()), rows->data(), py::none());  // no owner kept
    delete rows;
    return view;
  });
  mod.def("_planted_sum", [](py::array_t<double, py::array::c_style> a) {
    double sum = 0;
    for (py::ssize_t k = 0; k < a.size(); ++k) sum += a.data()[k];
    return sum;
  });
#endif
  mod.def("load_scene", [](const std::string& path) {
    auto s = LoadScene(path);
    if (!s) Raise(s.error().message);
    return PyScene{std::move(s).value()};
  }, py::arg("path"), "Reads a scene file (docs/formats.md); raises octoguard.Error with the located message.");

#ifdef OCTOGUARD_HAVE_URDF
  mod.def("load_urdf", [](const std::string& path, const std::map<std::string, std::string>& packages, const std::string& srdf,
                          const std::string& name, const std::string& prefix, double max_speed_mps,
                          const std::map<std::string, double>& joint_velocity, double cycle_s, double fit_slack_m,
                          int fit_max_primitives) {
    UrdfOptions u;
    u.fit_slack_m = fit_slack_m;
    u.fit_max_primitives = fit_max_primitives;
    u.robot_name = name;
    u.prefix = prefix;
    u.srdf = srdf;
    for (const auto& [k, v] : packages) u.packages.emplace_back(k, v);
    for (const auto& [k, v] : joint_velocity) u.joint_velocity.emplace_back(k, v);
    u.max_speed_mps = max_speed_mps;
    if (!(cycle_s >= 1e-5 && cycle_s <= 10.0)) Raise("load_urdf: cycle_s must be in [1e-05, 10] s");
    auto r = ImportUrdf(path, u);
    if (!r) Raise(r.error().message);
    PyScene out{SceneOfUrdf(r.value(), cycle_s), {}};
    out.scene.source = path;
    out.scene.notes = r.value().notes;
    for (const MeshFit& f : r.value().fits) {
      py::dict d;
      d["link"] = f.link;
      d["file"] = f.file;
      py::list parts;
      for (const MeshPart& p : f.parts) {
        py::dict pd;
        pd["primitive"] = p.primitive;
        pd["shape"] = p.shape;
        pd["volume_m3"] = p.volume_m3;
        parts.append(pd);
      }
      d["parts"] = parts;
      d["vertices"] = f.vertices;
      d["volume_m3"] = f.volume_m3;
      d["slack_m"] = f.slack_m;
      d["target_m"] = f.target_m;
      d["met"] = f.met;
      out.fits.push_back(d);
    }
    return out;
  }, py::arg("path"), py::arg("packages") = std::map<std::string, std::string>{}, py::arg("srdf") = "",
     py::arg("name") = "", py::arg("prefix") = "", py::arg("max_speed_mps") = 0.0,
     py::arg("joint_velocity") = std::map<std::string, double>{}, py::arg("cycle_s") = 0.01,
     py::arg("fit_slack_m") = 0.01, py::arg("fit_max_primitives") = 1,
     "Imports a URDF (packages {name: folder}, an SRDF's disabled pairs) as a scene of that robot alone, as "
     "`octoguard import` writes it; raises octoguard.Error with the located message.");
#endif

  py::class_<PyMonitor>(mod, "Monitor", "The monitor of one scene: forward kinematics, the index, the imminent pairs.")
      .def(py::init<const PyScene&, const std::string&>(), py::arg("scene"), py::arg("index") = "octree")
      .def_property_readonly("joint_names", [](const PyMonitor& m) { return m.monitor().JointNames(); })
      .def_property_readonly("primitive_names", [](const PyMonitor& m) { return m.monitor().PrimitiveNames(); })
      .def_property_readonly("buffer_m", [](const PyMonitor& m) { return m.monitor().Budget().buffer_m; })
      .def("step", &PyMonitor::Step, py::arg("q"), py::arg("poses") = py::none(), py::arg("t") = py::none(),
           "One cycle. poses: {movable object: 4 x 4 X_WO}. Returns {'cycle', 'pairs': [(a, b, gap_m, required_m)], "
           "'events': [dict]}.")
      .def_property_readonly("report_hash", &PyMonitor::ReportHash,
                             "The report hash of every event so far, as `octoguard run` prints it for the same cycles.")
      .def("render", &PyMonitor::Render, py::arg("octree") = false, py::arg("pair") = py::none(),
           py::arg("path") = py::none(),
           "The world after the last cycle as SVG text (written to path too when given): its imminent pairs "
           "highlighted, or pair=(a, b); octree draws the leaves.")
      .def("run", &PyMonitor::Run, py::arg("Q"), py::arg("times") = py::none(),
           "Every row of Q (cycles x joints) in one call; returns numpy arrays per cycle and per pair.")
      .def("_cpp_loop_seconds", &PyMonitor::CppLoopSeconds, py::arg("Q"),
           "Seconds the plain C++ loop of Monitor::Step takes over Q's rows (the benchmark's reference).")
      .def("__repr__", [](const PyMonitor& m) {
        return "<octoguard.Monitor " + std::to_string(m.monitor().JointNames().size()) + " joints, " +
               std::to_string(m.monitor().PrimitiveNames().size()) + " primitives>";
      });
}
