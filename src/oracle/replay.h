// The replay of a case file (octoguard/io/case_file.h) with the core and the
// exact oracle side by side. The properties P3, P4 and P6 are checks of this
// replay, so a failing property and `octoguard reproduce` judge the same
// thing.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "octoguard/core/index.h"
#include "octoguard/io/case_file.h"

namespace octoguard::oracle {

// The format is I/O (octoguard/io/case_file.h); the oracle's code names it
// as its own.
using octoguard::Case;
using octoguard::CaseFileOptimizations;
using octoguard::CaseOp;
using octoguard::ParseCase;
using octoguard::WriteCase;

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

}  // namespace octoguard::oracle
