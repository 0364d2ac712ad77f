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
#include <string>
#include <vector>

#include "octoguard/core/monitor.h"
#include "octoguard/io/scene_file.h"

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
