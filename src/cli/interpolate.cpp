// `octoguard interpolate SCENE WAYPOINTS -o TRACE`: joint-space linear
// interpolation between waypoints, each segment slow enough that no point of
// any link exceeds its robot's speed bound and no joint its velocity limit.
// Streams: one waypoint in memory at a time, each row written as it is made.
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "commands.h"
#include "octoguard/core/monitor.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/trace.h"

namespace octoguard::cli {
namespace {

constexpr double kMaxHoldS = 86400;  // a day: anything longer is not a pause

int Fail(const std::string& message) {
  std::fprintf(stderr, "octoguard: %s\n", message.c_str());
  return 2;
}

bool ParseNumber(std::string_view f, double* x) {
  const auto r = std::from_chars(f.data(), f.data() + f.size(), *x);
  return r.ec == std::errc() && r.ptr == f.data() + f.size() && !f.empty();
}

bool Skipped(std::string_view ln) {
  if (!ln.empty() && ln[0] == '#') return true;
  return std::all_of(ln.begin(), ln.end(), [](char c) { return c == ' ' || c == '\t' || c == '\r'; });
}

// Writes rows as they come; cuts at `limit` rows (0: no limit).
class RowWriter {
 public:
  RowWriter(std::FILE* f, double dt, long limit) : f_(f), dt_(dt), limit_(limit) {}
  bool Full() const { return limit_ > 0 && rows_ >= limit_; }
  void Write(const std::vector<double>& q) {
    if (Full()) return;
    std::fprintf(f_, "%.17g", static_cast<double>(rows_) * dt_);
    for (const double v : q) std::fprintf(f_, ",%.17g", v);
    std::fputc('\n', f_);
    ++rows_;
    if (&q != &last_) last_ = q;  // repeating the last row needs no copy
  }
  /// The last row written: holds and padding repeat it bit for bit.
  const std::vector<double>& last() const { return last_; }
  long rows() const { return rows_; }

 private:
  std::FILE* f_;
  double dt_;
  long limit_;
  long rows_ = 0;
  std::vector<double> last_;
};

}  // namespace

int RunInterpolate(const InterpolateOptions& o) {
  auto scene = LoadScene(o.scene);
  if (!scene) return Fail(scene.error().message);
  const Scene& s = scene.value();
  auto budget = DeriveSafetyBudget(s);
  if (!budget) return Fail(budget.error().message);
  // Joint names, velocity limits, reaches, and each joint's robot speed bound.
  std::vector<std::string> names;
  std::vector<double> vel, reach, lower, upper;
  std::vector<int> robot_of;
  for (std::size_t r = 0; r < s.robots.size(); ++r) {
    const auto R = JointReach(s.robots[r]);
    for (std::size_t j = 0; j < s.robots[r].joints.size(); ++j) {
      const JointSpec& js = s.robots[r].joints[j];
      names.push_back(s.robots[r].name + "/" + js.name);
      vel.push_back(js.velocity);
      reach.push_back(js.type == JointType::kPrismatic ? 1.0 : R[j]);
      lower.push_back(js.lower);
      upper.push_back(js.upper);
      robot_of.push_back(static_cast<int>(r));
    }
  }
  auto src = LineSource::OpenFile(o.waypoints);
  if (!src) return Fail(src.error().message);
  LineSource& in = src.value();
  const auto where = [&](int line) { return o.waypoints + ":" + std::to_string(line) + ": "; };
  std::string_view ln;
  std::vector<std::string_view> f;
  for (;;) {
    auto more = in.Next(&ln);
    if (!more) return Fail(more.error().message);
    if (!more.value()) return Fail(o.waypoints + ": empty file: expected a header line naming the joint columns");
    if (!Skipped(ln)) break;
  }
  const int header_line = in.line_no();
  SplitCsv(ln, &f);
  const std::vector<std::string> header(f.begin(), f.end());
  std::vector<int> col(names.size(), -1);
  int hold_col = -1;
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (std::count(header.begin(), header.end(), header[c]) > 1)
      return Fail(where(header_line) + "column \"" + header[c] + "\" appears twice");
    if (header[c] == "hold_s") {
      hold_col = static_cast<int>(c);
      continue;
    }
    const auto it = std::find(names.begin(), names.end(), header[c]);
    if (it == names.end())
      return Fail(where(header_line) + "column \"" + header[c] + "\": the scene has no joint of that name");
    col[it - names.begin()] = static_cast<int>(c);
  }
  for (std::size_t j = 0; j < names.size(); ++j)
    if (col[j] < 0) return Fail(o.waypoints + ": no column for joint \"" + names[j] + "\"");

  std::FILE* out = std::fopen(o.out.c_str(), "wb");
  if (!out) return Fail(o.out + ": cannot write the file: " + std::strerror(errno));
  std::fputs("time_s", out);
  for (const auto& n : names) std::fprintf(out, ",%s", n.c_str());
  std::fputc('\n', out);
  const double dt = s.timing.cycle_s;
  RowWriter rows(out, dt, o.cycles);
  std::vector<double> prev, q(names.size()), step(names.size());
  const auto close_with = [&](int code, const std::string& message) {
    std::fclose(out);
    std::remove(o.out.c_str());  // nothing half-written is left behind
    return Fail(message) * 0 + code;
  };
  long waypoints = 0;
  for (;;) {
    auto more = in.Next(&ln);
    if (!more) return close_with(2, more.error().message);
    if (!more.value()) break;
    if (Skipped(ln)) continue;
    const int line = in.line_no();
    SplitCsv(ln, &f);
    if (f.size() != header.size())
      return close_with(2, where(line) + "expected " + std::to_string(header.size()) + " columns, got " +
                               std::to_string(f.size()));
    for (std::size_t j = 0; j < names.size(); ++j) {
      const std::string_view v = f[col[j]];
      if (!ParseNumber(v, &q[j]) || !std::isfinite(q[j]) || q[j] < lower[j] || q[j] > upper[j]) {
        char b[64];
        std::snprintf(b, sizeof b, "[%g, %g]", lower[j], upper[j]);
        return close_with(2, where(line) + names[j] + " = \"" + std::string(v) +
                                 "\" is not a joint position within its limits " + b);
      }
    }
    double hold = 0;
    if (hold_col >= 0) {
      const std::string_view v = f[hold_col];
      if (!ParseNumber(v, &hold) || !std::isfinite(hold) || hold < 0 || hold > kMaxHoldS)
        return close_with(2, where(line) + "hold_s = \"" + std::string(v) +
                                 "\" is not a pause in seconds (a number in [0, 86400])");
    }
    if (prev.empty()) {
      rows.Write(q);
    } else {
      // Duration: every joint within its velocity limit, and every robot's
      // points within its speed bound (sum_j |dq_j| R_j / T <= v), with 1 % margin.
      double T = 0;
      std::vector<double> path(s.robots.size(), 0.0);
      for (std::size_t j = 0; j < names.size(); ++j) {
        const double d = std::abs(q[j] - prev[j]);
        T = std::max(T, d / vel[j]);
        path[robot_of[j]] += d * reach[j];
      }
      for (std::size_t r = 0; r < s.robots.size(); ++r) T = std::max(T, path[r] / budget.value().robots[r].speed_mps);
      const long n = std::max(1L, std::lround(std::ceil(T * 1.01 / dt)));
      for (long k = 1; k <= n && !rows.Full(); ++k) {
        const double a = double(k) / double(n);
        for (std::size_t j = 0; j < names.size(); ++j) step[j] = prev[j] + a * (q[j] - prev[j]);
        rows.Write(step);
      }
    }
    for (long k = 0; k < std::lround(std::ceil(hold / dt)) && !rows.Full(); ++k) rows.Write(rows.last());
    prev = q;
    ++waypoints;
  }
  if (waypoints == 0) return close_with(2, o.waypoints + ": no waypoints");
  while (o.cycles > 0 && rows.rows() < o.cycles) rows.Write(rows.last());
  const bool write_failed = std::ferror(out) != 0;
  const int saved = errno;
  if (std::fclose(out) != 0 || write_failed) {
    const std::string why = std::strerror(write_failed ? saved : errno);
    std::remove(o.out.c_str());
    return Fail(o.out + ": writing the trace failed: " + why);
  }
  std::printf("interpolate: %ld waypoints -> %ld cycles (%.2f s) in %s\n", waypoints, rows.rows(),
              static_cast<double>(rows.rows()) * dt, o.out.c_str());
  if (std::fflush(stdout) != 0) return Fail(std::string("writing to standard output failed: ") + std::strerror(errno));
  return 0;
}

}  // namespace octoguard::cli
