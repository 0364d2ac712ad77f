// Waypoints to a trace (include/octoguard/io/waypoints.h).
#include "octoguard/io/waypoints.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace octoguard {
namespace {

bool ParseNumber(std::string_view f, double* x) {
  const auto r = std::from_chars(f.data(), f.data() + f.size(), *x);
  return r.ec == std::errc() && r.ptr == f.data() + f.size() && !f.empty();
}

bool Skipped(std::string_view ln) {
  if (!ln.empty() && ln[0] == '#') return true;
  return std::all_of(ln.begin(), ln.end(), [](char c) { return c == ' ' || c == '\t' || c == '\r'; });
}

// Hands rows on as they come; cuts at `limit` rows (0: no limit).
class Rows {
 public:
  Rows(const TraceRowSink& sink, double dt, long limit) : sink_(sink), dt_(dt), limit_(limit) {}
  [[nodiscard]] bool Full() const { return limit_ > 0 && rows_ >= limit_; }
  void Write(const std::vector<double>& q) {
    if (Full()) return;
    sink_(static_cast<double>(rows_) * dt_, q);
    ++rows_;
    if (&q != &last_) last_ = q;  // repeating the last row needs no copy
  }
  /// The last row written: holds and padding repeat it bit for bit.
  [[nodiscard]] const std::vector<double>& last() const { return last_; }
  [[nodiscard]] long rows() const { return rows_; }

 private:
  const TraceRowSink& sink_;
  double dt_;
  long limit_;
  long rows_ = 0;
  std::vector<double> last_;
};

}  // namespace

std::vector<WaypointJoint> WaypointJoints(const Scene& s) {
  std::vector<WaypointJoint> out;
  for (std::size_t r = 0; r < s.robots.size(); ++r) {
    const auto R = JointReach(s.robots[r]);
    for (std::size_t j = 0; j < s.robots[r].joints.size(); ++j) {
      const JointSpec& js = s.robots[r].joints[j];
      out.push_back({s.robots[r].name + "/" + js.name, js.lower, js.upper, js.velocity,
                     js.type == JointType::kPrismatic ? 1.0 : R[j], static_cast<int>(r)});
    }
  }
  return out;
}

std::vector<std::string> WaypointJointNames(const Scene& s) {
  std::vector<std::string> names;
  for (const WaypointJoint& j : WaypointJoints(s)) names.push_back(j.name);
  return names;
}

Result<InterpolationStats> InterpolateWaypoints(const Scene& s, LineSource& in, const std::string& source, long cycles,
                                                const TraceRowSink& sink) {
  auto budget = DeriveSafetyBudget(s);
  if (!budget) return budget.error();
  if (cycles < 0) return Error{"the number of cycles must not be negative"};
  const std::vector<WaypointJoint> joints = WaypointJoints(s);
  const std::vector<std::string> names = WaypointJointNames(s);
  const auto where = [&](int line) { return source + ":" + std::to_string(line) + ": "; };
  std::string_view ln;
  std::vector<std::string_view> f;
  for (;;) {
    auto more = in.Next(&ln);
    if (!more) return more.error();
    if (!more.value()) return Error{source + ": empty file: expected a header line naming the joint columns"};
    if (!Skipped(ln)) break;
  }
  const int header_line = in.line_no();
  SplitCsv(ln, &f);
  const std::vector<std::string> header(f.begin(), f.end());
  std::vector<int> col(names.size(), -1);
  int hold_col = -1;
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (std::count(header.begin(), header.end(), header[c]) > 1)
      return Error{where(header_line) + "column \"" + header[c] + "\" appears twice"};
    if (header[c] == "hold_s") {
      hold_col = static_cast<int>(c);
      continue;
    }
    const auto it = std::find(names.begin(), names.end(), header[c]);
    if (it == names.end()) return Error{where(header_line) + "column \"" + header[c] + "\": the scene has no joint of that name"};
    col[it - names.begin()] = static_cast<int>(c);
  }
  for (std::size_t j = 0; j < names.size(); ++j)
    if (col[j] < 0) return Error{source + ": no column for joint \"" + names[j] + "\""};

  const double dt = s.timing.cycle_s;
  Rows rows(sink, dt, cycles);
  std::vector<double> prev, q(names.size()), step(names.size()), path(s.robots.size());
  InterpolationStats stats;
  for (;;) {
    auto more = in.Next(&ln);
    if (!more) return more.error();
    if (!more.value()) break;
    if (Skipped(ln)) continue;
    const int line = in.line_no();
    SplitCsv(ln, &f);
    if (f.size() != header.size())
      return Error{where(line) + "expected " + std::to_string(header.size()) + " columns, got " + std::to_string(f.size())};
    for (std::size_t j = 0; j < names.size(); ++j) {
      const std::string_view v = f[col[j]];
      if (!ParseNumber(v, &q[j]) || !std::isfinite(q[j]) || q[j] < joints[j].lower || q[j] > joints[j].upper) {
        char b[64];
        std::snprintf(b, sizeof b, "[%g, %g]", joints[j].lower, joints[j].upper);
        return Error{where(line) + names[j] + " = \"" + std::string(v) + "\" is not a joint position within its limits " + b};
      }
    }
    double hold = 0;
    if (hold_col >= 0) {
      const std::string_view v = f[hold_col];
      if (!ParseNumber(v, &hold) || !std::isfinite(hold) || hold < 0 || hold > kMaxHoldS)
        return Error{where(line) + "hold_s = \"" + std::string(v) + "\" is not a pause in seconds (a number in [0, 86400])"};
    }
    if (prev.empty()) {
      rows.Write(q);
    } else {
      // Duration: every joint within its velocity limit, and every robot's
      // points within its speed bound (sum_j |dq_j| R_j / T <= v), with 1 % margin.
      double T = 0;
      std::fill(path.begin(), path.end(), 0.0);
      for (std::size_t j = 0; j < names.size(); ++j) {
        const double d = std::abs(q[j] - prev[j]);
        // A joint without a known velocity limit (NaN) is held by its robot's speed bound alone.
        if (std::isfinite(joints[j].velocity)) T = std::max(T, d / joints[j].velocity);
        path[joints[j].robot] += d * joints[j].reach_m;
      }
      for (std::size_t r = 0; r < s.robots.size(); ++r) T = std::max(T, path[r] / budget.value().robots[r].speed_mps);
      const double cycles_needed = std::ceil(T * 1.01 / dt);
      // A segment longer than a trace can hold (2^53 rows) cannot be made.
      if (!(cycles_needed < 9007199254740992.0))
        return Error{where(line) + "the segment to this waypoint needs more than 2^53 cycles"};
      const long n = std::max(1L, static_cast<long>(cycles_needed));
      for (long k = 1; k <= n && !rows.Full(); ++k) {
        const double a = double(k) / double(n);
        // Within [prev, q] however it rounds (so within the joint limits),
        // and the waypoint itself, bit for bit, at the end of the segment.
        for (std::size_t j = 0; j < names.size(); ++j)
          step[j] = k == n ? q[j]
                           : std::clamp(prev[j] + a * (q[j] - prev[j]), std::min(prev[j], q[j]), std::max(prev[j], q[j]));
        rows.Write(step);
      }
    }
    const auto holds = static_cast<long>(std::ceil(hold / dt));  // hold <= 86400 s: a whole number of cycles that fits
    for (long k = 0; k < holds && !rows.Full(); ++k) rows.Write(rows.last());
    prev = q;
    ++stats.waypoints;
  }
  if (stats.waypoints == 0) return Error{source + ": no waypoints"};
  while (cycles > 0 && rows.rows() < cycles) rows.Write(rows.last());
  stats.rows = rows.rows();
  return stats;
}

}  // namespace octoguard
