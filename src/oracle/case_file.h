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

struct Divergence {
  Divergence() = default;
  Divergence(int c, std::string w) : cycle(c), what(std::move(w)) {}
  int cycle = -1;
  std::string what;  ///< the primitive, pair or leaf, the core's value and the exact rational
  // The world at the divergence, for a picture (octoguard reproduce --picture).
  int a = -1, b = -1;               ///< the primitive(s) involved (b = -1: one primitive)
  std::optional<Cell> leaf;         ///< the leaf that lacks `a` (completeness)
  std::vector<Primitive> shapes;    ///< every primitive at that cycle, unextended
  std::vector<bool> moving;
  std::vector<double> extension_m;  ///< each primitive's extension (its buffer)
  std::vector<Cell> cells;          ///< the leaves that hold a and b
  std::string exact_squared;        ///< the exact squared core distance (pair, or primitive and leaf), "num/den"
};

/// The first leaf that lacks a primitive meeting it exactly (completeness of
/// the index, REQ-IDX-3), described with the core's bounds and the exact
/// squared distance; nothing when every leaf is complete. The core's certified
/// lower bound settles the clear cases, the exact oracle the rest.
std::optional<std::string> FindMissingMember(const Index& ix);

/// Replays the case; the first disagreement between the core and the exact
/// oracle, or nothing when they agree at every cycle.
std::optional<Divergence> Replay(const Case& c);

/// Greedy minimization while Replay still diverges the same way (the same
/// kind of divergence, never a set-up failure): fewer cycles, fewer
/// primitives, fewer moves, then simpler numbers (coordinates rounded to
/// coarser dyadic grids). `rounds` gets the number of accepted reductions.
Case Shrink(const Case& c, int* rounds = nullptr);

}  // namespace octoguard::oracle
