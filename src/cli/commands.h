// Subcommands of the octoguard command line.
#pragma once

namespace octoguard::cli {

/// Geometry self-check: the paper's primitive pairs on hand-computed cases.
/// Returns the process exit code (0: all agree).
int RunSelfCheck(bool verbose);

}  // namespace octoguard::cli
