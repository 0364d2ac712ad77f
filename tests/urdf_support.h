// The robots of scenarios/robots, for the URDF import's tests.
#pragma once

#include <catch2/catch.hpp>
#include <string>
#include <utility>
#include <vector>

#include "octoguard/io/urdf.h"

namespace octoguard::test {

inline const std::string kRobots = std::string(OCTOGUARD_SOURCE_DIR) + "/scenarios/robots";
inline const std::string kIiwa = kRobots + "/kuka_iiwa14/manipulation/models/iiwa_description/urdf/";
inline const std::string kPandaMoveit = kRobots + "/franka_panda/moveit_resources/";
inline const std::string kPandaSrdf = kPandaMoveit + "panda_moveit_config/config/panda.srdf";

struct RobotCase {
  std::string label, urdf, srdf;
  std::vector<std::pair<std::string, std::string>> packages;
  std::size_t links, joints, primitives, meshes;
};

inline std::vector<RobotCase> AllRobots() {
  const std::vector<std::pair<std::string, std::string>> drake = {{"drake", kRobots + "/kuka_iiwa14"}};
  const std::vector<std::pair<std::string, std::string>> panda = {
      {"moveit_resources_panda_description", kPandaMoveit + "panda_description"}};
  return {
      {"iiwa14 primitive", kIiwa + "iiwa14_primitive_collision.urdf", "", drake, 8, 7, 8, 2},
      {"iiwa14 spheres", kIiwa + "iiwa14_spheres_collision.urdf", "", drake, 8, 7, 13, 0},
      {"dual iiwa14", kIiwa + "dual_iiwa14_polytope_collision.urdf", "", drake, 15, 14, 2, 2},
      {"panda moveit", kPandaMoveit + "panda_description/urdf/panda.urdf", kPandaSrdf, panda, 10, 9, 11, 11},
      {"panda drake", kRobots + "/franka_panda/drake/manipulation/models/franka_description/urdf/panda_arm_hand.urdf",
       kPandaSrdf, {}, 10, 9, 66, 0},
      {"ur10e", kRobots + "/ur10e/ur_description/ur10e.urdf", "", {}, 7, 6, 7, 7},
  };
}

inline UrdfRobot Import(const RobotCase& rc, bool keep_vertices = false, int fit_max_primitives = 1) {
  UrdfOptions o;
  o.packages = rc.packages;
  o.srdf = rc.srdf;
  o.keep_mesh_vertices = keep_vertices;
  o.fit_max_primitives = fit_max_primitives;
  auto r = ImportUrdf(rc.urdf, o);
  INFO(rc.label << ": " << (r ? "" : r.error().message));
  REQUIRE(r);
  return std::move(r).value();
}


}  // namespace octoguard::test
