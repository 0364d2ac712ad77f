// A planted kernel file for the negative control layout:kernel-boundary-catches-planted-violations:
// 6 violations here, 1 in include/octoguard/core/planted.h. Never built.
#include "octoguard/io/json.h"
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <nlohmann/json.hpp>
#include <fstream>
#include "../../../../../src/io/trace.h"
#include "octoguard/core/geometry.h"  // allowed
#include "planted_private.h"          // allowed: beside this file
#include <vector>                     // allowed
#include <Eigen/Core>                 // allowed

// A comment may say throw; code may not.
int Planted() { throw 1; }
