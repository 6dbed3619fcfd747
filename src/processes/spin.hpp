#pragma once
// Private to gk::processes: one wait for LCM traffic, then everything already queued.
#include <algorithm>
#include <cmath>

#include <lcm/lcm-cpp.hpp>

namespace gk::detail {

/// Waits up to `timeout` seconds for a message, then handles whatever else is queued (a
/// udpm socket hears every channel of its group, own publications included, and
/// handleTimeout takes one message a call). False if LCM failed.
inline bool spinLcm(lcm::LCM& lcm, double timeout) {
  int rc = lcm.handleTimeout(static_cast<int>(std::lround(std::max(0.0, timeout) * 1000.0)));
  for (int k = 0; rc > 0 && k < 10000; ++k) rc = lcm.handleTimeout(0);
  return rc >= 0;
}

} // namespace gk::detail
