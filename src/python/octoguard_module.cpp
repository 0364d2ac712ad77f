// The Python module `octoguard` (docs/python.md): scenes, the monitor and
// its reports, with numpy arrays in and out. Built by pybind11 for Debian's
// python3; errors become octoguard.Error carrying the command line's located
// messages.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "octoguard/core/monitor.h"
#include "octoguard/io/scene_file.h"
#ifdef OCTOGUARD_PYTHON_ORACLE
#include <fstream>
#include <sstream>

#include "case_file.h"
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

// A scene as read from a file, kept with its path.
struct PyScene {
  Scene scene;
};

class PyMonitor {
 public:
  PyMonitor(const PyScene& s, const std::string& index) : monitor_(Create(s.scene, index)) {}

  std::size_t Joints() const { return monitor_.JointNames().size(); }

  // One cycle: q of shape (joints,); returns {"cycle", "pairs", "events"}.
  py::dict Step(py::array_t<double, py::array::c_style | py::array::forcecast> q, py::object t) {
    if (q.ndim() != 1 || static_cast<std::size_t>(q.shape(0)) != Joints())
      Raise("step: q must have shape (" + std::to_string(Joints()) + ",), one value per joint (Monitor.joint_names)");
    const double time = t.is_none() ? Monitor::kNoTime : t.cast<double>();
    const CycleReport r = monitor_.Step(std::span<const double>(q.data(), Joints()), {}, time);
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
  static Monitor Create(const Scene& s, const std::string& index) {
    MonitorOptions o;
    o.strategy = StrategyOf(index);
    auto m = Monitor::Create(s, o);
    if (!m) Raise(m.error().message);
    return std::move(m).value();
  }
  Monitor monitor_;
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
      .def_property_readonly("kind", [](const Primitive& p) {
        return p.kind == CoreKind::kBox ? "box" : p.kind == CoreKind::kSegment ? "capsule" : "sphere";
      })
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

  mod.def("load_scene", [](const std::string& path) {
    auto s = LoadScene(path);
    if (!s) Raise(s.error().message);
    return PyScene{std::move(s).value()};
  }, py::arg("path"), "Reads a scene file (docs/formats.md); raises octoguard.Error with the located message.");

  py::class_<PyMonitor>(mod, "Monitor", "The monitor of one scene: forward kinematics, the index, the imminent pairs.")
      .def(py::init<const PyScene&, const std::string&>(), py::arg("scene"), py::arg("index") = "octree")
      .def_property_readonly("joint_names", [](const PyMonitor& m) { return m.monitor().JointNames(); })
      .def_property_readonly("primitive_names", [](const PyMonitor& m) { return m.monitor().PrimitiveNames(); })
      .def_property_readonly("buffer_m", [](const PyMonitor& m) { return m.monitor().Budget().buffer_m; })
      .def("step", &PyMonitor::Step, py::arg("q"), py::arg("t") = py::none(),
           "One cycle. Returns {'cycle', 'pairs': [(a, b, gap_m, required_m)], 'events': [dict]}.")
      .def("run", &PyMonitor::Run, py::arg("Q"), py::arg("times") = py::none(),
           "Every row of Q (cycles x joints) in one call; returns numpy arrays per cycle and per pair.")
      .def("_cpp_loop_seconds", &PyMonitor::CppLoopSeconds, py::arg("Q"),
           "Seconds the plain C++ loop of Monitor::Step takes over Q's rows (the benchmark's reference).")
      .def("__repr__", [](const PyMonitor& m) {
        return "<octoguard.Monitor " + std::to_string(m.monitor().JointNames().size()) + " joints, " +
               std::to_string(m.monitor().PrimitiveNames().size()) + " primitives>";
      });
}
