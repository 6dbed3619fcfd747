#include "gk/sim/match.hpp"

#include <gtest/gtest.h>

#include "gk/sim/scoreboard.hpp"
#include "gk/common/geometry.hpp"

namespace gk {
namespace {

/// Every effect of issue 15's "throws" on, at the hard end: 1-3 balls up to 6 m/s from 0.8 m.
Config throwsOn() {
  Config c;
  c.sim.shots.release_slip_min = 0.2;
  c.sim.shots.release_slip_max = 0.8;
  c.sim.shots.hand_time_min = 0.05;
  c.sim.shots.hand_time_max = 0.2;
  c.sim.shots.lying_balls_min = 0;
  c.sim.shots.lying_balls_max = 2;
  c.sim.shots.balls_per_shot_min = 1;
  c.sim.shots.balls_per_shot_max = 3;
  c.sim.shots.release_spread = 1.0;
  c.sim.shots.speed_max = 6.0;
  c.sim.shots.release_distance_min = 0.8;
  c.sim.ball.felt_tilt_max_deg = 1.0;
  c.sim.ball.seam_kick_max = 0.05;
  return c;
}

std::string runMatch(const Config& c, int shots) {
  MatchRunner runner(c);
  Scoreboard board;
  for (int i = 0; i < shots; ++i) board.add(runner.runShot(i));
  return board.json(c);
}

}  // namespace

// Same configuration and seed, same bytes: the simulation is deterministic (cf. Box2D's test_determinism).
TEST(Match, Deterministic) {
  Config c;
  c.sim.shots.balls_per_shot_min = c.sim.shots.balls_per_shot_max = 2;
  const std::string a = runMatch(c, 12);
  const std::string b = runMatch(c, 12);
  EXPECT_EQ(a, b);
  c.sim.seed = 2;
  EXPECT_NE(a, runMatch(c, 12));
}

// The sighted oracle is told of a thrown ball only from the first frame exposed after the hand
// left it, delivered with the camera's latency: it goes without a target for that long.
TEST(Match, SightedOracleWaitsForTheCamera) {
  Config c;
  c.planner.kind = PlannerKind::Oracle;
  c.sim.shots.lying_balls_max = 0;
  c.sim.shots.hand_time_min = c.sim.shots.hand_time_max = 0.15;
  const auto run = [&](OracleSight sight) {
    c.sim.oracle_sight = sight;
    return MatchRunner(c).runShot(0);
  };
  const ShotResult release = run(OracleSight::Release);
  const ShotResult sighted = run(OracleSight::FirstSight);
  ASSERT_TRUE(release.stats.first_intercept && sighted.stats.first_intercept);
  // The first frame exposed once the hand is gone, delivered 40 ms later: within a frame
  // period (60 fps) of release + 0.15 s + the latency. Told at release, the oracle plans on
  // the first frame it is given.
  const double t_release = sighted.balls.at(0).release.t_release;
  const double t_seen = t_release + 0.15 + c.camera.latency;
  EXPECT_GE(*sighted.stats.first_intercept, t_seen - 1e-6);
  EXPECT_LE(*sighted.stats.first_intercept, t_seen + 1.0 / c.camera.rate + 1e-6);
  EXPECT_LT(*release.stats.first_intercept, t_release + 1.0 / c.camera.rate + 1e-6);
}

// Shot k gives the same outcome whether it is run alone or after others (shots are independent).
TEST(Match, ShotsIndependent) {
  MatchRunner runner{Config{}};
  const ShotResult alone = runner.runShot(5);
  for (int i = 0; i < 5; ++i) (void)runner.runShot(i);
  const ShotResult again = runner.runShot(5);
  ASSERT_EQ(alone.balls.size(), again.balls.size());
  EXPECT_EQ(alone.balls[0].fate, again.balls[0].fate);
  EXPECT_EQ(alone.stats.frames, again.stats.frames);
  EXPECT_EQ(alone.stats.duration, again.stats.duration);
}

// End to end on the report's system: slow on-target shots are saved, the planner sees every shot, nothing hangs.
TEST(Match, SeedPlannerSavesSlowShots) {
  Config c;
  c.planner.kind = PlannerKind::Seed;
  c.sim.shots.speed_min = 1.2;
  c.sim.shots.speed_max = 1.5;
  MatchRunner runner(c);
  Scoreboard board;
  for (int i = 0; i < 30; ++i) {
    const ShotResult r = runner.runShot(i);
    EXPECT_GT(r.stats.frames, 10);
    EXPECT_LT(r.stats.duration, c.sim.shots.max_duration);
    board.add(r);
  }
  ASSERT_GT(board.onTarget(), 5);
  EXPECT_GE(board.saveRate(), 0.85);
}

// Every planner kind is deterministic on its own: the oracle's truth path and the
// kalman planner's filters included.
TEST(Match, DeterministicEveryPlanner) {
  for (const PlannerKind kind : {PlannerKind::Seed, PlannerKind::Kalman, PlannerKind::Oracle}) {
    Config c;
    c.planner.kind = kind;
    c.sim.shots.balls_per_shot_min = c.sim.shots.balls_per_shot_max = 2;
    EXPECT_EQ(runMatch(c, 6), runMatch(c, 6)) << choiceName(kPlannerKindChoices, kind);
  }
}

// On the same fast shots (3-4 m/s) the kalman planner saves at least as many as the
// report's planner, and the oracle, which knows each release, nearly all of them.
TEST(Match, KalmanBeatsSeedOnFastShots) {
  Config c;
  c.sim.shots.speed_min = 3.0;
  c.sim.shots.speed_max = 4.0;
  int saves[3] = {0, 0, 0};
  int on_target = 0;
  const PlannerKind kinds[] = {PlannerKind::Seed, PlannerKind::Kalman, PlannerKind::Oracle};
  for (int k = 0; k < 3; ++k) {
    c.planner.kind = kinds[k];
    MatchRunner runner(c);
    Scoreboard board;
    for (int i = 0; i < 40; ++i) board.add(runner.runShot(i));
    saves[k] = board.saves();
    on_target = board.onTarget();
  }
  ASSERT_GT(on_target, 30);
  EXPECT_GE(saves[1], saves[0]) << "kalman " << saves[1] << ", seed " << saves[0];
  EXPECT_GE(saves[2], on_target - 1) << "oracle " << saves[2] << " of " << on_target;
}

// Rebound aim "away": balls the arm blocked roll off away from the goal, most within 20
// degrees of straight away from its centre (without the aim, max_angle_deg 0, only 40 % are:
// median 24 degrees), and the outcome records where.
TEST(Match, ReboundGoesAway) {
  Config c;
  c.planner.rebound.mode = ReboundMode::Away;
  MatchRunner runner(c);
  Scoreboard board;
  for (int i = 0; i < 40; ++i) board.add(runner.runShot(i));
  const ReboundSummary r = board.rebounds();
  ASSERT_GT(r.aimed, 25);
  EXPECT_EQ(r.kept_out, r.blocked);
  EXPECT_GE(r.within_20deg, r.aimed * 6 / 10);
  EXPECT_LT(r.median_aim_error, degToRad(18.0));
}

// With nobody in goal every on-target ball scores: on_target is decided by the unguarded run.
TEST(Match, UnguardedOnTargetIsGoal) {
  Config c;
  MatchRunner runner(c);
  for (int i = 0; i < 10; ++i) {
    const Shot shot = makeShot(c.sim, c.camera, c.vision, c.sim.seed, i);
    const auto fates = runUnguarded(c, shot);
    const ShotResult r = runner.runShot(i);
    EXPECT_EQ(r.balls[0].on_target, fates[0] == BallFate::Goal);
  }
}

// In real time, three rendered cameras capture on their own threads and all reach the planner.
TEST(Match, RealTimeThreeCameras) {
  Config c = loadConfigFromString("", "test", {"sim.sensor=rgbd",
                                               "extra_cameras=[{name: left, position: [-0.3, 0.4, 0.35], yaw_deg: -15},"
                                               " {name: right, position: [-0.3, -0.4, 0.35], yaw_deg: 15}]",
                                               "sim.shots.speed_min=3.5", "sim.shots.speed_max=4.0"});
  MatchRunner runner(c);
  const ShotResult r = runner.runShotRealTime(0);
  // Three cameras at 60 fps over the shot; some exposures may be dropped on a loaded machine.
  EXPECT_GT(r.stats.frames + r.stats.frames_dropped, static_cast<int>(2.5 * 60.0 * r.stats.duration));
  EXPECT_GT(r.stats.frames, 0);
  EXPECT_GT(r.stats.max_processing, 0.0);
  EXPECT_GT(r.stats.detections, 0);
}

// An unreachable ready pose is a configuration error, not a crash mid-match.
TEST(Match, UnreachableReadyPoseRejected) {
  Config c;
  c.arm.ready.x = 0.9;
  EXPECT_THROW(MatchRunner{c}, ConfigError);
}

// With every throw effect on a match is still deterministic, and a shot is the same run
// alone or after others.
TEST(Match, DeterministicWithEveryThrowEffect) {
  const Config c = throwsOn();
  EXPECT_EQ(runMatch(c, 10), runMatch(c, 10));
  MatchRunner runner(c);
  const ShotResult alone = runner.runShot(7);
  for (int i = 0; i < 7; ++i) (void)runner.runShot(i);
  const ShotResult again = runner.runShot(7);
  ASSERT_EQ(alone.balls.size(), again.balls.size());
  for (std::size_t k = 0; k < alone.balls.size(); ++k) {
    EXPECT_EQ(alone.balls[k].fate, again.balls[k].fate);
    EXPECT_EQ(alone.balls[k].p_final, again.balls[k].p_final);
  }
  ASSERT_EQ(alone.lying.size(), again.lying.size());
  EXPECT_EQ(alone.stats.frames, again.stats.frames);
  EXPECT_EQ(alone.stats.duration, again.stats.duration);
}

// Balls lying on the pitch are not scored: a shot's outcomes are its thrown balls, and the
// lying ones are reported apart, where they were left unless something hit them.
TEST(Match, LyingBallsAreNotScored) {
  Config c;
  c.sim.shots.lying_balls_min = c.sim.shots.lying_balls_max = 2;
  MatchRunner runner(c);
  Scoreboard board;
  int still = 0;
  for (int i = 0; i < 20; ++i) {
    const Shot shot = makeShot(c.sim, c.camera, c.vision, c.sim.seed, i);
    const ShotResult r = runner.runShot(i);
    ASSERT_EQ(r.balls.size(), shot.balls.size());
    ASSERT_EQ(r.lying.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_EQ(r.lying[k].ball.p, shot.lying[k].p);
      if (r.lying[k].moved()) continue;
      ++still;
      EXPECT_NEAR((r.lying[k].p_final - shot.lying[k].p).norm(), 0.0, 1e-6);
      EXPECT_EQ(r.lying[k].fate, BallFate::Stopped);
    }
    board.add(r);
  }
  EXPECT_GT(still, 30);
  EXPECT_EQ(board.balls(), 20);
  EXPECT_NE(board.table().find("40 balls lay on the pitch, not counted above"), std::string::npos);
}

// Balls thrown at up to 6 m/s from 0.8 m run to the end, are scored, and land in a 5-6 m/s band.
TEST(Match, FastCloseShots) {
  Config c;
  c.sim.shots.speed_min = 4.0;
  c.sim.shots.speed_max = 6.0;
  c.sim.shots.release_distance_min = 0.8;
  c.sim.shots.release_distance_max = 1.2;
  MatchRunner runner(c);
  Scoreboard board(c.sim.shots.speed_max);
  for (int i = 0; i < 12; ++i) {
    const ShotResult r = runner.runShot(i);
    EXPECT_LT(r.stats.duration, c.sim.shots.max_duration);
    EXPECT_GT(r.stats.detections, 0);
    for (const BallOutcome& o : r.balls) EXPECT_NE(o.fate, BallFate::Rolling);
    board.add(r);
  }
  ASSERT_EQ(board.bands().size(), 6u);
  EXPECT_EQ(board.bands()[4].balls + board.bands()[5].balls, 12);
  EXPECT_NE(board.table().find("5.0-6.0 m/s"), std::string::npos);
}

// Servos 20 % slower than their datasheet (a 10 V supply) are learnt, through the emulated
// Dynamixel bus, in the warm-up moves: every shot's kalman planner starts from them (the
// shoulder and wrist; the warm-up never saturates the elbow).
TEST(Match, WarmUpLearnsSlowServos) {
  Config c;
  c.sim.model_error.supply_voltage = 10.0;
  MatchRunner runner(c);
  ASSERT_NE(runner.learnt(), nullptr);
  for (int j = 0; j < 3; ++j) {
    const double truth = runner.plant().servos[static_cast<std::size_t>(j)].speed_scale;
    EXPECT_NEAR(truth, 0.8, 0.01);
    const ServoEstimate& e = runner.learnt()->estimate(j);
    // The elbow turns less than its P band in a keeper's moves along the goal line, so it is
    // never driven saturated there and keeps its datasheet (nothing to learn from).
    if (j == 1) {
      EXPECT_EQ(e.stretches, 0);
      EXPECT_DOUBLE_EQ(e.speed_scale, 1.0);
      continue;
    }
    EXPECT_GT(e.stretches, 0) << "joint " << j;
    EXPECT_NEAR(e.speed_scale, truth, 0.03) << "joint " << j << ", " << e.stretches << " stretches";
  }
  c.sim.arm_warmup_moves = 0;
  EXPECT_EQ(MatchRunner(c).learnt(), nullptr);
}

} // namespace gk
