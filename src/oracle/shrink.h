// Shrinking a case file: the smallest case found that the replay
// (replay.h) still judges to diverge the same way.
#pragma once

#include "replay.h"

namespace octoguard::oracle {

/// Greedy minimization while Replay still diverges the same way (the same
/// kind of divergence, never a set-up failure): fewer cycles, fewer
/// primitives, fewer moves, then simpler numbers (coordinates rounded to
/// coarser dyadic grids). `rounds` gets the number of accepted reductions.
Case Shrink(const Case& c, int* rounds = nullptr);

}  // namespace octoguard::oracle
