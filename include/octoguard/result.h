// The 0.1 include path; the header is octoguard/core/result.h (docs/architecture.md).
#pragma once
#include "octoguard/core/result.h"
