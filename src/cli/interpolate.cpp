// `octoguard interpolate SCENE WAYPOINTS -o TRACE`: joint-space linear
// interpolation between waypoints, each segment slow enough that no point of
// any link exceeds its robot's speed bound and no joint its velocity limit.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "commands.h"
#include "octoguard/monitor.h"
#include "octoguard/scene.h"

namespace octoguard::cli {
namespace {

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) {
    while (!f.empty() && (f.back() == '\r' || f.back() == ' ')) f.pop_back();
    while (!f.empty() && f.front() == ' ') f.erase(f.begin());
    out.push_back(f);
  }
  return out;
}

}  // namespace

int RunInterpolate(const InterpolateOptions& o) {
  auto scene = LoadScene(o.scene);
  if (!scene) {
    std::fprintf(stderr, "octoguard: %s\n", scene.error().message.c_str());
    return 2;
  }
  const Scene& s = scene.value();
  auto budget = DeriveSafetyBudget(s);
  if (!budget) {
    std::fprintf(stderr, "octoguard: %s\n", budget.error().message.c_str());
    return 2;
  }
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
  std::ifstream in(o.waypoints);
  std::string line;
  std::vector<std::string> header;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    header = Split(line);
    break;
  }
  std::vector<int> col(names.size(), -1);
  int hold_col = -1;
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (header[c] == "hold_s") {
      hold_col = static_cast<int>(c);
      continue;
    }
    const auto it = std::find(names.begin(), names.end(), header[c]);
    if (it == names.end()) {
      std::fprintf(stderr, "octoguard: %s:%d: column \"%s\": the scene has no joint of that name\n", o.waypoints.c_str(),
                   lineno, header[c].c_str());
      return 2;
    }
    col[it - names.begin()] = static_cast<int>(c);
  }
  for (std::size_t j = 0; j < names.size(); ++j)
    if (col[j] < 0) {
      std::fprintf(stderr, "octoguard: %s: no column for joint \"%s\"\n", o.waypoints.c_str(), names[j].c_str());
      return 2;
    }
  std::vector<std::vector<double>> wp;
  std::vector<double> hold;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    const auto f = Split(line);
    if (f.size() != header.size()) {
      std::fprintf(stderr, "octoguard: %s:%d: expected %zu columns, got %zu\n", o.waypoints.c_str(), lineno, header.size(),
                   f.size());
      return 2;
    }
    std::vector<double> q(names.size());
    for (std::size_t j = 0; j < names.size(); ++j) {
      char* end = nullptr;
      q[j] = std::strtod(f[col[j]].c_str(), &end);
      if (end == f[col[j]].c_str() || *end != '\0' || !std::isfinite(q[j]) || q[j] < lower[j] || q[j] > upper[j]) {
        std::fprintf(stderr, "octoguard: %s:%d: %s = \"%s\" is not a joint position within its limits [%g, %g]\n",
                     o.waypoints.c_str(), lineno, names[j].c_str(), f[col[j]].c_str(), lower[j], upper[j]);
        return 2;
      }
    }
    wp.push_back(q);
    hold.push_back(hold_col >= 0 ? std::strtod(f[hold_col].c_str(), nullptr) : 0.0);
  }
  if (wp.empty()) {
    std::fprintf(stderr, "octoguard: %s: no waypoints\n", o.waypoints.c_str());
    return 2;
  }
  const double dt = s.timing.cycle_s;
  std::vector<std::vector<double>> rows{wp[0]};
  const auto hold_rows = [&](double seconds) {
    for (long k = 0; k < std::lround(std::ceil(seconds / dt)); ++k) rows.push_back(rows.back());
  };
  hold_rows(hold[0]);
  for (std::size_t w = 1; w < wp.size(); ++w) {
    // Duration: every joint within its velocity limit, and every robot's
    // points within its speed bound (sum_j |dq_j| R_j / T <= v), with 1 % margin.
    double T = 0;
    std::vector<double> path(s.robots.size(), 0.0);
    for (std::size_t j = 0; j < names.size(); ++j) {
      const double d = std::abs(wp[w][j] - wp[w - 1][j]);
      T = std::max(T, d / vel[j]);
      path[robot_of[j]] += d * reach[j];
    }
    for (std::size_t r = 0; r < s.robots.size(); ++r) T = std::max(T, path[r] / budget.value().robots[r].speed_mps);
    const long n = std::max(1L, std::lround(std::ceil(T * 1.01 / dt)));
    for (long k = 1; k <= n; ++k) {
      const double a = double(k) / double(n);
      std::vector<double> q(names.size());
      for (std::size_t j = 0; j < names.size(); ++j) q[j] = wp[w - 1][j] + a * (wp[w][j] - wp[w - 1][j]);
      rows.push_back(q);
    }
    hold_rows(hold[w]);
  }
  if (o.cycles > 0) {
    while (static_cast<int>(rows.size()) < o.cycles) rows.push_back(rows.back());
    rows.resize(o.cycles);
  }
  std::ofstream out(o.out);
  if (!out) {
    std::fprintf(stderr, "octoguard: %s: cannot write the file\n", o.out.c_str());
    return 2;
  }
  out << "time_s";
  for (const auto& n : names) out << "," << n;
  out << "\n";
  char buf[40];
  for (std::size_t k = 0; k < rows.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.17g", double(k) * dt);
    out << buf;
    for (const double v : rows[k]) {
      std::snprintf(buf, sizeof buf, "%.17g", v);
      out << "," << buf;
    }
    out << "\n";
  }
  std::printf("interpolate: %zu waypoints -> %zu cycles (%.2f s) in %s\n", wp.size(), rows.size(), static_cast<double>(rows.size()) * dt,
              o.out.c_str());
  return 0;
}

}  // namespace octoguard::cli
