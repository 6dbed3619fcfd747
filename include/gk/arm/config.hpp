#pragma once
/// Arm geometry, servos and controller settings (report sections II.C to II.E).
#include <array>

#include "gk/common/schema.hpp"

namespace gk {

/// The Dynamixel models the report's arm uses.
enum class ServoModelId { AX12A, MX28 };

inline constexpr Choice<ServoModelId> kServoModelChoices[] = {{"ax12a", ServoModelId::AX12A},
                                                              {"mx28", ServoModelId::MX28}};

/// One joint: which servo drives it, its limits, and its motion parameters.
///
/// Joint angles are right-handed about +z (counter-clockwise seen from above),
/// zero with the link pointing along its parent's x axis.
struct JointConfig {
  int id = 1;                               ///< Dynamixel id on the bus.
  ServoModelId model = ServoModelId::MX28;  ///< Selects resolution, speed and torque data.
  double min_deg = -110.0;                  ///< Degrees, lower joint limit.
  double max_deg = 110.0;                   ///< Degrees, upper joint limit.
  double zero_offset_deg = 180.0;           ///< Degrees, servo angle at which the joint angle is zero.
  int direction = 1;                        ///< +1 or -1: servo angle sign relative to joint angle.
  /// rad/s^2: stall torque over the inertia the joint moves (links, servos downstream,
  /// and the motor's rotor reflected through its gearbox); docs/physics-servo.md derives it.
  double max_acceleration = 330.0;
  double command_delay = 0.004;             ///< Seconds from goal written to motion starting.
  /// Degrees of position error at which the servo's drive saturates: the P gain
  /// (MX-28: 1023 / (P/8) ticks) or compliance slope (AX-12A) expressed as an angle.
  double proportional_band_deg = 22.5;

  template <class V>
  void visit(V& v) {
    v.value("id", id, Range{0, 253}, "Dynamixel id");
    v.choice("model", model, std::span{kServoModelChoices}, "servo model: ax12a or mx28");
    v.value("min_deg", min_deg, Range{-180.0, 180.0}, "degrees, lower joint limit");
    v.value("max_deg", max_deg, Range{-180.0, 180.0}, "degrees, upper joint limit");
    v.value("zero_offset_deg", zero_offset_deg, Range{0.0, 360.0}, "degrees, servo angle at joint zero");
    v.value("direction", direction, Range{-1, 1}, "+1 or -1, servo angle sign relative to joint angle");
    v.value("max_acceleration", max_acceleration, Range{1.0, 100000.0}, "rad/s^2, stall torque / inertia");
    v.value("command_delay", command_delay, Range{0.0, 0.5}, "s, goal written to motion starting");
    v.value("proportional_band_deg", proportional_band_deg, Range{0.1, 180.0},
            "degrees of error at which the drive saturates (P gain / compliance slope)");
  }
};

/// Where the paddle waits when nothing threatens. Frame W.
struct ReadyPose {
  double x = 0.13;          ///< Metres, paddle centre.
  double y = 0.0;           ///< Metres, paddle centre.
  double heading_deg = 0.0; ///< Degrees, direction of x_E (the paddle faces along it).

  template <class V>
  void visit(V& v) {
    v.value("x", x, Range{-1.0, 1.0}, "m, paddle centre, world frame");
    v.value("y", y, Range{-1.0, 1.0}, "m, paddle centre, world frame");
    v.value("heading_deg", heading_deg, Range{-180.0, 180.0}, "degrees, paddle facing direction");
  }
};

/// Where the arm must never be (frame B: origin on the shoulder axis, x_B forward
/// toward the field, the robot's own frame behind at x_B < 0). Checked on the goals'
/// pose and on the straight joint-space path to them before any goal is sent.
///
/// The ground needs no zone here: every joint turns about a vertical axis, so no joint
/// angle moves the paddle or a link up or down. The paddle rides on the felt and the
/// links clear it by link_clearance whatever the angles; what stays to enforce is in plan view.
struct KeepOutConfig {
  /// Metres from the shoulder axis that the centre lines of the forearm, the wrist, the
  /// paddle mount (wrist to face centre) and the paddle face must keep: the shoulder
  /// MX-28's footprint around its axis (~0.035 m) plus half a link width (0.018 m),
  /// so a link's side clears the servo body. The upper arm is mounted on the shoulder
  /// and is exempt. 0 switches the check off.
  double radius = 0.053;
  /// Metres, x_B: the elbow, wrist, links and both ends of the paddle face stay at
  /// x_B >= x_min, in front of the robot's frame and ground support behind the shoulder.
  /// A limit on centre lines: put it half a link width in front of the frame.
  double x_min = -0.03;
  /// Poses checked along the straight joint-space path from the present angles to the
  /// goals (the goals are the last); the servos' own paths bow a little from it.
  int path_samples = 16;

  template <class V>
  void visit(V& v) {
    v.value("radius", radius, Range{0.0, 0.5}, "m, forearm and paddle keep this far from the shoulder axis (0: off)");
    v.value("x_min", x_min, Range{-1.0, 1.0}, "m, frame B: elbow, wrist, links and paddle stay at x >= x_min");
    v.value("path_samples", path_samples, Range{1, 1000}, "poses checked along the joint-space path to a goal");
  }
};

/// Joint angles the arm parks at on shutdown, where torque goes off. Degrees, the
/// JointConfig convention: all zero is the arm stretched straight out along +x_B.
struct HomePose {
  double shoulder_deg = 0.0; ///< Degrees, q0.
  double elbow_deg = 0.0;    ///< Degrees, q1.
  double wrist_deg = 0.0;    ///< Degrees, q2.

  template <class V>
  void visit(V& v) {
    v.value("shoulder_deg", shoulder_deg, Range{-180.0, 180.0}, "degrees, shoulder angle at home");
    v.value("elbow_deg", elbow_deg, Range{-180.0, 180.0}, "degrees, elbow angle at home");
    v.value("wrist_deg", wrist_deg, Range{-180.0, 180.0}, "degrees, wrist angle at home");
  }
};

/// Learning the servos' real speed and acceleration from the arm's reported positions
/// (ServoLearner): planner.reach_learning. Each joint's drive is fitted on the stretches
/// of its moves where it is saturated (its goal farther than the P band), as the servo
/// model's torque-speed line dw/dt = a (u - w / w0), by Bayesian least squares from the
/// datasheet figures.
struct ReachLearningConfig {
  bool enabled = true;          ///< Learn, and time intercepts with what is learnt.
  /// Seconds of reported positions in one fitted stretch: long enough that position ticks
  /// do not dominate the velocity change, short against a move (0.1-0.4 s).
  double window = 0.02;
  /// Fraction: standard deviation of the prior on each joint's speed and acceleration
  /// scales (the datasheet's figures are the prior mean). Servos differ +-10 % and a
  /// supply 1 V low costs 9 % (docs/physics.md), so 0.15 lets a few moves overrule it.
  double prior_sigma = 0.15;
  /// Rad/s: velocity error the fit allows for on top of the position ticks' (the model's
  /// own error: friction, load, a ball against the paddle).
  double model_noise = 0.15;
  /// Fraction of the datasheet no-load speed a joint must move at, towards its goal, at
  /// both ends of a stretch: a stalled or blocked joint is not the servo's speed.
  double min_speed_fraction = 0.2;
  /// Residuals beyond this many standard deviations are down-weighted (Huber).
  double outlier_sigmas = 3.0;
  /// Seconds of fitted motion over which old evidence fades (a servo warming up slows).
  double memory = 30.0;
  /// Seconds from a goal being planned to it acting on the servo, at most: stretches
  /// begin this long after the goal last changed direction or came within the P band.
  double goal_lag = 0.015;
  double min_scale = 0.3;       ///< Lower bound of a learnt speed or acceleration scale.
  double max_scale = 3.0;       ///< Upper bound of it.
  /// Fraction: the reach model is retimed when a joint's learnt speed or acceleration
  /// scale has moved this much since it was last timed (a plant seen before costs microseconds).
  double retime_threshold = 0.02;

  template <class V>
  void visit(V& v) {
    v.value("enabled", enabled, "learn the servos' speed and acceleration and time intercepts with them");
    v.value("window", window, Range{0.002, 1.0}, "s of reported positions in one fitted stretch");
    v.value("prior_sigma", prior_sigma, Range{0.001, 10.0}, "fraction, prior std dev of the speed and acceleration scales");
    v.value("model_noise", model_noise, Range{0.0, 100.0}, "rad/s, velocity error allowed beyond the position ticks'");
    v.value("min_speed_fraction", min_speed_fraction, Range{0.0, 1.0},
            "fraction of no-load speed a joint must move at for a stretch to count");
    v.value("outlier_sigmas", outlier_sigmas, Range{0.5, 100.0}, "residuals beyond this many sigma are down-weighted");
    v.value("memory", memory, Range{0.1, 1.0e6}, "s of fitted motion over which old evidence fades");
    v.value("goal_lag", goal_lag, Range{0.0, 1.0}, "s, a planned goal to acting on the servo, at most");
    v.value("min_scale", min_scale, Range{0.01, 1.0}, "lower bound of a learnt scale");
    v.value("max_scale", max_scale, Range{1.0, 100.0}, "upper bound of a learnt scale");
    v.value("retime_threshold", retime_threshold, Range{0.0, 1.0}, "fraction a scale moves before the reach model is retimed");
  }
};

struct ArmConfig {
  double upper_length = 0.10;     ///< Metres, shoulder axis to elbow axis (report: upper_len).
  double fore_length = 0.10;      ///< Metres, elbow axis to wrist axis (report: fore_len).
  double paddle_width = 0.09;     ///< Metres, along y_E.
  double paddle_thickness = 0.012;///< Metres, along x_E.
  double paddle_offset = 0.03;    ///< Metres, wrist axis to the centre of the paddle's face.
  double link_width = 0.036;      ///< Metres, footprint width of a link with its servo.
  double height = 0.05;           ///< Metres, height of links and paddle (for camera occlusion).
  /// Metres from the felt to the links' underside. Links above a ball (42.7 mm) pass over
  /// it: only the paddle, which reaches down to the felt, and the base stop balls.
  double link_clearance = 0.05;
  double control_rate = 200.0;    ///< Hz, controller cycles (goal write + position read).
  /// Milliseconds: the Protocol 2.0 servos' Bus Watchdog (98), armed once torque is on: a
  /// servo that hears no packet for this long stops where it is, however the host failed
  /// (the arm's process killed with its supervisor, the machine hung, the adapter pulled).
  /// In 20 ms steps (rounded up), at most 2540; 0 leaves it off. 1.0 servos have none.
  double bus_watchdog_ms = 100.0;
  /// Degrees: Way 1 and Way 2 whose total joint travel differs by less than this
  /// count as similar, and the one with both joints turning the same way wins (II.E).
  double way_tie_tolerance_deg = 5.0;
  ReadyPose ready;
  HomePose home;
  KeepOutConfig keepout;
  JointConfig shoulder{1, ServoModelId::MX28, -110.0, 110.0, 180.0, 1, 330.0, 0.004, 22.5};
  JointConfig elbow{2, ServoModelId::MX28, -150.0, 150.0, 180.0, 1, 600.0, 0.004, 22.5};
  // The AX-12A's last tick, 1023, is 299.7 degrees: with its centre at 150 the wrist reaches +149.7.
  JointConfig wrist{3, ServoModelId::AX12A, -150.0, 149.7, 150.0, 1, 470.0, 0.004, 9.4};

  /// Metres from the shoulder axis: the farthest any part of the paddle can sweep.
  double sweepRadius() const { return upper_length + fore_length + paddle_offset + 0.5 * paddle_width; }

  template <class V>
  void visit(V& v) {
    v.value("upper_length", upper_length, Range{0.01, 1.0}, "m, shoulder to elbow");
    v.value("fore_length", fore_length, Range{0.01, 1.0}, "m, elbow to wrist");
    v.value("paddle_width", paddle_width, Range{0.005, 1.0}, "m, paddle face width");
    v.value("paddle_thickness", paddle_thickness, Range{0.001, 0.2}, "m, paddle thickness");
    v.value("paddle_offset", paddle_offset, Range{0.0, 0.5}, "m, wrist axis to paddle face centre");
    v.value("link_width", link_width, Range{0.001, 0.2}, "m, link footprint width");
    v.value("height", height, Range{0.0, 0.5}, "m, height of links and paddle above the ground");
    v.value("link_clearance", link_clearance, Range{0.0, 0.5}, "m, felt to the links' underside");
    v.value("control_rate", control_rate, Range{1.0, 2000.0}, "Hz, controller cycle rate");
    v.value("bus_watchdog_ms", bus_watchdog_ms, Range{0.0, 2540.0},
            "ms a Protocol 2.0 servo waits for a packet before it stops (bus watchdog, 20 ms steps; 0: off)");
    v.value("way_tie_tolerance_deg", way_tie_tolerance_deg, Range{0.0, 180.0},
            "degrees, Way 1/Way 2 travel difference treated as a tie");
    v.section("ready", ready, "ready pose of the paddle");
    v.section("home", home, "joint angles parked at on shutdown (servo home), torque then off");
    v.section("keepout", keepout, "zones the arm never enters: the base around the shoulder, the frame behind it");
    v.section("shoulder", shoulder, "shoulder joint (theta0)");
    v.section("elbow", elbow, "elbow joint (theta1)");
    v.section("wrist", wrist, "wrist joint (theta2)");
  }
};

} // namespace gk
