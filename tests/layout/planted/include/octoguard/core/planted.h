// A kernel header that reaches a file format through a 0.1 umbrella header.
#pragma once
#include "octoguard/scene.h"
