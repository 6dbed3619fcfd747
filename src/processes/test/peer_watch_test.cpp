#include "gk/processes/peer_watch.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <string>

namespace gk {
namespace {

// Silent before the first message; gone once, after the timeout; back with the next message.
TEST(PeerWatch, GoneAfterTheTimeoutAndBack) {
  PeerWatch w("GK_TEST", "tests", "is the test running?", 1.0);
  EXPECT_FALSE(w.check(100.0)) << "nothing heard yet: nothing to miss";
  w.heard(100.0);
  EXPECT_FALSE(w.check(100.9));
  EXPECT_TRUE(w.check(101.1));
  EXPECT_TRUE(w.check(105.0));
  EXPECT_TRUE(w.gone());
  w.heard(105.5);
  EXPECT_FALSE(w.gone());
  EXPECT_FALSE(w.check(106.0));
}

// A refused message is counted; a decoded one is not.
TEST(PeerWatch, RefusedMessagesAreCounted) {
  struct D {
    std::optional<int> value;
    std::string error;
  };
  long n = 0;
  EXPECT_FALSE(refused(D{1, ""}, "GK_TEST", n));
  EXPECT_TRUE(refused(D{std::nullopt, "bad"}, "GK_TEST", n));
  EXPECT_EQ(n, 1);
}

} // namespace
} // namespace gk
