// The steady clock for Monitor's deadline check (contract M6 of
// octoguard/core/monitor.h). The kernel reads no clock of its own: the
// caller passes this one in (`octoguard run`), or another (tests inject a
// clock that overruns on purpose).
#pragma once

#include <chrono>
#include <cstdint>

#include "octoguard/core/monitor.h"

namespace octoguard {

/// std::chrono::steady_clock in nanoseconds, as a MonitorClock.
inline MonitorClock SteadyMonitorClock() noexcept {
  MonitorClock c;
  c.now_ns = [](void*) noexcept -> std::int64_t {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  };
  return c;
}

}  // namespace octoguard
