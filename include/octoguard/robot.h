// The 0.1 include path; the header is octoguard/core/robot.h (docs/architecture.md).
#pragma once
#include "octoguard/core/robot.h"
