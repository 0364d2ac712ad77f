// Planted I/O boundary violation: a format header that includes the command's. Not compiled.
#pragma once
#include "../../../src/cli/commands.h"  // violation
