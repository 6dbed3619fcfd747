// The arm's last word (gk/drivers/dynamixel/last_word.hpp): torque-off bytes written when
// the process dies, through a pipe in place of the serial port. Each case runs in a forked
// process, so that the signals it takes kill that process, not the test.
#include "gk/drivers/dynamixel/last_word.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "gk/drivers/dynamixel/protocol1.hpp"

namespace gk::dxl {
namespace {

// A SYNC_WRITE of Torque Enable = 0 to ids 1, 2 and 3 (what DynamixelServoBus sends on 1.0).
std::vector<std::uint8_t> word() {
  const std::vector<std::uint8_t> ids{1, 2, 3}, zeros(3, 0);
  return p1::syncWrite(24, 1, ids, zeros);
}

// Everything left in the pipe's read end once every writer has gone.
std::vector<std::uint8_t> drain(int fd) {
  std::vector<std::uint8_t> out;
  std::uint8_t buf[256];
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) out.insert(out.end(), buf, buf + n);
  return out;
}

// Runs `child(write_fd)` in a forked process (it must end the process) and returns its wait
// status and what it wrote to the pipe. `ready`, if given, runs in the parent once the child
// has written one byte to its second pipe (`child` then gets that pipe's write end too).
struct Ended {
  int status = 0;
  std::vector<std::uint8_t> bytes;
};
template <typename Child>
Ended forked(Child child, void (*ready)(pid_t) = nullptr) {
  int p[2], r[2];
  EXPECT_EQ(::pipe(p), 0);
  EXPECT_EQ(::pipe(r), 0);
  const pid_t pid = ::fork();
  EXPECT_GE(pid, 0);
  if (pid == 0) {
    ::close(p[0]);
    ::close(r[0]);
    child(p[1], r[1]);
    std::_Exit(4);  // the child should not get here
  }
  ::close(p[1]);
  ::close(r[1]);
  if (ready != nullptr) {
    char byte = 0;
    EXPECT_EQ(::read(r[0], &byte, 1), 1);
    ready(pid);
  }
  ::close(r[0]);
  Ended e;
  e.bytes = drain(p[0]);
  ::close(p[0]);
  EXPECT_EQ(::waitpid(pid, &e.status, 0), pid);
  return e;
}

std::vector<std::uint8_t> twice(const std::vector<std::uint8_t>& w) {
  std::vector<std::uint8_t> t = w;
  t.insert(t.end(), w.begin(), w.end());
  return t;
}

// A crash (here SIGSEGV and an abort) writes the word once (the supervisor writes it again
// when the process is dead) and the process still dies of its signal, as without the handler.
TEST(LastWord, FatalSignalWritesTheWordThenDiesOfIt) {
  for (const int sig : {SIGSEGV, SIGABRT}) {
    const Ended e = forked([sig](int fd, int) {
      std::string error;
      if (!installFatalSignalLastWord(fd, word(), error)) std::_Exit(3);
      if (sig == SIGABRT) std::abort();
      ::raise(sig);
    });
    ASSERT_TRUE(WIFSIGNALED(e.status)) << "signal " << sig << ", exit " << WEXITSTATUS(e.status);
    EXPECT_EQ(WTERMSIG(e.status), sig);
    EXPECT_EQ(e.bytes, word()) << "signal " << sig;
  }
}

// SIGKILL, which no handler sees: the supervising parent writes the word and exits 128 + 9.
TEST(LastWord, SupervisorSpeaksWhenTheArmIsKilled) {
  const Ended e = forked([](int fd, int) {
    std::string error;
    if (superviseWithLastWord(fd, word(), error) != Supervision::Child) std::_Exit(3);
    ::raise(SIGKILL);  // the arm process, killed outright
  });
  ASSERT_TRUE(WIFEXITED(e.status));
  EXPECT_EQ(WEXITSTATUS(e.status), 128 + SIGKILL);
  EXPECT_EQ(e.bytes, twice(word()));
}

// The supervised arm process of the test below: exits 7, or (stop) waits for SIGTERM.
void supervised(int fd, int ready, bool stop) {
  // Blocked from here, so that the test's SIGTERM cannot arrive before the supervisor takes
  // it over (superviseWithLastWord forwards what waited).
  sigset_t term;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  ::sigprocmask(SIG_BLOCK, &term, nullptr);
  const char one = 1;
  if (::write(ready, &one, 1) != 1) std::_Exit(5);
  ::close(ready);
  std::string error;
  if (superviseWithLastWord(fd, word(), error) != Supervision::Child) std::_Exit(3);
  if (!stop) std::_Exit(7);
  ::sigprocmask(SIG_UNBLOCK, &term, nullptr);  // the caller's mask came back: take the stop
  for (;;) ::pause();
}

// A clean exit passes through with its status (and the word, harmless on an arm already
// limp); a SIGTERM sent to the supervisor goes to the arm process, which dies of it here.
TEST(LastWord, SupervisorPassesExitsAndForwardsStops) {
  const Ended exited = forked([](int fd, int ready) { supervised(fd, ready, false); }, [](pid_t) {});
  ASSERT_TRUE(WIFEXITED(exited.status));
  EXPECT_EQ(WEXITSTATUS(exited.status), 7);
  EXPECT_EQ(exited.bytes, twice(word()));
  const Ended stopped = forked([](int fd, int ready) { supervised(fd, ready, true); },
                               [](pid_t pid) { ::kill(pid, SIGTERM); });
  ASSERT_TRUE(WIFEXITED(stopped.status));
  EXPECT_EQ(WEXITSTATUS(stopped.status), 128 + SIGTERM);
  EXPECT_EQ(stopped.bytes, twice(word()));
}

// A word too long for the handler's static buffer is refused, with its size.
TEST(LastWord, RefusesAWordTooLong) {
  const std::vector<std::uint8_t> big(kLastWordMaxBytes + 1, 0xFF);
  std::string error;
  EXPECT_FALSE(installFatalSignalLastWord(1, big, error));
  EXPECT_NE(error.find("257 bytes"), std::string::npos) << error;
}

}  // namespace
}  // namespace gk::dxl
