#include "gk/sim/scoreboard.hpp"

#include <gtest/gtest.h>

namespace gk {

// Wilson's 95 % interval: the textbook values, inside [0, 1] at 0 and 100 %, and nothing known without balls.
TEST(BandScore, WilsonInterval) {
  BandScore b;
  b.on_target = 100;
  b.saves = 90;
  auto [lo, hi] = b.saveRateInterval95();
  // Wilson score interval for 90 of 100 (z = 1.96): 0.8256 to 0.9448.
  EXPECT_NEAR(lo, 0.8256, 5e-4);
  EXPECT_NEAR(hi, 0.9448, 5e-4);
  b.saves = 100;
  std::tie(lo, hi) = b.saveRateInterval95();
  EXPECT_NEAR(lo, 0.9630, 5e-4);
  EXPECT_NEAR(hi, 1.0, 1e-12);
  b.saves = 0;
  std::tie(lo, hi) = b.saveRateInterval95();
  EXPECT_NEAR(lo, 0.0, 1e-12);
  EXPECT_NEAR(hi, 0.0370, 5e-4);
  b.on_target = 0;
  std::tie(lo, hi) = b.saveRateInterval95();
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_DOUBLE_EQ(hi, 1.0);
}

// The bands reach 6 m/s; a ball of exactly 6 m/s counts in the top band.
TEST(Scoreboard, BandsReachSixMetresPerSecond) {
  Scoreboard s;
  ASSERT_EQ(s.bands().size(), 6u);
  EXPECT_DOUBLE_EQ(s.bands().back().max_speed, 6.0);
  ShotResult r;
  BallOutcome o;
  o.release.speed = 6.0;
  o.on_target = true;
  o.fate = BallFate::Stopped;
  r.balls.push_back(o);
  s.add(r);
  EXPECT_EQ(s.bands().back().saves, 1);
  EXPECT_EQ(s.bands()[3].balls, 0);
}

// A run stopped before its end says so in its JSON: the shots asked for and "complete": false.
TEST(Scoreboard, JsonSaysWhenCutShort) {
  Scoreboard s;
  ShotResult r;
  BallOutcome o;
  o.release.speed = 2.0;
  r.balls.push_back(o);
  for (int i = 0; i < 3; ++i) s.add(r);
  const Config c;
  EXPECT_NE(s.json(c, 10).find("\"shots\": 3,\n  \"balls\": 3,\n  \"shots_asked\": 10,\n  \"complete\": false"),
            std::string::npos);
  EXPECT_NE(s.json(c, 3).find("\"complete\": true"), std::string::npos);
  EXPECT_EQ(s.json(c).find("complete"), std::string::npos);  // a run that cannot be cut short says nothing
}

// Shots of one, two and three balls are scored apart, each ball in the entry of its shot's size.
TEST(Scoreboard, ScoresShotsByBallCount) {
  Scoreboard s;
  const auto shot = [](int n, int saved) {
    ShotResult r;
    for (int k = 0; k < n; ++k) {
      BallOutcome o;
      o.release.speed = 2.0;
      o.on_target = true;
      o.fate = k < saved ? BallFate::Stopped : BallFate::Goal;
      r.balls.push_back(o);
    }
    return r;
  };
  s.add(shot(1, 1));
  s.add(shot(3, 1));
  s.add(shot(1, 0));
  ASSERT_EQ(s.byBallsPerShot().size(), 3u);
  EXPECT_EQ(s.byBallsPerShot()[0].on_target, 2);
  EXPECT_EQ(s.byBallsPerShot()[0].saves, 1);
  EXPECT_EQ(s.byBallsPerShot()[1].balls, 0);
  EXPECT_EQ(s.byBallsPerShot()[2].on_target, 3);
  EXPECT_EQ(s.byBallsPerShot()[2].saves, 1);
  EXPECT_NE(s.table().find("3-ball shots"), std::string::npos) << s.table();
  EXPECT_EQ(s.table().find("2-ball shots"), std::string::npos) << s.table();
}

} // namespace gk
