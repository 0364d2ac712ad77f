// The 0.1 include path; the header is octoguard/core/monitor.h (docs/architecture.md).
#pragma once
#include "octoguard/core/monitor.h"
