#include "process_io.hpp"

#include <chrono>
#include <csignal>

#include <spdlog/spdlog.h>

#include "command_io.hpp"
#include "gk/processes/lcm_guard.hpp"

namespace gk::app {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void onProcessStopSignal(int /*sig*/) { g_stop = true; }

} // namespace

std::optional<Config> loadProcessConfig(const ProcessOptions& o) {
  std::optional<Config> config = loadCommandConfig(o.config);
  if (config && !o.lcm_url.empty()) config->lcm.url = o.lcm_url;
  if (config && o.seconds < 0.0) {
    spdlog::error("--seconds {} is negative", o.seconds);
    return std::nullopt;
  }
  return config;
}

std::unique_ptr<lcm::LCM> openLcm(const Config& config) {
  auto bus = std::make_unique<lcm::LCM>(config.lcm.url);
  if (!bus->good()) {
    spdlog::error("lcm.url {}: cannot open the LCM provider (for udpm, is multicast routed on this machine? "
                  "`ip route add 224.0.0.0/4 dev lo` on a machine without a network)",
                  config.lcm.url);
    return nullptr;
  }
  // liblcm 1.3.1 dies of one hostile fragment datagram: a kernel filter in front of it.
  if (std::string error; !guardLcmReceive(*bus, config.lcm.url, error))
    spdlog::warn("lcm.url {}: no filter in front of liblcm's receive socket ({}): a malformed LC03 fragment on "
                 "the group would crash this process",
                 config.lcm.url, error);
  return bus;
}

const std::atomic<bool>& stopRequested() { return g_stop; }

void installStopSignals() {
  struct sigaction sa {};
  sa.sa_handler = onProcessStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);  // a closed terminal or ssh session: park, do not drop the arm
}

double epochSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

bool timeUp(const ProcessOptions& o, double start) { return o.seconds > 0.0 && epochSeconds() - start >= o.seconds; }

} // namespace gk::app
