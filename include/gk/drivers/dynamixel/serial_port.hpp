#pragma once
/// A Linux serial port for a Dynamixel bus (U2D2, USB2Dynamixel, or any tty): raw
/// 8N1, any baud rate through termios2 / BOTHER (the Dynamixel rates up to 4.5 Mbps
/// are not all standard B-constants), ASYNC_LOW_LATENCY where the driver has it, and
/// a warning when an FTDI adapter's latency_timer would hold every reply back.
#include <optional>
#include <string>
#include <vector>

#include "gk/drivers/dynamixel/transport.hpp"

namespace gk::dxl {

class SerialPort final : public Transport {
public:
  /// Opens `path` exclusively at `baud` bits/s. Throws std::runtime_error saying
  /// which path and why (missing, permission, not a tty, baud refused).
  SerialPort(const std::string& path, int baud);
  ~SerialPort() override;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  bool write(std::span<const std::uint8_t> bytes) override;
  ReadResult read(std::span<std::uint8_t> buf, double timeout) override;
  void discardInput() override;
  double now() const override;
  int baud() const override { return baud_; }
  bool setBaud(int bps) override;
  /// The FTDI latency timer if there is one (else 1 ms of USB frame), plus 2 ms of scheduling.
  double latencyAllowance() const override;
  std::string lastError() const override { return error_; }

  const std::string& path() const { return path_; }
  /// The open descriptor, for the last word's write(2) (last_word.hpp); owned by this port.
  int fd() const { return fd_; }
  /// What the caller should tell the user: a latency_timer above 1 ms, with the fix.
  const std::vector<std::string>& warnings() const { return warnings_; }
  /// The FTDI latency timer (ms) of the tty device named e.g. "ttyUSB0", from
  /// <sysfs>/bus/usb-serial/devices/<name>/latency_timer; nullopt if it has none.
  static std::optional<int> ftdiLatencyTimer(const std::string& device_name, const std::string& sysfs = "/sys");
  /// The warning for a latency timer of `ms` on `device_name`, or empty if it is 1 ms or less.
  static std::string latencyWarning(const std::string& device_name, int ms);

private:
  bool configure(int bps);

  std::string path_;
  int fd_ = -1;
  int baud_ = 0;
  std::optional<int> latency_ms_;
  std::string error_;
  std::vector<std::string> warnings_;
};

}  // namespace gk::dxl
