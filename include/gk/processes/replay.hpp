#pragma once
/// `goalkeeper replay`: a recorded session (an lcm-logger file) fed through the planner and
/// the arm controller on a virtual clock, as fast as the machine goes and deterministically:
/// the same log and configuration give the same decisions, bit for bit. The planner plans on
/// each detection message's own publish time, as the planner process does, so its decisions
/// are compared one for one with what the log recorded the planner deciding.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gk/config/config.hpp"
#include "gk/processes/lcm_log.hpp"

namespace gk {

struct ReplayOptions {
  /// Where the planner's arm state comes from: the logged GK_ARM_STATUS (true: what the
  /// field planner heard) or the replayed controller on simulated servos (false).
  bool arm_from_log = true;
};

/// One planner decision: after a detection frame.
struct ReplayDecision {
  double t = 0.0;             ///< Seconds since the epoch: the detections' publish time.
  std::string camera;
  std::int64_t frame_number = 0;
  bool has_target = false;
  int ball_id = 0;            ///< Tracked ball answered; 0 for the ready pose.
  Pose2 paddle;               ///< Metres and radians, frame W.
  double t_arrival = 0.0;     ///< Seconds since the epoch.
};

struct ReplayReport {
  long events = 0;            ///< Log events read.
  long frames = 0;            ///< Detection frames planned on.
  long arm_status = 0;        ///< Arm status messages in the log.
  long logged_plans = 0;      ///< GK_PLAN messages in the log.
  long logged_worlds = 0;     ///< GK_WORLD messages in the log.
  long other = 0;             ///< Events on other channels (frames, calibration).
  long rejected = 0;          ///< Messages refused (malformed, bad values), each logged.
  std::vector<ReplayDecision> decisions;
  /// Decisions paired with what the planner logged for the same frame: its GK_WORLD state
  /// (which names the frame by its publish time), or without any in the log, the GK_PLAN
  /// that followed the frame.
  long compared = 0;
  long agreeing = 0;          ///< Of those, the same paddle pose commanded (1 um, 1 urad; not the ball ids) or both none.
  std::optional<long> first_disagreement; ///< Index into decisions.
  long cycles = 0;            ///< Controller cycles run.
  long unreachable = 0;       ///< Cycles whose target was out of reach, limits or keep-out.
  long home_cycles = 0;       ///< Cycles sent home for want of a fresh plan (lcm.plan_timeout).
  double t_first = 0.0;       ///< Seconds since the epoch: the first event's log time.
  double t_last = 0.0;        ///< Seconds since the epoch: the last event's log time.
  std::string error;          ///< A corrupt log: what is wrong and where (the report covers what came before).
};

/// Throws ConfigError / std::invalid_argument on settings the planner or controller refuse.
ReplayReport replayLog(const Config& config, LcmLogReader& log, ReplayOptions options = {});

/// The report as JSON, deterministic (no paths, no wall time).
std::string replayJson(const ReplayReport& report);

} // namespace gk
