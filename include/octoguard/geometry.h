// The 0.1 include path; the header is octoguard/core/geometry.h (docs/architecture.md).
#pragma once
#include "octoguard/core/geometry.h"
