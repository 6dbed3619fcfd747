// `goalkeeper bench servo`: the arm's control cycle (positions read, goals written) through
// the real driver, a real serial port and the emulated servos on a pseudo-terminal, timed on
// the client's side, against the wire time the emulator's byte accounting gives the same
// cycle (measured in the same run): what a control loop on this machine can count on.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "command_io.hpp"
#include "commands.hpp"
#include "gk/config/config.hpp"
#include "gk/drivers/dynamixel/emulated_arm_bus.hpp"
#include "gk/drivers/dynamixel/emulator.hpp"
#include "gk/drivers/dynamixel/pty_emulator.hpp"
#include "gk/drivers/dynamixel/serial_port.hpp"
#include "gk/drivers/dynamixel/servo_bus.hpp"

namespace gk::app {

int runBenchServo(const BenchServoOptions& options) {
  const std::optional<Config> loaded = loadCommandConfig(options.config);
  if (!loaded) return kExitUsage;
  const ArmConfig& arm = loaded->arm;
  if (options.cycles < 10) {
    spdlog::error("--cycles: {} is fewer than 10 cycles", options.cycles);
    return kExitUsage;
  }
  const dxl::Protocol mx = options.protocol == 2 ? dxl::Protocol::V2 : dxl::Protocol::V1;
  try {
    // The reference: one cycle's bus time by the emulator's own accounting (bytes at the
    // baud rate, Return Delay Time 0), on an in-memory link.
    dxl::EmulatedArmBusOptions eo;
    eo.mx28_protocol = mx;
    eo.baud = options.baud;
    dxl::EmulatedArmBus memory(arm, eo);
    memory.setTime(1.0);
    JointAngles q;
    if (!memory.readPositions(q).ok() || !memory.writeGoals(q).ok()) throw std::runtime_error("the in-memory cycle failed");
    const double wire = memory.busClock() - 1.0;

    dxl::EmulatedBus bus(options.baud);
    for (const JointConfig* j : {&arm.shoulder, &arm.elbow, &arm.wrist}) {
      dxl::EmulatedServo& s = bus.add(dxl::modelKindFor(j->model, mx), static_cast<std::uint8_t>(j->id), *j);
      s.setValue("baud_rate", *dxl::baudRegisterFor(s.model(), options.baud));
    }
    dxl::PtyEmulator pty(bus);
    dxl::SerialPort port(pty.path(), options.baud);
    dxl::DynamixelBusOptions o;
    o.mx28_protocol = mx;
    o.client.extra_timeout = options.timeout_ms * 1e-3;
    dxl::DynamixelServoBus driver(port, arm, o);
    const BusResult up = driver.connect();
    if (!up.ok()) throw std::runtime_error("bring-up: " + up.detail);
    std::vector<double> cycle;
    cycle.reserve(static_cast<std::size_t>(options.cycles));
    int failed = 0;
    for (int k = 0; k < options.cycles; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const BusResult r = driver.readPositions(q);
      const BusResult w = driver.writeGoals(q);
      cycle.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (!r.ok() || !w.ok()) ++failed;
    }
    (void)driver.setTorque(false);
    std::sort(cycle.begin(), cycle.end());
    const auto at = [&](double f) { return cycle[static_cast<std::size_t>(f * static_cast<double>(cycle.size() - 1))]; };
    const double period = 1.0 / arm.control_rate;
    std::string out = fmt::format(
        "bench servo: {} control cycles (positions read, goals written), MX-28 protocol {}, {} bps, "
        "through the driver, a serial port and the emulator on a pty\n",
        options.cycles, options.protocol, options.baud);
    out += fmt::format("wire time of one cycle (the emulator's byte accounting): {:.3f} ms\n", 1e3 * wire);
    out += fmt::format("client-side cycle, ms: median {:.3f}  p90 {:.3f}  p99 {:.3f}  max {:.3f}\n", 1e3 * at(0.5),
                       1e3 * at(0.9), 1e3 * at(0.99), 1e3 * cycle.back());
    out += fmt::format("median / wire time: {:.2f}; the control period at arm.control_rate {} Hz is {:.3f} ms: "
                       "median headroom {:.0f} %, cycles over it {}\n",
                       at(0.5) / wire, arm.control_rate, 1e3 * period, 100.0 * (1.0 - at(0.5) / period),
                       std::count_if(cycle.begin(), cycle.end(), [&](double c) { return c > period; }));
    if (failed > 0)
      out += fmt::format("cycles with a bus error (a reply later than its timeout, {} ms beyond the byte times): {}\n",
                         options.timeout_ms, failed);
    std::fputs(out.c_str(), stdout);
    // Late replies on a busy machine are a measurement, not a failure; a bus that never
    // answered is.
    return failed == options.cycles ? kExitFailure : kExitOk;
  } catch (const std::exception& e) {
    spdlog::error("bench servo: {}", e.what());
    return kExitFailure;
  }
}

} // namespace gk::app
