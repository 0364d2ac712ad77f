// The paper's scenario (scenarios/paper) for the tests: the scene and its
// three recorded tasks, read with the located readers.
#pragma once

#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "octoguard/core/monitor.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/trace.h"

namespace octoguard::test {

inline const std::string kPaper = std::string(OCTOGUARD_SOURCE_DIR) + "/scenarios/paper/";

inline Scene Paper() {
  auto s = LoadScene(kPaper + "scene.json");
  REQUIRE(s.ok());
  return s.value();
}

/// Tasks 1 to 3, in the monitor's joint order.
inline std::vector<Trace> PaperTasks(const Monitor& m) {
  std::vector<Trace> out;
  for (const char* t : {"task1", "task2", "task3"}) {
    auto tr = LoadTrace(kPaper + t + ".csv", m.JointNames(), m.MovableObjects());
    REQUIRE(tr.ok());
    out.push_back(tr.value());
  }
  return out;
}

}  // namespace octoguard::test
