#include "gk/drivers/dynamixel/serial_port.hpp"

// termios2 and BOTHER come from the kernel's headers; <termios.h> must stay out of this file.
#include <asm/termbits.h>
#include <fcntl.h>
#include <linux/serial.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "gk/drivers/dynamixel/last_word.hpp"

#include "tty.hpp"

namespace gk::dxl {

namespace detail {

bool setRawBaud(int fd, int baud) {
  struct termios2 tio {};
  if (ioctl(fd, TCGETS2, &tio) != 0) return false;
  // Raw 8N1, no flow control, reads return at once (VMIN = VTIME = 0): timing is ours.
  tio.c_iflag &= ~static_cast<tcflag_t>(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL | IXON | IXOFF | IXANY);
  tio.c_oflag &= ~static_cast<tcflag_t>(OPOST);
  tio.c_lflag &= ~static_cast<tcflag_t>(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS | CBAUD | (CBAUD << IBSHIFT));
  tio.c_cflag |= static_cast<tcflag_t>(CS8 | CREAD | CLOCAL | BOTHER | (BOTHER << IBSHIFT));
  tio.c_ispeed = static_cast<speed_t>(baud);
  tio.c_ospeed = static_cast<speed_t>(baud);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (ioctl(fd, TCSETS2, &tio) != 0) return false;
  // Some drivers round to what their divisor can do: read back what the line runs at.
  struct termios2 check {};
  if (ioctl(fd, TCGETS2, &check) != 0) return false;
  const double got = static_cast<double>(check.c_ospeed);
  if (std::abs(got - baud) > 0.03 * baud) {
    errno = EINVAL;
    return false;
  }
  return true;
}

std::optional<int> ttyBaud(int fd) {
  struct termios2 tio {};
  if (ioctl(fd, TCGETS2, &tio) != 0) return std::nullopt;
  return static_cast<int>(tio.c_ospeed);
}

}  // namespace detail

namespace {

std::string errnoText() { return std::strerror(errno); }

}  // namespace

std::optional<int> SerialPort::ftdiLatencyTimer(const std::string& device_name, const std::string& sysfs) {
  std::ifstream in(sysfs + "/bus/usb-serial/devices/" + device_name + "/latency_timer");
  int ms = 0;
  if (!(in >> ms)) return std::nullopt;
  return ms;
}

std::string SerialPort::latencyWarning(const std::string& device_name, int ms) {
  if (ms <= 1) return {};
  const std::string file = "/sys/bus/usb-serial/devices/" + device_name + "/latency_timer";
  return device_name + ": the FTDI latency_timer is " + std::to_string(ms) +
         " ms, so each servo reply can wait that long in the adapter; set it to 1 ms: `echo 1 | sudo tee " + file +
         "`, or for good with a udev rule: ACTION==\"add\", SUBSYSTEM==\"usb-serial\", DRIVER==\"ftdi_sio\", "
         "ATTR{latency_timer}=\"1\"";
}

SerialPort::SerialPort(const std::string& path, int baud) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error("cannot open " + path + ": " + errnoText());
  const auto fail = [&](const std::string& what) {
    const std::string why = what + ": " + errnoText();
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(path + ": " + why);
  };
  if (!isatty(fd_)) fail("not a serial port");
  // One process on a bus at a time: two masters garble each other's packets.
  if (ioctl(fd_, TIOCEXCL) != 0) fail("cannot get exclusive access");
  if (!configure(baud)) fail("cannot set " + std::to_string(baud) + " bps");

  // Low latency: the driver pushes received bytes up at once instead of batching.
  // Ptys and some adapters do not have it; that costs nothing to try.
  struct serial_struct ss {};
  if (ioctl(fd_, TIOCGSERIAL, &ss) == 0) {
    ss.flags = static_cast<int>(static_cast<unsigned>(ss.flags) | ASYNC_LOW_LATENCY);
    ioctl(fd_, TIOCSSERIAL, &ss);
  }

  std::error_code ec;
  const std::filesystem::path real = std::filesystem::canonical(path, ec);
  const std::string name = ec ? std::filesystem::path(path).filename().string() : real.filename().string();
  latency_ms_ = ftdiLatencyTimer(name);
  if (latency_ms_) {
    const std::string w = latencyWarning(name, *latency_ms_);
    if (!w.empty()) warnings_.push_back(w);
  }
  discardInput();
}

SerialPort::~SerialPort() {
  if (fd_ < 0) return;
  disarmFatalSignalLastWord(fd_);  // its number may be another file's once closed
  ::close(fd_);
}

bool SerialPort::configure(int bps) {
  if (bps <= 0 || !detail::setRawBaud(fd_, bps)) return false;
  baud_ = bps;
  return true;
}

bool SerialPort::setBaud(int bps) {
  if (configure(bps)) return true;
  error_ = "cannot set " + std::to_string(bps) + " bps: " + errnoText();
  return false;
}

double SerialPort::now() const {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

double SerialPort::latencyAllowance() const {
  // Without an FTDI timer, one USB full-speed frame (1 ms) before the bytes reach us.
  return static_cast<double>(latency_ms_.value_or(1)) * 1e-3 + 2e-3;
}

bool SerialPort::write(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 100) <= 0) {  // 100 ms without room in the output buffer: stuck
        error_ = "output stalled";
        return false;
      }
      continue;
    }
    error_ = errnoText();
    return false;
  }
  return true;
}

ReadResult SerialPort::read(std::span<std::uint8_t> buf, double timeout) {
  if (buf.empty()) return {IoStatus::Ok, 0};
  const double t = std::max(timeout, 0.0);
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t);
  ts.tv_nsec = static_cast<long>((t - static_cast<double>(ts.tv_sec)) * 1e9);
  pollfd p{fd_, POLLIN, 0};
  int r = 0;
  do {
    r = ::ppoll(&p, 1, &ts, nullptr);
  } while (r < 0 && errno == EINTR);
  if (r < 0) {
    error_ = errnoText();
    return {IoStatus::Error, 0};
  }
  if (r == 0) return {IoStatus::Timeout, 0};
  if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) {
    error_ = "device disconnected";
    return {IoStatus::Error, 0};
  }
  const ssize_t n = ::read(fd_, buf.data(), buf.size());
  if (n > 0) return {IoStatus::Ok, static_cast<std::size_t>(n)};
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return {IoStatus::Timeout, 0};
  error_ = n == 0 ? "device disconnected" : errnoText();
  return {IoStatus::Error, 0};
}

void SerialPort::discardInput() { ioctl(fd_, TCFLSH, TCIFLUSH); }

}  // namespace gk::dxl
