// The exact oracle: decides the geometry of the core's primitives exactly,
// with CGAL and GMP. This header speaks plain C++ and core types only; CGAL is
// included by oracle.cpp alone.
//
// Every double is a dyadic rational, and a box's vertices c + R (s . h) are
// sums of products of doubles, so they too are exact in CGAL::Gmpzf: the
// oracle judges exactly the geometry that the core's stored doubles define.
// Distances are compared squared, never through a square root.
#pragma once

#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "octoguard/core/geometry.h"

namespace octoguard::oracle {

/// The exact squared distance between the cores, as a double (rounded) and
/// as an exact rational in text ("num/den").
struct SquaredDistance {
  double approx = 0.0;
  std::string exact;
};
SquaredDistance CoreSquaredDistance(const Primitive& a, const Primitive& b);

/// Sign of (exact core distance - x), for x >= 0: -1, 0 or +1.
int CompareCoreDistance(const Primitive& a, const Primitive& b, double x);

/// Exactly: is the distance between the primitives (core distance minus both
/// radii) at most threshold_m? (D <= ra + rb + t, compared squared.)
bool Within(const Primitive& a, const Primitive& b, double threshold_m);

/// Exactly: does `inner` lie inside `outer` (both cores swept by their radii)?
/// True when every vertex of inner's core is within R - r of outer's core.
bool Inside(const Primitive& inner, const Primitive& outer);

/// Exactly: does the primitive (core swept by its radius) meet the closed cell?
bool MeetsCell(const Primitive& p, const Cell& cell);

/// The exact set of imminent-collision pairs (i < j) of a world state:
/// incompatible pairs, at least one moving, whose (extended) shapes meet.
std::vector<std::pair<int, int>> ImminentPairs(std::span<const Primitive> extended, std::span<const bool> moving,
                                               const std::function<bool(int, int)>& compatible);

}  // namespace octoguard::oracle
