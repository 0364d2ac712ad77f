// Shared by the reader fuzz targets: a failed check prints what and aborts,
// which libFuzzer (and the replay executable) reports as a finding.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace octoguard::fuzzing {

[[noreturn]] inline void Finding(const std::string& what) {
  std::fprintf(stderr, "reader fuzz finding: %s\n", what.c_str());
  std::abort();
}

/// Every rejection names its source (the file), so a user can find it.
inline void CheckLocated(const std::string& message, const std::string& source) {
  if (message.empty()) Finding("an empty error message");
  if (message.rfind(source + ":", 0) != 0 && message.rfind(source + " ", 0) != 0)
    Finding("an error that does not name the file first: " + message);
}

}  // namespace octoguard::fuzzing
