// Counterexample case files (docs/formats.md, "Case files"): the format,
// read and written. A case is a world, an index configuration and a motion;
// the exact oracle replays it (src/oracle/replay.h) and shrinks it
// (src/oracle/shrink.h). The reader's errors are located like the scene
// reader's: file, line, column and JSON path.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "octoguard/core/index.h"
#include "octoguard/core/result.h"

namespace octoguard {

/// An operation between cycles (the index_ops fuzz target's sequences): it is
/// applied before the moves of its cycle. An added primitive takes the next
/// id (after the initial primitives and the earlier adds).
struct CaseOp {
  enum class Kind { kAdd, kRemove, kCompatible, kClearCompatible, kSplitThreshold };
  Kind kind = Kind::kAdd;
  Primitive shape;      ///< kAdd: unextended
  bool moving = false;  ///< kAdd
  int a = -1, b = -1;   ///< kRemove: a; kCompatible, kClearCompatible: a and b
  int n = 0;            ///< kSplitThreshold: the new N
};

struct Case {
  /// Which checks: P3 completeness, P4 pairs, P6 both + violations; X1 the
  /// pairs equal those of a reference index (naive, every optimization off,
  /// no budget) replayed beside it. Validate() is checked after every cycle.
  std::string property = "P4";
  std::uint64_t seed = 0;       ///< the generator's seed, for the record
  IndexConfig config;
  std::vector<std::pair<Primitive, bool>> prims;  ///< unextended shape, moving
  std::vector<std::pair<int, int>> compatible;
  std::vector<std::vector<Move>> steps;
  std::vector<std::vector<CaseOp>> ops;  ///< per cycle, before its moves; empty, or one list per cycle

  [[nodiscard]] std::size_t NumMoves() const;
  [[nodiscard]] std::size_t NumOps() const;
};

/// JSON; every double as a hex float string ("0x1.8p+0"), so it reads back bit-exact.
std::string WriteCase(const Case& c);
Result<Case> ParseCase(std::string_view text, const std::string& source);

/// The switches a case file without "optimizations" (or without one of its
/// keys) stands for: every switch on and the paying split rule off, the
/// defaults when the format was fixed; no enlarged memberships, no
/// candidate lists, restructuring at once.
Optimizations CaseFileOptimizations();

}  // namespace octoguard
