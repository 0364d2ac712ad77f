// The 0.1 include path; the header is octoguard/io/json.h, target octoguard::io (docs/architecture.md).
#pragma once
#include "octoguard/io/json.h"
