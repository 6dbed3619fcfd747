#pragma once
/// What the LCM processes' commands share: the configuration with --lcm-url applied, the
/// LCM instance, the stop signals and the wall clock they all run on.
#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "commands.hpp"

namespace gk::app {

/// The configuration of a process command with its --lcm-url applied; nullopt after logging.
std::optional<Config> loadProcessConfig(const ProcessOptions& o);
/// LCM on config.lcm.url; nullptr after logging why not.
std::unique_ptr<lcm::LCM> openLcm(const Config& config);
/// Set by SIGINT / SIGTERM once installStopSignals() has run.
const std::atomic<bool>& stopRequested();
void installStopSignals();
/// Seconds since the epoch: the clock of every message's times on one machine.
double epochSeconds();
/// Whether --seconds (0: no limit) has run out since `start` (epoch seconds).
bool timeUp(const ProcessOptions& o, double start);

} // namespace gk::app
