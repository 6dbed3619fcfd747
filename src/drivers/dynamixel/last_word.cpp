#include "gk/drivers/dynamixel/last_word.hpp"

#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <cstring>

namespace gk::dxl {
namespace {

// The fatal-signal path's state: written before the handler is installed, only read in it.
std::array<std::uint8_t, kLastWordMaxBytes> g_packet{};
std::size_t g_size = 0;
int g_fd = -1;
// The handler's own stack, so that a stack overflow (SIGSEGV) can still be answered.
std::array<char, 64 * 1024> g_alt_stack{};

constexpr int kFatalSignals[] = {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT};

// Writes all of `size` bytes, waiting (poll) while a non-blocking port is full; false on error.
bool writeAll(int fd, const std::uint8_t* p, std::size_t size) {
  for (int stalls = 0; size > 0;) {
    const ssize_t n = ::write(fd, p, size);
    if (n > 0) {
      p += n;
      size -= static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK) && ++stalls < 20) {
      pollfd pfd{fd, POLLOUT, 0};
      ::poll(&pfd, 1, 10);
      continue;
    }
    return false;
  }
  return true;
}

extern "C" void onFatalSignal(int sig) {
  const int saved = errno;
  // One copy and no pause: the process's other threads may still be driving the bus, so it
  // dies at once; the supervisor (superviseWithLastWord) writes again once it is dead.
  if (g_fd >= 0) writeAll(g_fd, g_packet.data(), g_size);
  errno = saved;
  // SA_RESETHAND put the default action back: die of the signal, as without this handler.
  ::raise(sig);
}

// The supervisor's child, for the forwarding handler.
volatile sig_atomic_t g_child = 0;

extern "C" void forwardToChild(int sig) {
  const int saved = errno;
  if (g_child > 0) ::kill(static_cast<pid_t>(g_child), sig);
  errno = saved;
}

}  // namespace

bool writeLastWord(int fd, const std::uint8_t* packet, std::size_t size) {
  if (fd < 0 || size == 0) return false;
  bool ok = true;
  for (int k = 0; k < 2; ++k) {
    ok = writeAll(fd, packet, size) && ok;
    // A pause, not tcdrain: tcdrain on a port nobody reads (a stopped emulator, a dead
    // adapter) would never return, and a dying process must not hang. 40 bytes take 0.4 ms
    // at 1 Mbps, 3.5 ms at 115 200 bps; the kernel sends what is left after we exit.
    const timespec gap{0, 5'000'000};
    ::nanosleep(&gap, nullptr);
  }
  return ok;
}

void disarmFatalSignalLastWord(int fd) {
  if (g_fd == fd) g_fd = -1;
}

bool installFatalSignalLastWord(int fd, std::span<const std::uint8_t> packet, std::string& error) {
  if (packet.size() > kLastWordMaxBytes || packet.empty()) {
    error = "last word of " + std::to_string(packet.size()) + " bytes (1 to " + std::to_string(kLastWordMaxBytes) +
            " fit)";
    return false;
  }
  std::memcpy(g_packet.data(), packet.data(), packet.size());
  g_size = packet.size();
  g_fd = fd;
  stack_t ss{};
  ss.ss_sp = g_alt_stack.data();
  ss.ss_size = g_alt_stack.size();
  if (::sigaltstack(&ss, nullptr) != 0) {
    error = std::string("sigaltstack: ") + std::strerror(errno);
    return false;
  }
  struct sigaction sa {};
  sa.sa_handler = onFatalSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = static_cast<int>(SA_ONSTACK | SA_RESETHAND | SA_NODEFER);
  for (const int sig : kFatalSignals) {
    if (::sigaction(sig, &sa, nullptr) != 0) {
      error = std::string("sigaction: ") + std::strerror(errno);
      return false;
    }
  }
  return true;
}

Supervision superviseWithLastWord(int fd, std::span<const std::uint8_t> packet, std::string& error) {
  // The stop signals wait (blocked) from before the fork until the parent forwards them, so
  // that none sent meanwhile is lost or kills the parent alone.
  sigset_t stops, caller;
  sigemptyset(&stops);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&stops, sig);
  ::sigprocmask(SIG_BLOCK, &stops, &caller);
  // The supervisor must be able to wait for its child: SIGCHLD ignored (inherited through
  // exec) would make waitpid fail once the child is gone.
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(SIGCHLD, &dfl, nullptr);
  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child < 0) {
    error = std::string("fork: ") + std::strerror(errno);
    ::sigprocmask(SIG_SETMASK, &caller, nullptr);
    return Supervision::Failed;
  }
  if (child == 0) {
    ::sigprocmask(SIG_SETMASK, &caller, nullptr);
    // Parked, not orphaned, if the supervisor goes: SIGTERM is the arm's stop signal.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::raise(SIGTERM);  // it went before prctl took hold
    return Supervision::Child;
  }
  g_child = child;
  struct sigaction sa {};
  sa.sa_handler = forwardToChild;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
  ::sigprocmask(SIG_UNBLOCK, &stops, nullptr);
  int status = 0;
  bool lost = false;
  for (;;) {
    const pid_t r = ::waitpid(child, &status, 0);
    if (r == child) break;
    if (r < 0 && errno != EINTR) {
      lost = true;
      break;
    }
  }
  g_child = 0;  // reaped: its pid may be another process's from now on
  const bool said = writeLastWord(fd, packet.data(), packet.size());
  if (lost) {
    const std::string line = std::string("arm: lost the arm process (pid ") + std::to_string(child) +
                             "): " + std::strerror(errno) + "; torque off sent to every servo\n";
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, line.data(), line.size());
    std::_Exit(1);
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = ::strsignal(sig);
    const std::string line = std::string("arm: the arm process (pid ") + std::to_string(child) + ") died of " +
                             (name ? name : "a signal") + " (" + std::to_string(sig) + "); " +
                             (said ? "torque off sent to every servo" : "the torque-off packet could not be written: cut the servo power") +
                             "\n";
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, line.data(), line.size());
    std::_Exit(128 + sig);
  }
  std::_Exit(WIFEXITED(status) ? WEXITSTATUS(status) : 1);
}

}  // namespace gk::dxl
