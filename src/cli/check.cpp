// `octoguard check SCENE [--samples N] [--seed S]`: checks a scene before it
// is used. Lists the incompatible pairs that already overlap in the home pose
// (every joint at 0, clamped to its limits) and, by sampling configurations
// uniformly within the joint limits as MoveIt's setup assistant does for an
// SRDF, the pairs that collide in every sample (parts that touch by design:
// propose them as compatible) and those that collide in some.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <vector>

#include "commands.h"
#include "octoguard/core/monitor.h"
#include "octoguard/io/report.h"
#include "octoguard/io/scene_file.h"

namespace octoguard::cli {

int RunCheck(const CheckOptions& o) {
  auto scene = LoadScene(o.scene);
  if (!scene) {
    std::fprintf(stderr, "octoguard: %s\n", scene.error().message.c_str());
    return 2;
  }
  const Scene& s = scene.value();
  auto monitor = Monitor::Create(s);
  if (!monitor) {
    std::fprintf(stderr, "octoguard: %s\n", monitor.error().message.c_str());
    return 2;
  }
  Monitor& m = monitor.value();
  const SafetyBudget& b = m.Budget();
  std::printf("check %s: %zu robots, %zu joints, %zu primitives; buffer %.5f m, minimum node edge %.5f m%s\n",
              o.scene.c_str(), s.robots.size(), m.JointNames().size(), m.PrimitiveNames().size(), b.buffer_m,
              b.min_edge_m, b.min_edge_m > b.speed_min_edge_m ? " (raised to fit the node budget)" : "");
  std::vector<double> lower, upper, q;
  for (const auto& r : s.robots)
    for (const auto& j : r.joints) {
      // A continuous joint (no limits) is sampled over one turn.
      lower.push_back(std::isfinite(j.lower) ? j.lower : -M_PI);
      upper.push_back(std::isfinite(j.upper) ? j.upper : M_PI);
      q.push_back(std::clamp(0.0, j.lower, j.upper));
    }
  // The home pose: overlaps of the unextended shapes (gap <= 0).
  const CycleReport home = m.Step(q);
  long overlaps = 0;
  for (const MonitorEvent& e : home.events)
    if (e.kind == MonitorEventKind::kImminentCollision && e.distance_m <= 0) {
      if (overlaps++ == 0) std::printf("incompatible pairs that overlap in the home pose:\n");
      std::printf("  %s <-> %s  gap %.6f m\n", EscapeLine(m.PrimitiveName(e.a)).c_str(),
                  EscapeLine(m.PrimitiveName(e.b)).c_str(), e.distance_m);
    }
  if (overlaps == 0) std::printf("home pose: no incompatible pair overlaps\n");
  // Sampled configurations: how often each pair overlaps (gap <= 0).
  std::mt19937_64 rng(o.seed);
  std::map<std::pair<int, int>, long> hits;
  for (int k = 0; k < o.samples; ++k) {
    for (std::size_t j = 0; j < q.size(); ++j) q[j] = std::uniform_real_distribution<double>(lower[j], upper[j])(rng);
    const CycleReport r = m.Step(q);  // jumps between samples are speed-bound events: ignored here
    for (const MonitorEvent& e : r.events)
      if (e.kind == MonitorEventKind::kImminentCollision && e.distance_m <= 0) ++hits[{e.a, e.b}];
  }
  std::vector<std::pair<int, int>> always;
  long sometimes = 0;
  for (const auto& [pair, n] : hits) {
    if (n == o.samples) always.push_back(pair);
    else ++sometimes;
  }
  std::printf("sampled %d configurations within the joint limits (seed %llu): %zu pairs overlap in every one, "
              "%ld in some\n",
              o.samples, static_cast<unsigned long long>(o.seed), always.size(), sometimes);
  if (!always.empty()) {
    std::printf("pairs that overlap in every sample (parts that touch by design?); if so, add them to the scene:\n");
    std::printf("  \"compatible\": [");
    for (std::size_t i = 0; i < always.size(); ++i)
      std::printf("%s[%s, %s]", i ? ", " : "", JsonQuote(m.PrimitiveName(always[i].first)).c_str(),
                  JsonQuote(m.PrimitiveName(always[i].second)).c_str());
    std::printf("]\n");
  }
  if (sometimes > 0) {
    std::printf("pairs that overlap in some samples (real collisions the monitor will warn about):\n");
    int shown = 0;
    for (const auto& [pair, n] : hits)
      if (n < o.samples && shown++ < 20)
        std::printf("  %s <-> %s  in %ld of %d\n", EscapeLine(m.PrimitiveName(pair.first)).c_str(),
                    EscapeLine(m.PrimitiveName(pair.second)).c_str(), n, o.samples);
  }
  if (std::fflush(stdout) != 0) return 2;
  return (overlaps > 0 || !always.empty()) ? 1 : 0;
}

}  // namespace octoguard::cli
