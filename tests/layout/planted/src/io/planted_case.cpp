// Planted I/O boundary violations (layout:kernel-boundary-catches-planted-violations):
// a file format that reaches into the oracle and CGAL. Not compiled.
#include "octoguard/io/case_file.h"  // allowed
#include <CGAL/Exact_rational.h>     // violation: CGAL
#include "replay.h"                  // violation: the oracle's header (no such file here)
