// The filter in front of liblcm's receive socket (gk/processes/lcm_guard.hpp): what LCM
// sends passes, the fragment that crashes liblcm 1.3.1 does not, on the program itself and
// on a real udpm socket on loopback.
#include "gk/processes/lcm_guard.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstdint>
#include <string>
#include <vector>

#include "gk/processes/lcm_subscribe.hpp"
#include "hostile_lcm.hpp"

namespace gk {
namespace {

using test::lcmFragment;
using test::put32;

// Records the sizes of the messages it is handed (subscribed through subscribeLcm, which
// UBSan's vptr check accepts where liblcm's C++ wrapper's cast is not).
struct Sink {
  std::vector<std::size_t> sizes;
  void on(const void*, std::size_t size, const std::string&) { sizes.push_back(size); }
};

bool passes(const std::vector<unsigned char>& b) { return lcmDatagramPasses(b.data(), b.size()); }

// The kernel program's verdicts: LCM's own packets pass, every unsound fragment is dropped.
TEST(LcmGuard, PassesLcmPacketsAndDropsUnsoundFragments) {
  std::vector<unsigned char> shortmsg;
  put32(shortmsg, 0x4c433032);
  put32(shortmsg, 1);
  const std::string ch = "GK_PLAN";
  shortmsg.insert(shortmsg.end(), ch.begin(), ch.end() + 1);
  shortmsg.resize(shortmsg.size() + 100, 1);
  EXPECT_TRUE(passes(shortmsg));
  // A 100 000-byte message in two fragments, as liblcm splits it.
  EXPECT_TRUE(passes(lcmFragment(100000, 0, 0, 2, 65000)));
  EXPECT_TRUE(passes(lcmFragment(100000, 65000, 1, 2, 35000)));
  // The datagram of issue 18: offset 2^32 - 16, whose offset + size wraps past liblcm's check.
  EXPECT_FALSE(passes(lcmFragment(100000, 0xfffffff0u, 1, 2, 1000)));
  EXPECT_FALSE(passes(lcmFragment(100000, 100000, 1, 2, 10)));        // offset at the end
  EXPECT_FALSE(passes(lcmFragment(100000, 65000, 1, 2, 35001)));      // one byte too many
  EXPECT_FALSE(passes(lcmFragment(kLcmMaxMessageBytes + 1, 0, 0, 2, 100)));  // beyond liblcm's maximum
  EXPECT_FALSE(passes(lcmFragment(100000, 65000, 2, 2, 100)));        // fragment_no beyond the count
  EXPECT_FALSE(passes(lcmFragment(100000, 65000, 0, 2, 100)));        // fragment 0 not at offset 0
  EXPECT_FALSE(passes(lcmFragment(100000, 1000, 1, 0, 100)));         // no fragments at all
  std::vector<unsigned char> truncated = lcmFragment(100000, 1000, 1, 2, 0);
  truncated.resize(18);
  EXPECT_FALSE(passes(truncated));
  std::vector<unsigned char> other;
  put32(other, 0x12345678);
  other.resize(64, 0);
  EXPECT_FALSE(passes(other));
}

// On a real udpm socket: the hostile fragments are dropped by the kernel, and a short and a
// fragmented message still arrive. The control, an unfiltered receiver in a child process,
// dies of them (SIGSEGV) on liblcm 1.3.1.
TEST(LcmGuard, UdpmReceiverSurvivesTheHostileDatagram) {
  const int port = 21000 + static_cast<int>(::getpid() % 20000);
  const std::string url = "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0&recv_buf_size=1048576";
  {
    lcm::LCM probe(url);
    if (!probe.good()) GTEST_SKIP() << "LCM multicast does not open on this machine (" << url << ")";
  }
#if defined(__SANITIZE_ADDRESS__)
  // Under AddressSanitizer the control's corrupted heap makes no dependable end: not run.
  const bool with_control = false;
#else
  const bool with_control = true;
#endif
  const pid_t control = with_control ? ::fork() : -2;
  ASSERT_NE(control, -1);
  if (control == 0) {
    lcm::LCM bare(url);
    Sink nothing;
    const LcmSubscription held = subscribeLcm<Sink, &Sink::on>(bare, "GK_GUARD_TEST", &nothing);
    bare.getFileno();
    if (!test::sendToUdpmGroup(url, test::hostileLcmFragments("GK_GUARD_TEST"))) std::_Exit(3);
    for (int k = 0; k < 20; ++k) bare.handleTimeout(50);
    std::_Exit(0);
  }
  int control_status = 0;
  if (control > 0) {
    ASSERT_EQ(::waitpid(control, &control_status, 0), control);
  }
  if (control > 0) {
    ASSERT_FALSE(WIFEXITED(control_status) && WEXITSTATUS(control_status) == 3) << "could not send the fragments";
    EXPECT_TRUE(WIFSIGNALED(control_status))
        << "an unfiltered liblcm receiver survived the hostile fragments: is liblcm newer than 1.3.1 (fixed)?";
  }
  lcm::LCM lcm(url);
  ASSERT_TRUE(lcm.good());
  std::string error;
  ASSERT_TRUE(guardLcmReceive(lcm, url, error)) << error;
  Sink sink;
  const LcmSubscription held = subscribeLcm<Sink, &Sink::on>(lcm, "GK_GUARD_TEST", &sink);

  ASSERT_TRUE(test::sendToUdpmGroup(url, test::hostileLcmFragments("GK_GUARD_TEST")));

  const std::vector<unsigned char> small(100, 1), big(200000, 2);
  lcm.publish("GK_GUARD_TEST", small.data(), static_cast<unsigned>(small.size()));
  lcm.publish("GK_GUARD_TEST", big.data(), static_cast<unsigned>(big.size()));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (sink.sizes.size() < 2 && std::chrono::steady_clock::now() < deadline) lcm.handleTimeout(100);
  ASSERT_EQ(sink.sizes.size(), 2u);
  EXPECT_EQ(sink.sizes[0], small.size());
  EXPECT_EQ(sink.sizes[1], big.size());
}

}  // namespace
}  // namespace gk
