// Counterexample case files (docs/formats.md, "Case files"): a world, an
// index configuration and a motion, replayed with the core and the exact
// oracle side by side. The properties P3, P4 and P6 are checks of this replay,
// so a failing property and `octoguard reproduce` judge the same thing.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "octoguard/core/index.h"
#include "octoguard/core/result.h"

namespace octoguard::oracle {

struct Case {
  std::string property = "P4";  ///< which checks: P3 completeness, P4 pairs, P6 both + violations
  std::uint64_t seed = 0;       ///< the generator's seed, for the record
  IndexConfig config;
  std::vector<std::pair<Primitive, bool>> prims;  ///< unextended shape, moving
  std::vector<std::pair<int, int>> compatible;
  std::vector<std::vector<Move>> steps;

  [[nodiscard]] std::size_t NumMoves() const;
};

/// JSON; every double as a hex float string ("0x1.8p+0"), so it reads back bit-exact.
std::string WriteCase(const Case& c);
Result<Case> ParseCase(std::string_view text, const std::string& source);

struct Divergence {
  int cycle = -1;
  std::string what;  ///< the primitive, pair or leaf, the core's value and the exact rational
};

/// The first leaf that lacks a primitive meeting it exactly (completeness of
/// the index, REQ-IDX-3), described with the core's bounds and the exact
/// squared distance; nothing when every leaf is complete. The core's certified
/// lower bound settles the clear cases, the exact oracle the rest.
std::optional<std::string> FindMissingMember(const Index& ix);

/// Replays the case; the first disagreement between the core and the exact
/// oracle, or nothing when they agree at every cycle.
std::optional<Divergence> Replay(const Case& c);

/// Greedy minimization while Replay still diverges: fewer cycles, fewer
/// primitives, fewer moves, then simpler numbers (coordinates rounded to
/// coarser dyadic grids). `rounds` gets the number of accepted reductions.
Case Shrink(const Case& c, int* rounds = nullptr);

}  // namespace octoguard::oracle
