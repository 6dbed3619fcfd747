#include "gk/processes/replay.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <lcm/eventlog.h>
#include <lcm/lcm-cpp.hpp>

#include "gk/common/rng.hpp"
#include "gk/messages/convert.hpp"
#include "gk/planner/ball_model.hpp"
#include "gk/processes/planner_node.hpp"

namespace gk {
namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("gk_replay_test_" + std::to_string(::getpid()) + "_" + name)).string();
}

void writeEvent(lcm_eventlog_t* log, std::int64_t utime, const std::string& channel, const void* data, std::size_t size) {
  lcm_eventlog_event_t e{};
  e.timestamp = utime;
  e.channellen = static_cast<std::int32_t>(channel.size());
  e.datalen = static_cast<std::int32_t>(size);
  e.channel = const_cast<char*>(channel.c_str());
  e.data = const_cast<void*>(data);
  ASSERT_EQ(lcm_eventlog_write_event(log, &e), 0);
}

// What liblcm's own writer puts in a log, our reader reads back event for event (and
// liblcm's reader agrees on the same file).
TEST(LcmLogReader, ReadsWhatLiblcmWrites) {
  const std::string path = tempPath("diff.log");
  Rng rng(11);
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> written;
  {
    lcm_eventlog_t* log = lcm_eventlog_create(path.c_str(), "w");
    ASSERT_NE(log, nullptr);
    for (int i = 0; i < 200; ++i) {
      std::string channel = "CH_" + std::to_string(rng.below(7));
      std::vector<std::uint8_t> data(rng.below(3000));
      for (std::uint8_t& b : data) b = static_cast<std::uint8_t>(rng.below(256));
      writeEvent(log, 1'700'000'000'000'000 + i * 1000, channel, data.data(), data.size());
      written.emplace_back(channel, data);
    }
    lcm_eventlog_destroy(log);
  }
  LcmLogReader reader(path);
  lcm_eventlog_t* theirs = lcm_eventlog_create(path.c_str(), "r");
  ASSERT_NE(theirs, nullptr);
  LogEvent e;
  std::string error;
  for (std::size_t i = 0; i < written.size(); ++i) {
    ASSERT_EQ(reader.next(e, error), LcmLogReader::Status::Ok) << error;
    lcm_eventlog_event_t* t = lcm_eventlog_read_next_event(theirs);
    ASSERT_NE(t, nullptr);
    EXPECT_EQ(e.channel, written[i].first);
    EXPECT_EQ(e.data, written[i].second);
    EXPECT_EQ(e.timestamp, t->timestamp);
    EXPECT_EQ(e.eventnum, t->eventnum);
    EXPECT_EQ(e.channel, std::string(t->channel, static_cast<std::size_t>(t->channellen)));
    lcm_eventlog_free_event(t);
  }
  EXPECT_EQ(reader.next(e, error), LcmLogReader::Status::End);
  lcm_eventlog_destroy(theirs);
  std::filesystem::remove(path);
}

// A log cut short, with a wrong sync word or a corrupt length ends with an error naming
// the file and the byte, never a crash or a huge allocation.
TEST(LcmLogReader, CorruptLogsAreNamed) {
  const std::string path = tempPath("corrupt.log");
  {
    lcm_eventlog_t* log = lcm_eventlog_create(path.c_str(), "w");
    const std::string payload(100, 'x');
    writeEvent(log, 1, "A", payload.data(), payload.size());
    writeEvent(log, 2, "B", payload.data(), payload.size());
    lcm_eventlog_destroy(log);
  }
  std::vector<char> bytes(std::filesystem::file_size(path));
  std::ifstream(path, std::ios::binary).read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  const std::size_t second = bytes.size() / 2;  // two events of the same size
  const auto rewrite = [&](const std::vector<char>& b) {
    std::ofstream(path, std::ios::binary | std::ios::trunc).write(b.data(), static_cast<std::streamsize>(b.size()));
  };
  const auto secondError = [&] {
    LcmLogReader r(path);
    LogEvent e;
    std::string error;
    EXPECT_EQ(r.next(e, error), LcmLogReader::Status::Ok) << error;
    EXPECT_EQ(r.next(e, error), LcmLogReader::Status::Error);
    return error;
  };
  rewrite(std::vector<char>(bytes.begin(), bytes.end() - 10));
  EXPECT_NE(secondError().find("byte " + std::to_string(second) + ": event 2 cut short"), std::string::npos);
  std::vector<char> b = bytes;
  b[second] = 0;
  rewrite(b);
  EXPECT_NE(secondError().find("sync word"), std::string::npos);
  b = bytes;
  b[second + 24] = 0x7f;  // data length: ~2 GB
  rewrite(b);
  EXPECT_NE(secondError().find("corrupt"), std::string::npos);
  std::filesystem::remove(path);
  EXPECT_THROW(LcmLogReader(tempPath("missing.log")), std::runtime_error);
}

struct Recorder {
  lcm_eventlog_t* log = nullptr;
  std::int64_t utime = 0;
  int plans_to_drop = 0;  ///< The logger misses this many plans first.
  /// Each frame is written after the world state that answers it, as two senders on a
  /// multicast group can reach a logger.
  bool worlds_first = false;
  std::vector<std::uint8_t> held;  ///< A detections message waiting for its world state.
  void on(const void* data, std::size_t size, const std::string& channel) {
    if (channel == msg::kPlanChannel && plans_to_drop > 0) {
      --plans_to_drop;
      return;
    }
    if (worlds_first && channel == msg::kDetectionsChannel) {
      held.assign(static_cast<const std::uint8_t*>(data), static_cast<const std::uint8_t*>(data) + size);
      return;
    }
    writeEvent(log, utime, channel, data, size);
    if (worlds_first && channel == msg::kWorldChannel && !held.empty()) {
      writeEvent(log, utime, msg::kDetectionsChannel, held.data(), held.size());
      held.clear();
    }
  }
};

/// A session as lcm-logger would record it: detections of a shot and arm status in, the
/// planner node's plans out, all on one in-process LCM. Returns the log's path.
/// `stray`: the log also holds one frame the live planner never saw, a ball seen once far
/// from the shot (its track takes an id in the replay, so the thrown ball's ids shift by one).
std::string recordSession(const std::string& name, int plans_to_drop = 0, bool with_worlds = false,
                          bool worlds_first = false, bool stray = false) {
  const std::string path = tempPath(name);
  Config config;
  lcm::LCM bus("memq://");
  double now = 0.0;
  PlannerNode node(config, bus, [&] { return now; });
  Recorder rec;
  rec.log = lcm_eventlog_create(path.c_str(), "w");
  rec.plans_to_drop = plans_to_drop;
  rec.worlds_first = worlds_first;
  std::vector<LcmSubscription> subs;
  for (const char* ch : {msg::kDetectionsChannel, msg::kArmStatusChannel, msg::kPlanChannel})
    subs.push_back(subscribeLcm<Recorder, &Recorder::on>(bus, ch, &rec));
  if (with_worlds) subs.push_back(subscribeLcm<Recorder, &Recorder::on>(bus, msg::kWorldChannel, &rec));
  const double t0 = 1.8e9;
  const RollingBall ball{0.0, Vec2(2.2, 0.2), Vec2(-3.0, -0.25), 0.3};
  for (int k = 0; k < 200; ++k) {  // 1 s at 200 Hz of arm status, frames at 60 Hz
    const double t = k / 200.0;
    now = t0 + t;
    rec.utime = std::llround(now * 1e6);
    if (stray && k == 0) {
      DetectionFrame f;
      f.camera = "front";
      f.frame_number = 1000;
      f.t_exposure = now - 0.04;
      Detection d;
      d.color = BallColor::Green;
      d.p_W = Vec3(1.0, -0.6, 0.021);
      d.cov_W = Mat3::Identity() * 4e-6;
      f.balls.push_back(d);
      const std::vector<std::uint8_t> bytes = msg::encodeDetections(f, rec.utime);
      writeEvent(rec.log, rec.utime, msg::kDetectionsChannel, bytes.data(), bytes.size());
    }
    ArmStatus s;
    s.q_present = {0.3 + 0.1 * t, 1.2 - 0.2 * t, -0.5};
    const std::vector<std::uint8_t> a = msg::encodeArmStatus(s, now, rec.utime);
    bus.publish(msg::kArmStatusChannel, a.data(), static_cast<unsigned>(a.size()));
    if (k % 3 == 0 && t < 0.8) {
      DetectionFrame f;
      f.camera = "front";
      f.frame_number = k / 3;
      f.t_exposure = now - 0.04;
      Detection d;
      d.color = BallColor::Green;
      const Vec2 p = ball.position(t - 0.04);
      d.p_W = Vec3(p.x(), p.y(), 0.021);
      d.cov_W = Mat3::Identity() * 4e-6;
      f.balls.push_back(d);
      const std::vector<std::uint8_t> bytes = msg::encodeDetections(f, rec.utime);
      bus.publish(msg::kDetectionsChannel, bytes.data(), static_cast<unsigned>(bytes.size()));
    }
    node.spinOnce(0.0);
    node.spinOnce(0.0);
  }
  lcm_eventlog_destroy(rec.log);
  return path;
}

// A recorded session replays to the very plans the planner made live, and twice to the same bytes.
TEST(Replay, ReproducesTheRecordedPlansDeterministically) {
  const std::string path = recordSession("session.log");
  Config config;
  LcmLogReader a(path);
  const ReplayReport r = replayLog(config, a);
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.frames, 54);
  EXPECT_EQ(r.logged_plans, 54);
  EXPECT_EQ(r.arm_status, 200);
  EXPECT_EQ(r.compared, 54);
  EXPECT_EQ(r.agreeing, 54);
  int targets = 0;
  for (const ReplayDecision& d : r.decisions) targets += d.has_target && d.ball_id != 0;
  EXPECT_GT(targets, 20) << "the ball threatens the goal";
  EXPECT_GT(r.cycles, 150);
  LcmLogReader b(path);
  EXPECT_EQ(replayJson(replayLog(config, b)), replayJson(r));

  // The planner given the replayed arm instead: different arm state, so it may decide
  // otherwise, but still deterministically.
  LcmLogReader c(path), d(path);
  EXPECT_EQ(replayJson(replayLog(config, c, ReplayOptions{false})), replayJson(replayLog(config, d, ReplayOptions{false})));
  std::filesystem::remove(path);
}

// A plan the logger missed leaves its frame unanswered; the frames after it are still
// paired with their own plans (not shifted by one).
TEST(Replay, AMissedPlanDoesNotShiftThePairing) {
  const std::string path = recordSession("missed.log", 1);
  Config config;
  LcmLogReader log(path);
  const ReplayReport r = replayLog(config, log);
  EXPECT_EQ(r.frames, 54);
  EXPECT_EQ(r.logged_plans, 53);
  EXPECT_EQ(r.compared, 53);
  EXPECT_EQ(r.agreeing, 53);
  std::filesystem::remove(path);
}

// With world states in the log, each decision is paired with the one naming its frame,
// even where the log holds the answer before the frame (two senders' order is not kept).
TEST(Replay, PairsByTheWorldStatesFrameTime) {
  const std::string path = recordSession("worlds.log", 0, true, true);
  Config config;
  LcmLogReader log(path);
  const ReplayReport r = replayLog(config, log);
  EXPECT_EQ(r.frames, 54);
  EXPECT_EQ(r.logged_worlds, 54);
  EXPECT_EQ(r.compared, 54);
  EXPECT_EQ(r.agreeing, 54);
  std::filesystem::remove(path);
}

// A stray frame in the log, which the live planner never saw, shifts every track id of the
// replay by one; the decisions still command the same paddle poses, and are compared by
// those, not by the ids (the ids made 73 % of a real log "differ").
TEST(Replay, ComparesDecisionsByWhatTheyCommand) {
  const std::string path = recordSession("stray.log", 0, true, false, true);
  Config config;
  LcmLogReader log(path);
  const ReplayReport r = replayLog(config, log);
  EXPECT_EQ(r.frames, 55);
  EXPECT_EQ(r.compared, 54);
  EXPECT_EQ(r.agreeing, 54);
  int shifted = 0;
  for (const ReplayDecision& d : r.decisions) shifted += d.has_target && d.ball_id == 2;
  EXPECT_GT(shifted, 20) << "the stray ball should have taken id 1";
  std::filesystem::remove(path);
}

// One flipped timestamp in a log (9e12 s, where 1/2000 s is below the clock's resolution) at
// the fastest control rate: the replay ends, and the events after it run the controller again.
TEST(Replay, HugeTimestampDoesNotStopTheClock) {
  const std::string path = tempPath("huge_time.log");
  lcm_eventlog_t* log = lcm_eventlog_create(path.c_str(), "w");
  ArmStatus s;
  const auto status = [&](double t) {
    const std::int64_t utime = std::llround(t * 1e6);
    const std::vector<std::uint8_t> a = msg::encodeArmStatus(s, t, utime);
    writeEvent(log, utime, msg::kArmStatusChannel, a.data(), a.size());
  };
  for (int k = 0; k < 10; ++k) status(1.8e9 + k * 0.01);
  status(9.0e12);
  for (int k = 10; k < 20; ++k) status(1.8e9 + k * 0.01);
  lcm_eventlog_destroy(log);
  Config config;
  config.arm.control_rate = 2000.0;
  LcmLogReader reader(path);
  const ReplayReport r = replayLog(config, reader);
  EXPECT_EQ(r.arm_status, 21);
  // 0.09 s at 2000 Hz in each of the two stretches (181 cycles each), and one at the jump.
  EXPECT_GE(r.cycles, 360);
  EXPECT_LE(r.cycles, 366);
  std::filesystem::remove(path);
}

// A log cut short replays what it holds and says where it ends.
TEST(Replay, CutShortLogReportsWhereAndKeepsWhatCameBefore) {
  const std::string path = recordSession("cut.log");
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2 + 7);
  Config config;
  LcmLogReader log(path);
  const ReplayReport r = replayLog(config, log);
  EXPECT_NE(r.error.find("cut short"), std::string::npos) << r.error;
  EXPECT_GT(r.frames, 10);
  EXPECT_EQ(r.agreeing, r.compared);
  std::filesystem::remove(path);
}

} // namespace
} // namespace gk
