#pragma once
/// \file
/// \brief The wall clock the commands time their stages with (steady, so never set back).

#include <chrono>

namespace sensei::app {

using Clock = std::chrono::steady_clock;

/// Seconds (wall time) from `t0` to now.
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace sensei::app
