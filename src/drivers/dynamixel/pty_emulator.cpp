#include "gk/drivers/dynamixel/pty_emulator.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <stdexcept>
#include <vector>

#include "tty.hpp"

namespace gk::dxl {

PtyEmulator::PtyEmulator(EmulatedBus& bus, bool external_motion) : bus_(bus), external_motion_(external_motion) {
  char name[256] = {};
  if (openpty(&master_, &slave_, name, nullptr, nullptr) != 0) {
    throw std::runtime_error(std::string("cannot open a pseudo-terminal: ") + std::strerror(errno));
  }
  path_ = name;
  // Raw from the start, at the bus's speed, whatever the client does with the line:
  // an echoing pty would hand the servos their own replies.
  detail::setRawBaud(slave_, bus.baud());
  fcntl(master_, F_SETFD, FD_CLOEXEC);
  fcntl(slave_, F_SETFD, FD_CLOEXEC);
  // Replies nobody reads must not block the thread once the pty's buffer is full.
  fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
  thread_ = std::thread([this] { run(); });
}

PtyEmulator::~PtyEmulator() {
  stop();
  if (master_ >= 0) ::close(master_);
  if (slave_ >= 0) ::close(slave_);
}

void PtyEmulator::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void PtyEmulator::run() {
  const auto now = [this] { return this->now(); };
  std::deque<ReplyChunk> out;
  std::vector<std::uint8_t> buf(4096);

  // A reply leaves when its last byte would have crossed the wire (its start, after the
  // Return Delay Time, plus its bytes at the line's byte time): a client never sees it
  // sooner than a real bus would deliver it. Timed to the microsecond (ppoll).
  const auto due = [this](const ReplyChunk& c) {
    return c.start + static_cast<double>(c.bytes.size()) * bus_.byteTime();
  };
  double line_free = 0.0;  // seconds: when the client's bytes read so far finished arriving
  double woke = now();
  while (!stop_) {
    // Sleep until bytes come, the next reply is due, or 5 ms pass (to keep the
    // servos moving and to notice stop()).
    double wait = 5e-3;
    if (!out.empty()) wait = std::clamp(due(out.front()) - now(), 0.0, wait);
    pollfd p{master_, POLLIN, 0};
    const auto ns = static_cast<long>(wait * 1e9);
    const timespec ts{0, ns};
    const int r = ::ppoll(&p, 1, &ts, nullptr);
    std::lock_guard<std::mutex> lock(mutex_);
    const double t = now();
    // This thread itself came back late (the machine was busy): whatever the client sent
    // meanwhile was waiting here, so the servos' watchdogs must not count the wait as silence.
    if (t - woke > 0.020)
      for (EmulatedServo& s : bus_.servos()) s.heard(t);
    woke = t;
    if (!external_motion_) bus_.advanceTo(t);
    if (r > 0 && (p.revents & POLLIN)) {
      const ssize_t n = ::read(master_, buf.data(), buf.size());
      if (n > 0) {
        // The client sets the line speed on its side of the pty; the master reads it.
        if (const std::optional<int> baud = detail::ttyBaud(master_); baud && *baud > 0) bus_.setBaud(*baud);
        // The client's bytes reach the pty at once; on a wire the last of them would finish
        // arriving their byte times later, and the servos act on it only then.
        const double t_end = std::max(t, line_free) + static_cast<double>(n) * bus_.byteTime();
        line_free = t_end;
        for (ReplyChunk& c : bus_.receive(std::span(buf.data(), static_cast<std::size_t>(n)), t_end)) {
          out.push_back(std::move(c));
        }
      }
    }
    while (!out.empty() && due(out.front()) <= now()) {
      // A full buffer (nobody reading) drops the reply, as a bus with no master would.
      const ssize_t w = ::write(master_, out.front().bytes.data(), out.front().bytes.size());
      (void)w;
      out.pop_front();
    }
  }
}

}  // namespace gk::dxl
