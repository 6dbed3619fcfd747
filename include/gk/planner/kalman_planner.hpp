#pragma once
/// planner.kind: kalman. Balls tracked with an EKF each (KalmanTracker), detections timed
/// at mid-exposure so the camera's latency is compensated, paths predicted from the filter
/// and met where InterceptPlanner says; the ready pose when nothing threatens.
#include <memory>

#include "gk/arm/reach_learning.hpp"
#include "gk/planner/intercept.hpp"
#include "gk/planner/kalman_tracker.hpp"
#include "gk/planner/planner.hpp"

namespace gk {

/// The arm as a planner knows it from Planner::armState: the last joint angles reported
/// and their rates.
struct ArmEstimate {
  JointAngles q{};  ///< Radians, the last report (the ready pose until told).
  JointAngles w{};  ///< Rad/s, from the last two reports when 0..0.1 s apart; zero otherwise.
  double t = -1.0;  ///< Seconds, when q held; negative before any report.

  void report(const JointAngles& q_present, double t_now);
};

class KalmanPlanner final : public Planner {
public:
  /// Throws std::invalid_argument on bad settings or a ready pose the arm cannot take.
  /// `reach` is the datasheet's; with planner.reach_learning it is retimed as the servos
  /// are learnt from armState and the goals this planner sets.
  KalmanPlanner(const PlannerConfig& config, const ArmConfig& arm, std::shared_ptr<const ReachModel> reach);

  Plan update(const DetectionFrame& frame, double now) override;
  void armState(const JointAngles& q_present, double t) override;
  /// Forgets every ball and the arm's state; what it learnt of the servos stays (they are
  /// the same servos).
  void reset() override;
  /// Starts from what `learner` knows of the servos (a robot that has played before), with
  /// `timed` its reach model already retimed for learner.plant() (built when null).
  void learntServos(const ServoLearner& learner, std::shared_ptr<const ReachModel> timed) override;
  std::vector<TrackSummary> tracks() const override;

  const KalmanTracker& tracker() const { return tracker_; }
  const ServoLearner& learner() const { return learner_; }
  /// The reach model intercepts are timed with now.
  const ReachModel& reach() const { return *reach_; }
  /// The threats of the last update, as predicted then.
  const std::vector<Threat>& threats() const { return threats_; }

private:
  PlannerConfig config_;
  ArmConfig arm_;
  KalmanTracker tracker_;
  InterceptPlanner intercept_;
  JointAngles q_ready_{};
  ArmEstimate arm_state_;
  std::shared_ptr<const ReachModel> datasheet_; ///< The reach model as given.
  std::shared_ptr<const ReachModel> reach_;     ///< The one in use (retimed for learner_).
  ServoLearner learner_;
  Plan decide(const DetectionFrame& frame, double now);
  /// Retimes the reach model if a learnt scale has moved by retime_threshold.
  void retime();
  /// Relative standard deviation of reach times: the least certain joint's speed.
  double reachSigma() const;
  std::vector<Threat> threats_;
  std::optional<Intercept> last_; ///< The intercept of the last update that had one.
  std::vector<int> met_;          ///< Tracks met by the paddle and gone off their path since.
};

/// planner.kind: oracle. Knows every ball's true release and deceleration the moment it
/// is released (onTruth) and plans with InterceptRule::SoonestArm: the save rate an arm
/// with these servos can reach at all. Detections are ignored.
class OraclePlanner final : public Planner {
public:
  OraclePlanner(const PlannerConfig& config, const ArmConfig& arm, std::shared_ptr<const ReachModel> reach);

  Plan update(const DetectionFrame& frame, double now) override;
  void armState(const JointAngles& q_present, double t) override;
  Plan onTruth(const BallTruth& ball, double now) override;
  void reset() override;
  std::vector<TrackSummary> tracks() const override;

private:
  /// Replans from the arm's present state: on each release and once a planned contact is past.
  void replan(double now);
  Plan current() const;

  PlannerConfig config_;
  InterceptPlanner intercept_;
  JointAngles q_ready_{};
  ArmEstimate arm_state_;
  Pose2 ready_;
  std::vector<BallTruth> balls_;
  std::vector<int> done_;            ///< Ball ids whose contact time has passed.
  std::optional<Intercept> plan_;
};

} // namespace gk
