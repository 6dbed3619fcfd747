#pragma once
/// The arm's last word: torque off on every servo, encoded in advance, so that it reaches
/// the bus when the process controlling the arm can no longer do anything else (issue 18).
///
/// Two paths, both writing the same bytes with write(2) to the serial port's descriptor:
/// - a handler of the fatal signals (SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT), on its own
///   stack (the installing thread's), which writes it once and lets the process die of the
///   signal at once, as it would have (its other threads may still be driving the bus);
/// - a supervising parent (`superviseWithLastWord`) that outlives the arm process and
///   speaks when it ends, whatever ended it: SIGKILL and the kernel's OOM killer included,
///   which no handler sees.
/// The packets are SYNC_WRITEs, which servos never answer, so nothing has to be read.
#include <cstdint>
#include <span>
#include <string>

namespace gk::dxl {

/// Bytes the last word may hold (it is kept in static storage for the signal handler).
inline constexpr std::size_t kLastWordMaxBytes = 256;

/// Installs the fatal-signal path for `fd` and `packet` (at most kLastWordMaxBytes; the last
/// installation wins). The alternate stack is the calling thread's: call it from the thread
/// that runs the arm. Returns false, with the reason in `error`, if a system call failed
/// or the packet is too long.
bool installFatalSignalLastWord(int fd, std::span<const std::uint8_t> packet, std::string& error);

/// Stops the fatal-signal path from writing to `fd` (if it is the one installed): for the
/// port's owner to call before it closes the descriptor, whose number may be reused.
void disarmFatalSignalLastWord(int fd);

/// Writes `packet` to `fd` twice, 5 ms apart (the first may land behind a packet the dead
/// process left half-sent, which the servos then discard with it), and pauses 5 ms after.
/// Never waits on the port itself. Async-signal-safe. Returns false if a write failed.
bool writeLastWord(int fd, const std::uint8_t* packet, std::size_t size);

enum class Supervision {
  Child,   ///< This is the arm process: go on and run the arm.
  Failed,  ///< fork() failed (`error` says why): go on without a supervisor.
};

/// Forks. The child returns Supervision::Child with the caller's signal mask, and gets
/// SIGTERM if its parent dies (so that it parks the arm rather than running unwatched). The
/// parent never returns: it forwards SIGINT, SIGTERM and SIGHUP to the child (one sent while
/// it forks waits, blocked, and is forwarded), waits for it, writes the last word whatever the
/// child's end, and exits as the child did (its exit status, or 128 + the signal that
/// killed it), after logging a line to stderr if a signal killed it (1 if it lost the
/// child). SIGCHLD is set to its default action, so that the child can be waited for. Call it before any
/// thread starts (fork copies only the calling thread).
Supervision superviseWithLastWord(int fd, std::span<const std::uint8_t> packet, std::string& error);

}  // namespace gk::dxl
