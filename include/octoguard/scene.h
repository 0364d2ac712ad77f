// The 0.1 include path: the Scene type is octoguard/core/scene.h (kernel), its
// file reader octoguard/io/scene_file.h (target octoguard::io); docs/architecture.md.
#pragma once
#include "octoguard/core/scene.h"
#include "octoguard/io/scene_file.h"
