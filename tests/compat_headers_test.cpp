// The 0.1 include paths (include/octoguard/*.h) still compile and name the
// same types as the split headers (docs/architecture.md, "Include paths").
#include <type_traits>

#include <catch2/catch.hpp>

#include "octoguard/geometry.h"
#include "octoguard/index.h"
#include "octoguard/json.h"
#include "octoguard/monitor.h"
#include "octoguard/report.h"
#include "octoguard/result.h"
#include "octoguard/robot.h"
#include "octoguard/scene.h"
#include "octoguard/trace.h"

TEST_CASE("the 0.1 include paths reach the kernel and the file formats") {
  using namespace octoguard;
  STATIC_REQUIRE(std::is_class_v<Monitor>);
  STATIC_REQUIRE(std::is_class_v<TraceReader>);
  auto scene = ParseScene(R"({"workspace": {"origin_m": [0, 0, 0], "edge_m": 1}, "timing": {"cycle_s": 0.01}})", "compat.json");
  REQUIRE(scene.ok());
  CHECK(scene.value().edge_m == 1.0);
  CHECK(JsonQuote("a\"b") == "\"a\\\"b\"");
}
