// The case file texts and helpers the case file tests share
// (tests/case_format_test.cpp, the format alone; tests/case_file_test.cpp,
// with the replay against the exact oracle).
#pragma once

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>

#include "octoguard/io/case_file.h"

namespace octoguard::test {

inline const char* kCase = R"({
  "format": "octoguard-case/1",
  "property": "P4",
  "seed": 7,
  "config": {"strategy": "octree", "origin_m": ["-0x1p+2", "-0x1p+2", "-0x1p+2"], "root_edge_m": "0x1p+3",
             "min_edge_m": "0x1p+0", "split_threshold": 1, "buffer_m": "0x0p+0", "speed_guard": true},
  "primitives": [
    {"moving": true, "shape": {"kind": "sphere", "a": ["0x1p-1", "0x0p+0", "0x0p+0"], "radius": "0x1p-3"}},
    {"moving": false, "shape": {"kind": "sphere", "a": ["0x1p+0", "0x0p+0", "0x0p+0"], "radius": "0x1p-3"}}
  ],
  "compatible": [],
  "steps": [
    [{"id": 0, "shape": {"kind": "sphere", "a": ["0x1p-1", "0x1p-4", "0x0p+0"], "radius": "0x1p-3"}}]
  ]
})";

// `text` with its first `from` replaced by `to`.
inline std::string Edited(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  return text;
}

inline std::string With(const std::string& from, const std::string& to) { return Edited(kCase, from, to); }

inline std::string Err(const std::string& text) {
  auto c = ParseCase(text, "case.json");
  return c.ok() ? "(no error)" : c.error().message;
}

// A file of the source tree, whole (tests/inputs, tests/regression).
inline std::string ReadSource(const std::string& relative) {
  std::ifstream in(std::string(OCTOGUARD_SOURCE_DIR) + "/" + relative);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Every kind of operation between cycles: an add mid-run, a compatible pair,
// a change of N, a remove; property X1 (beside the reference).
inline const char* kOpsCase = R"({
  "format": "octoguard-case/1",
  "property": "X1",
  "seed": 0,
  "config": {"strategy": "octree", "origin_m": ["-0x1p+2", "-0x1p+2", "-0x1p+2"], "root_edge_m": "0x1p+3",
             "min_edge_m": "0x1p-1", "split_threshold": 1, "buffer_m": "0x1p-4", "speed_guard": true, "grid_cells": 4},
  "primitives": [
    {"moving": true, "shape": {"kind": "sphere", "a": ["0x1p-1", "0x0p+0", "0x0p+0"], "radius": "0x1p-3"}},
    {"moving": false, "shape": {"kind": "sphere", "a": ["0x1p+0", "0x0p+0", "0x0p+0"], "radius": "0x1p-3"}}
  ],
  "compatible": [],
  "steps": [
    [{"id": 0, "shape": {"kind": "sphere", "a": ["0x1.2p-1", "0x0p+0", "0x0p+0"], "radius": "0x1p-3"}}],
    {"ops": [{"add": {"moving": true, "shape": {"kind": "capsule", "a": ["0x1p+0", "0x1p-2", "0x0p+0"], "b": ["0x1p+0", "0x1p-1", "0x0p+0"], "radius": "0x1p-4"}}},
             {"compatible": [0, 2]}, {"split_threshold": 3}],
     "moves": [{"id": 2, "shape": {"kind": "capsule", "a": ["0x1p+0", "0x1p-3", "0x0p+0"], "b": ["0x1p+0", "0x1p-1", "0x0p+0"], "radius": "0x1p-4"}}]},
    {"ops": [{"remove": 1}, {"incompatible": [0, 2]}],
     "moves": [{"id": 0, "shape": {"kind": "sphere", "a": ["0x1.4p-1", "0x0p+0", "0x0p+0"], "radius": "0x1p-3"}}]}
  ]
})";

inline std::string OpsErr(const std::string& from, const std::string& to) { return Err(Edited(kOpsCase, from, to)); }

}  // namespace octoguard::test
