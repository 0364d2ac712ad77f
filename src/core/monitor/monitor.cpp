// The safety monitor: see include/octoguard/core/monitor.h.
#include "octoguard/core/monitor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace octoguard {

const char* ToString(MonitorEventKind k) noexcept {
  switch (k) {
    case MonitorEventKind::kImminentCollision: return "imminent-collision";
    case MonitorEventKind::kSpeedBound: return "speed-bound";
    case MonitorEventKind::kInputFault: return "input-fault";
    case MonitorEventKind::kOutsideWorkspace: return "outside-workspace";
    case MonitorEventKind::kIndexBudget: return "index-budget";
    case MonitorEventKind::kDeadline: return "deadline";
  }
  return "?";
}

namespace {

constexpr const char* kRigid = " (a finite translation and a rotation, orthonormal to 1e-9 with determinant > 0)";

bool IsMultiple(const Vec3& origin_m, double edge_m) {
  for (int a = 0; a < 3; ++a) {
    const double q = origin_m[a] / edge_m;
    if (q != std::floor(q)) return false;
  }
  return true;
}

// "workspace.origin_m (line 3)", or the bare path when the field has no line.
std::string Field(const Scene& scene, const char* path) {
  const int line = scene.LineOf(path);
  return line > 0 ? std::string(path) + " (line " + std::to_string(line) + ")" : std::string(path);
}

// The origin must lie on the minimum edge's grid (every cell boundary exact).
// The edge is derived, so the message names the fields the user set.
std::optional<Error> CheckOrigin(const Scene& scene, const SafetyBudget& b) {
  if (IsMultiple(scene.origin_m, b.min_edge_m)) return std::nullopt;
  const std::string why = scene.min_edge_m
                              ? "set by " + Field(scene, "octree.min_edge_m")
                              : "derived from " + Field(scene, "timing.cycle_s") + " and the speed bound " +
                                    Num(b.max_speed_mps) + " m/s (docs/safety-buffer.md)";
  return Error{scene.source + ": " + Field(scene, "workspace.origin_m") + ": [" + Num(scene.origin_m.x()) + ", " +
               Num(scene.origin_m.y()) + ", " + Num(scene.origin_m.z()) + "] m is not a multiple of the minimum node edge " +
               Num(b.min_edge_m) + " m, " + why + ": put the origin on a multiple of " + Num(b.min_edge_m) +
               " m (e.g. a whole number of metres), or fix octree.min_edge_m"};
}

}  // namespace

int DefaultNodeBudget(std::size_t primitives) {
  return static_cast<int>(std::clamp<std::size_t>(64 * primitives, 4096, std::size_t{1} << 22));
}
int DefaultEntryBudget(std::size_t primitives) {
  return static_cast<int>(std::clamp<std::size_t>(256 * primitives, 16384, std::size_t{1} << 24));
}

struct Monitor::Impl {
  Scene scene;
  SafetyBudget budget;
  Index index;
  struct Robot {
    int q_offset = 0;
    ForwardPlan plan;  // K1's per-joint decisions, made at Create
    std::vector<double> q;
    std::vector<Pose> X_WL;
    double speed_mps = 0;
  };
  struct Prim {
    std::string name;
    int robot = -1, link = -1, object = -1;
    Primitive shape_L;  // link or object frame
    Primitive shape_W;  // current, world
    bool moving = false;
    double speed_mps = 0;
    double extension_m = 0;
  };
  struct Object {
    int prim = -1;
    bool movable = false;
    int robot = -1, link = -1;  // attached to
    Pose X_LO = Pose::Identity();
    Pose X_WO = Pose::Identity();
  };
  std::vector<Robot> robots;
  std::vector<Prim> prims;
  std::vector<Object> objects;
  // The moving primitives and the movable objects, fixed at Create (only a
  // movable object can be attached): the cycle visits these, not the
  // thousands of static primitives a scene may hold.
  std::vector<int> moving_prims, movable_objects;
  std::vector<std::string> joint_names, prim_names;
  std::vector<Move> moves;
  std::vector<MonitorEvent> events;
  std::vector<std::uint64_t> speed_flag;  // cycle in which a primitive got a speed event
  std::uint64_t cycle = 0;
  MonitorClock clock;
  std::int64_t deadline_ns = 0;
  bool started = false;
  double prev_time = std::numeric_limits<double>::quiet_NaN();

  explicit Impl(Index ix) : index(std::move(ix)) {}

  void Push(const MonitorEvent& e) { events.push_back(e); }  // capacity reserved at Create

  int FindLink(int r, const std::string& link) const {
    const auto& links = scene.robots[r].links;
    for (std::size_t i = 0; i < links.size(); ++i)
      if (links[i].name == link) return static_cast<int>(i);
    return -1;
  }
};

Monitor::Monitor(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Monitor::Monitor(Monitor&&) noexcept = default;
Monitor& Monitor::operator=(Monitor&&) noexcept = default;
Monitor::~Monitor() = default;

Result<Monitor> Monitor::Create(const Scene& scene, const MonitorOptions& options) {
  // Every pose must be a rigid motion: a scaled or sheared one would change a
  // primitive's shape (a capsule's length, a box's faces) behind its radius.
  for (const auto& r : scene.robots) {
    if (!IsRigid(r.X_WB)) return Error{scene.source + ": robot \"" + r.name + "\": base pose is not a rigid motion" + kRigid};
    for (const auto& j : r.joints)
      if (!IsRigid(j.X_PJ))
        return Error{scene.source + ": robot \"" + r.name + "\", joint \"" + j.name + "\": origin is not a rigid motion" + kRigid};
  }
  for (const auto& o : scene.objects)
    if (!IsRigid(o.X_WO)) return Error{scene.source + ": object \"" + o.name + "\": pose is not a rigid motion" + kRigid};
  auto budget = DeriveSafetyBudget(scene);
  if (!budget) return budget.error();
  int e = 0;
  if (std::frexp(scene.edge_m, &e) != 0.5)
    return Error{scene.source + ": " + Field(scene, "workspace.edge_m") + " must be a power of two (e.g. 8 for a 6.35 m workspace), got " +
                 std::to_string(scene.edge_m)};
  std::size_t nprims = scene.objects.size(), njoints = 0, nmoving = 0;
  for (const auto& o : scene.objects) nmoving += o.movable ? 1 : 0;
  for (const auto& r : scene.robots) {
    njoints += r.joints.size();
    for (std::size_t l = 0; l < r.links.size(); ++l) {
      nprims += r.links[l].primitives.size();
      if (l > 0) nmoving += r.links[l].primitives.size();
    }
  }
  if (nprims > kMaxScenePrimitives)
    return Error{scene.source + ": the scene holds " + std::to_string(nprims) + " primitives, more than the " +
                 std::to_string(kMaxScenePrimitives) + " a scene may hold (docs/formats.md, \"Limits\")"};
  // Every reported pair has a moving member: at most m (n - m) + m (m - 1) / 2.
  const std::size_t max_pairs = nmoving * (nprims - nmoving) + nmoving * (nmoving - 1) / 2;
  IndexConfig ic;
  ic.strategy = options.strategy;
  ic.optimizations = options.optimizations;
  ic.grid_cells = options.grid_cells;
  ic.planted_skip_diagonal_neighbours = options.planted_skip_diagonal_neighbours;
  ic.planted_ignore_allowance = options.planted_ignore_allowance;
  ic.origin_m = scene.origin_m;
  ic.root_edge_m = scene.edge_m;
  ic.min_edge_m = budget.value().min_edge_m;
  ic.split_threshold = scene.split_threshold;
  ic.buffer_m = budget.value().buffer_m;
  ic.reserve_primitives = static_cast<int>(nprims) + 8;
  // The resource budget (X7, docs/formats.md "Limits"): reserved whole at
  // set-up, so that no cycle allocates and none can grow past it.
  ic.node_budget = scene.node_budget > 0 ? scene.node_budget : DefaultNodeBudget(nprims);
  ic.entry_budget = scene.entry_budget > 0 ? scene.entry_budget : DefaultEntryBudget(nprims);
  if (scene.entry_budget == 0 && options.strategy == Strategy::kGrid) {
    // The grid's cells are fixed: a primitive as wide as the workspace meets
    // G^2 of them, and every cell may hold one more.
    const auto g = static_cast<std::size_t>(std::max(options.grid_cells, 1));
    ic.entry_budget = static_cast<int>(std::min<std::size_t>(std::size_t{1} << 24,
                                                             static_cast<std::size_t>(ic.entry_budget) + g * g * g + nprims * g * g));
  }
  ic.reserve_nodes = ic.node_budget;
  ic.reserve_entries = ic.entry_budget;
  // The report's reservation: every possible pair, up to 2^20 (docs/formats.md, "Limits").
  ic.reserve_pairs = static_cast<int>(std::min<std::size_t>(std::max<std::size_t>(1024, max_pairs), std::size_t{1} << 20));
  if (auto bad = CheckOrigin(scene, budget.value())) return *bad;
  auto ix = Index::Create(ic);
  if (!ix) return Error{scene.source + ": " + ix.error().message};

  auto s = std::make_unique<Impl>(std::move(ix).value());
  s->scene = scene;
  s->budget = budget.value();
  // Robots at their home configuration (every joint at 0, clamped to its limits).
  int offset = 0;
  for (std::size_t r = 0; r < scene.robots.size(); ++r) {
    const RobotSpec& spec = scene.robots[r];
    Impl::Robot rb;
    rb.q_offset = offset;
    rb.q.resize(spec.joints.size());
    for (std::size_t j = 0; j < spec.joints.size(); ++j) {
      rb.q[j] = std::clamp(0.0, spec.joints[j].lower, spec.joints[j].upper);
      s->joint_names.push_back(spec.name + "/" + spec.joints[j].name);
    }
    offset += static_cast<int>(spec.joints.size());
    rb.X_WL.resize(spec.links.size());
    rb.plan = PlanForward(spec);
    Forward(spec, rb.plan, rb.q, rb.X_WL);
    rb.speed_mps = s->budget.robots[r].speed_mps;
    for (std::size_t l = 0; l < spec.links.size(); ++l) {
      for (const LinkPrimitive& lp : spec.links[l].primitives) {
        Impl::Prim p;
        p.name = lp.name;
        p.robot = static_cast<int>(r);
        p.link = static_cast<int>(l);
        p.shape_L = lp.shape_L;
        p.shape_W = Transformed(lp.shape_L, rb.X_WL[l]);
        p.moving = l > 0;  // the base link does not move
        p.speed_mps = rb.speed_mps;
        s->prims.push_back(p);
      }
    }
    s->robots.push_back(std::move(rb));
  }
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const SceneObject& so = scene.objects[o];
    Impl::Prim p;
    p.name = so.name;
    p.object = static_cast<int>(o);
    p.shape_L = so.shape_O;
    p.shape_W = Transformed(so.shape_O, so.X_WO);
    p.moving = so.movable;
    p.speed_mps = so.max_speed_mps > 0 ? so.max_speed_mps : s->budget.max_speed_mps;
    Impl::Object ob;
    ob.prim = static_cast<int>(s->prims.size());
    ob.movable = so.movable;
    ob.X_WO = so.X_WO;
    s->prims.push_back(p);
    s->objects.push_back(ob);
  }
  for (auto& p : s->prims) {
    p.extension_m = p.moving ? s->budget.buffer_m : 0.0;
    s->prim_names.push_back(p.name);
  }
  // The minimum edge: the smallest root / 2^k that is at least the largest
  // step (completeness, X3) and whose structure fits the node budget at the
  // home pose; a coarser edge keeps X3 (proofs/octree-completeness.md,
  // "Choosing the minimum edge"). Fixed by hand, it is never changed.
  for (;;) {
    auto built = Index::Create(ic);
    std::optional<Error> failed;
    if (!built) failed = built.error();
    for (std::size_t i = 0; !failed && i < s->prims.size(); ++i) {
      const auto& p = s->prims[i];
      auto id = built.value().Add(p.shape_W, p.moving ? Mobility::kMoving : Mobility::kStatic);
      if (!id) failed = Error{"primitive \"" + p.name + "\": " + id.error().message, id.error().budget};
    }
    if (failed && !failed->budget) return Error{scene.source + ": " + failed->message};
    const bool fits = !failed && !built.value().BudgetReached();
    const double coarser = 2 * ic.min_edge_m;
    const bool tree = options.strategy == Strategy::kOctree || options.strategy == Strategy::kRebuild ||
                      options.strategy == Strategy::kReinsert;
    const bool can_coarsen =
        tree && !scene.min_edge_m && coarser <= ic.root_edge_m && IsMultiple(ic.origin_m, coarser);
    if (fits || (!failed && !can_coarsen)) {  // a saturated structure at the coarsest edge is still complete
      s->index = std::move(built).value();
      s->budget.min_edge_m = ic.min_edge_m;
      break;
    }
    if (!can_coarsen)
      return Error{scene.source + ": the scene cannot be monitored by the " + ToString(options.strategy) +
                   " index within its resource budget (octree.node_budget " +
                   std::to_string(ic.node_budget) + ", octree.entry_budget " + std::to_string(ic.entry_budget) +
                   ", minimum edge " + Num(ic.min_edge_m) + " m): " + failed->message +
                   "; raise octree.entry_budget, or remove octree.min_edge_m so that a coarser edge can be chosen"};
    ic.min_edge_m = coarser;
  }
  // Compatibility: primitives of one link, and of a parent link and its child.
  for (std::size_t a = 0; a < s->prims.size(); ++a)
    for (std::size_t b = a + 1; b < s->prims.size(); ++b) {
      const auto& pa = s->prims[a];
      const auto& pb = s->prims[b];
      if (pa.robot < 0 || pa.robot != pb.robot) continue;
      // One link, or a parent and its child (consecutive links of a chain).
      const RobotSpec& spec = scene.robots[static_cast<std::size_t>(pa.robot)];
      const auto parent = [&](int l) { return l > 0 ? ParentLink(spec, static_cast<std::size_t>(l - 1)) : -1; };
      if (pa.link == pb.link || parent(pa.link) == pb.link || parent(pb.link) == pa.link)
        (void)s->index.SetCompatible(static_cast<PrimId>(a), static_cast<PrimId>(b));
    }
  const auto id_of = [&](const std::string& n) {
    return static_cast<int>(std::find(s->prim_names.begin(), s->prim_names.end(), n) - s->prim_names.begin());
  };
  for (const auto& [a, b] : scene.compatible) (void)s->index.SetCompatible(id_of(a), id_of(b));
  for (std::size_t i = 0; i < s->prims.size(); ++i)
    if (s->prims[i].moving) s->moving_prims.push_back(static_cast<int>(i));
  for (std::size_t o = 0; o < s->objects.size(); ++o)
    if (s->objects[o].movable) s->movable_objects.push_back(static_cast<int>(o));
  s->moves.reserve(s->prims.size());
  // The worst cycle's events (unit:M1 "the cycle with the most events..."):
  // every possible pair; per primitive a speed-bound, an outside-workspace
  // and a budget event; a fault per joint and per object pose (one pose per
  // object: more poses than objects may allocate); a few for the time stamp.
  s->events.reserve(static_cast<std::size_t>(ic.reserve_pairs) + 3 * s->prims.size() + njoints + s->objects.size() + 17);
  s->clock = options.clock;
  // The deadline in whole nanoseconds, rounded down: a cycle is late when it
  // takes longer than this (never later than the budget itself).
  s->deadline_ns = static_cast<std::int64_t>(std::floor(s->budget.deadline_s * 1e9));
  s->speed_flag.assign(s->prims.size(), ~std::uint64_t{0});
  Monitor m(std::move(s));
  for (std::size_t i = 0; i < scene.attachments.size(); ++i) {
    const Attachment& a = scene.attachments[i];
    for (std::size_t j = 0; j < i; ++j)
      if (scene.attachments[j].object == a.object)
        return Error{scene.source + ": object \"" + a.object + "\" is attached twice, to \"" + scene.attachments[j].robot + "/" +
                     scene.attachments[j].link + "\" and to \"" + a.robot + "/" + a.link +
                     "\"; an object is held by one link at a time"};
    auto r = m.Attach(a.object, a.robot, a.link);
    if (!r) return Error{scene.source + ": attachment of \"" + a.object + "\": " + r.error().message};
  }
  return m;
}

Result<bool> Monitor::Attach(const std::string& object, const std::string& robot, const std::string& link) {
  Impl& s = *impl_;
  int o = -1, r = -1;
  for (std::size_t i = 0; i < s.scene.objects.size(); ++i)
    if (s.scene.objects[i].name == object) o = static_cast<int>(i);
  for (std::size_t i = 0; i < s.scene.robots.size(); ++i)
    if (s.scene.robots[i].name == robot) r = static_cast<int>(i);
  if (o < 0) return Error{"no object named \"" + object + "\""};
  if (r < 0) return Error{"no robot named \"" + robot + "\""};
  if (!s.objects[o].movable) return Error{"object \"" + object + "\" is not movable (set \"movable\": true in the scene)"};
  const int l = s.FindLink(r, link);
  if (l < 0) return Error{"robot \"" + robot + "\" has no link named \"" + link + "\""};
  Impl::Object& ob = s.objects[o];
  ob.robot = r;
  ob.link = l;
  ob.X_LO = s.robots[r].X_WL[l].inverse() * ob.X_WO;
  for (std::size_t p = 0; p < s.prims.size(); ++p)
    if (s.prims[p].robot == r && s.prims[p].link == l)
      (void)s.index.SetCompatible(ob.prim, static_cast<PrimId>(p));
  return true;
}

Result<bool> Monitor::Detach(const std::string& object) {
  Impl& s = *impl_;
  for (std::size_t i = 0; i < s.scene.objects.size(); ++i)
    if (s.scene.objects[i].name == object) {
      s.objects[i].robot = s.objects[i].link = -1;
      return true;
    }
  return Error{"no object named \"" + object + "\""};
}

CycleReport Monitor::Step(std::span<const double> q, std::span<const ObjectPose> poses, double time_s) noexcept {
  Impl& s = *impl_;
  const bool clocked = s.clock.Set();
  const std::int64_t start_ns = clocked ? s.clock.now_ns(s.clock.context) : 0;
  CycleReport report = StepUnclocked(q, poses, time_s);
  if (!clocked) return report;
  report.elapsed_ns = s.clock.now_ns(s.clock.context) - start_ns;
  if (report.elapsed_ns > s.deadline_ns) {  // M6: the last event of the cycle
    s.Push({MonitorEventKind::kDeadline, -1, -1, -1, 0, 0, static_cast<double>(report.elapsed_ns) * 1e-9,
            s.budget.deadline_s, "the cycle's computation took longer than its deadline: T_r no longer holds, stop the robot",
            "s"});
    report.events = s.events;
  }
  return report;
}

CycleReport Monitor::StepUnclocked(std::span<const double> q, std::span<const ObjectPose> poses, double time_s) noexcept {
  Impl& s = *impl_;
  s.events.clear();
  s.moves.clear();
  const bool first = !s.started;
  const std::uint64_t cycle = first ? 0 : s.cycle + 1;
  s.cycle = cycle;
  s.started = true;
  const Timing& timing = s.scene.timing;

  // Time step.
  double dt = timing.cycle_s;
  if (!std::isnan(time_s)) {
    if (!std::isfinite(time_s)) {
      s.Push({MonitorEventKind::kInputFault, -1, -1, -1, 0, 0, time_s, 0, "time stamp is not finite", "s"});
    } else {
      if (!std::isnan(s.prev_time)) {
        const double step = time_s - s.prev_time;
        if (!(std::abs(step - timing.cycle_s) <= timing.time_tolerance * timing.cycle_s))
          s.Push({MonitorEventKind::kInputFault, -1, -1, -1, 0, 0, step, timing.cycle_s,
                  "time step far from the configured cycle", "s"});
        if (step > 0) dt = step;
      }
      s.prev_time = time_s;
    }
  }
  if (q.size() != s.joint_names.size()) {
    s.Push({MonitorEventKind::kInputFault, -1, -1, -1, 0, 0, static_cast<double>(q.size()),
            static_cast<double>(s.joint_names.size()), "wrong number of joint positions", ""});
    return CycleReport{cycle, s.events, Counters{}};
  }

  // Joints and kinematics. A robot with a non-finite joint keeps its pose.
  for (std::size_t r = 0; r < s.robots.size(); ++r) {
    Impl::Robot& rb = s.robots[r];
    const RobotSpec& spec = s.scene.robots[r];
    bool finite = true;
    for (std::size_t j = 0; j < spec.joints.size(); ++j) {
      const int g = rb.q_offset + static_cast<int>(j);
      const char* unit = spec.joints[j].type == JointType::kPrismatic ? "m" : "rad";
      const double v = q[g];
      if (!std::isfinite(v)) {
        finite = false;
        s.Push({MonitorEventKind::kInputFault, -1, -1, g, 0, 0, v, 0, "joint position is not finite", unit});
      } else if (v < spec.joints[j].lower - 1e-9 || v > spec.joints[j].upper + 1e-9) {
        s.Push({MonitorEventKind::kInputFault, -1, -1, g, 0, 0, v,
                v < spec.joints[j].lower ? spec.joints[j].lower : spec.joints[j].upper, "joint beyond its limit", unit});
      }
    }
    if (!finite) continue;
    for (std::size_t j = 0; j < spec.joints.size(); ++j) rb.q[j] = q[rb.q_offset + j];
    Forward(spec, rb.plan, rb.q, rb.X_WL);
  }
  // Objects: attached ones follow their link; movable ones take the input pose.
  for (const ObjectPose& op : poses) {
    if (op.object < 0 || op.object >= static_cast<int>(s.objects.size()) || !s.objects[op.object].movable ||
        !IsRigid(op.X_WO)) {
      s.Push({MonitorEventKind::kInputFault, -1, -1, -1, 0, 0, static_cast<double>(op.object), 0,
              "object pose for an unknown or fixed object, or not a rigid motion (finite, rotation orthonormal to 1e-9)", ""});
      continue;
    }
    if (s.objects[op.object].robot < 0) s.objects[op.object].X_WO = op.X_WO;
  }
  for (const int o : s.movable_objects) {
    Impl::Object& ob = s.objects[o];
    if (ob.robot >= 0) ob.X_WO = s.robots[ob.robot].X_WL[ob.link] * ob.X_LO;
  }

  // New shapes and the moves.
  for (const int pi : s.moving_prims) {
    const Impl::Prim& p = s.prims[static_cast<std::size_t>(pi)];
    const Pose& X = p.robot >= 0 ? s.robots[p.robot].X_WL[p.link] : s.objects[p.object].X_WO;
    s.moves.push_back(Move{static_cast<PrimId>(pi), Transformed(p.shape_L, X)});
  }

  const StepReport r = s.index.Step(s.moves);
  // The speed check (M2), before the index's events. The displacement is the
  // index's own (Index::StepDisplacement): the extended shape's, the same as
  // the shape's, since a primitive keeps its radius and the buffer is
  // constant. A move the index refused (a malformed shape: its bad-input
  // event follows) has none, NaN, and no speed event, as a NaN displacement
  // measured here would have.
  for (const Move& mv : s.moves) {
    Impl::Prim& p = s.prims[static_cast<std::size_t>(mv.id)];
    if (!first) {
      const double disp = s.index.StepDisplacement(mv.id);
      if (disp > p.speed_mps * dt * (1 + 1e-6) + 1e-12) {
        s.Push({MonitorEventKind::kSpeedBound, mv.id, -1, -1, 0, 0, disp / dt, p.speed_mps,
                "moved faster than the speed bound", "m/s"});
        s.speed_flag[static_cast<std::size_t>(mv.id)] = cycle;
      }
    }
    p.shape_W = mv.shape;
  }
  for (const IndexEvent& e : r.events) {
    switch (e.kind) {
      case EventKind::kOutsideWorkspace:
        s.Push({MonitorEventKind::kOutsideWorkspace, e.id, -1, -1, 0, 0, 0, e.bound_m, "left the workspace cube", "m"});
        break;
      case EventKind::kSpeedBound:
        if (!first && s.speed_flag[e.id] != cycle)
          s.Push({MonitorEventKind::kSpeedBound, e.id, -1, -1, 0, 0, e.value_m, e.bound_m,
                  "moved farther than the minimum node edge in one cycle", "m"});
        break;
      case EventKind::kBadInput:
        s.Push({MonitorEventKind::kInputFault, e.id, -1, -1, 0, 0, 0, 0, "malformed primitive", ""});
        break;
      case EventKind::kBudget:
        s.Push({MonitorEventKind::kIndexBudget, e.id, -1, -1, 0, 0, 0, 0,
                e.id < 0 ? "node budget used up: a split was refused (the check stays complete, slower)"
                         : "membership budget used up: tested against every primitive (complete, slower)",
                ""});
        break;
    }
  }
  for (const PairHit& h : r.pairs) {
    const double ext = s.prims[h.a].extension_m + s.prims[h.b].extension_m;
    s.Push({MonitorEventKind::kImminentCollision, h.a, h.b, -1, h.distance_m + ext, ext, 0, 0, "", "m"});
  }
  return CycleReport{cycle, s.events, r.counters};
}

const std::vector<std::string>& Monitor::JointNames() const noexcept { return impl_->joint_names; }
const std::vector<std::string>& Monitor::PrimitiveNames() const noexcept { return impl_->prim_names; }
const std::string& Monitor::PrimitiveName(int id) const { return impl_->prim_names.at(id); }
std::vector<std::pair<std::string, int>> Monitor::MovableObjects() const {
  std::vector<std::pair<std::string, int>> out;
  for (std::size_t o = 0; o < impl_->objects.size(); ++o)
    if (impl_->objects[o].movable) out.emplace_back(impl_->scene.objects[o].name, static_cast<int>(o));
  return out;
}
const SafetyBudget& Monitor::Budget() const noexcept { return impl_->budget; }
const Index& Monitor::index() const noexcept { return impl_->index; }
const Primitive& Monitor::ShapeOf(int id) const { return impl_->prims.at(id).shape_W; }
const Pose& Monitor::LinkPose(int robot, int link) const { return impl_->robots.at(robot).X_WL.at(link); }

}  // namespace octoguard
