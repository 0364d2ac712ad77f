// The 0.1 include path; the header is octoguard/core/index.h (docs/architecture.md).
#pragma once
#include "octoguard/core/index.h"
