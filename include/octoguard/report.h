// The 0.1 include path; the header is octoguard/io/report.h, target octoguard::io (docs/architecture.md).
#pragma once
#include "octoguard/io/report.h"
