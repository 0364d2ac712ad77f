// The 0.1 include path; the header is octoguard/io/trace.h, target octoguard::io (docs/architecture.md).
#pragma once
#include "octoguard/io/trace.h"
