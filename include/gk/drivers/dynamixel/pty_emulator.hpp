#pragma once
/// Emulated servos on a pseudo-terminal: a program that opens the pty's path as a
/// serial port (goalkeeper itself, the DynamixelSDK, Dynamixel Wizard under Wine)
/// talks to the EmulatedBus as to real servos. A thread of its own reads the
/// packets, moves the servos in real time and writes the replies at the times the
/// emulator gives them (return delay and byte times). The line speed is whatever the
/// client sets on the pty, so servos at another baud do not hear it, as on a real bus.
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>

#include "gk/drivers/dynamixel/emulator.hpp"

namespace gk::dxl {

class PtyEmulator {
public:
  /// Opens the pty and starts answering. The bus must outlive this object and is
  /// touched only from the thread while it runs; use withBus() to reach it. Throws
  /// std::runtime_error if no pty can be opened. With `external_motion` the thread moves
  /// no servo: whoever owns the clock (a simulator that may fall behind the wall clock)
  /// steps them with withBus(advanceTo); packets are still timed on now().
  explicit PtyEmulator(EmulatedBus& bus, bool external_motion = false);
  ~PtyEmulator();
  PtyEmulator(const PtyEmulator&) = delete;
  PtyEmulator& operator=(const PtyEmulator&) = delete;

  /// The path to open, e.g. /dev/pts/3.
  const std::string& path() const { return path_; }
  /// Seconds since the emulator started: the clock its servos move on (withBus to step them to it).
  double now() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  /// Stops the thread; the pty closes with the object.
  void stop();
  /// Runs f(bus) with the thread held off, e.g. to inject a fault.
  template <class F>
  auto withBus(F&& f) {
    std::lock_guard<std::mutex> lock(mutex_);
    return f(bus_);
  }

private:
  void run();

  EmulatedBus& bus_;
  int master_ = -1;
  int slave_ = -1;  ///< Held open so that the master never sees a hang-up between clients.
  std::string path_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::mutex mutex_;
  bool external_motion_ = false;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace gk::dxl
