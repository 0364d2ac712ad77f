// `octoguard reproduce CASE [--shrink OUT]`.
#include <cstdio>
#include <fstream>

#include "case_file.h"
#include "commands.h"
#include "octoguard/io/scene_file.h"

namespace octoguard::cli {
namespace {

void Sizes(const char* label, const oracle::Case& c) {
  std::printf("%s: %zu primitives, %zu cycles, %zu moves\n", label, c.prims.size(), c.steps.size(), c.NumMoves());
}

}  // namespace

int RunReproduce(const std::string& case_path, const std::string& shrink_out) {
  auto text = ReadFile(case_path);
  if (!text) {
    std::fprintf(stderr, "octoguard: %s\n", text.error().message.c_str());
    return 2;
  }
  auto c = oracle::ParseCase(text.value(), case_path);
  if (!c) {
    std::fprintf(stderr, "octoguard: %s\n", c.error().message.c_str());
    return 2;
  }
  std::printf("case %s: property %s, seed %llu, index %s, N %d, min edge %g m, buffer %g m, guard %s\n",
              case_path.c_str(), c.value().property.c_str(), static_cast<unsigned long long>(c.value().seed),
              ToString(c.value().config.strategy), c.value().config.split_threshold, c.value().config.min_edge_m,
              c.value().config.buffer_m, c.value().config.speed_guard ? "on" : "off");
  Sizes("size", c.value());
  const auto d = oracle::Replay(c.value());
  if (!d) {
    std::printf("agree: the core and the exact oracle agree at every cycle\n");
    if (!shrink_out.empty()) std::printf("nothing to shrink\n");
    return 0;
  }
  std::printf("first divergence at cycle %d: %s\n", d->cycle, d->what.c_str());
  if (!shrink_out.empty()) {
    int rounds = 0;
    const oracle::Case small = oracle::Shrink(c.value(), &rounds);
    std::ofstream(shrink_out) << oracle::WriteCase(small);
    std::printf("shrunk in %d accepted reductions\n", rounds);
    Sizes("shrunk size", small);
    const auto ds = oracle::Replay(small);
    std::printf("shrunk case diverges at cycle %d: %s\n", ds ? ds->cycle : -1, ds ? ds->what.c_str() : "(none)");
    std::printf("written to %s\n", shrink_out.c_str());
  }
  return 1;
}

}  // namespace octoguard::cli
