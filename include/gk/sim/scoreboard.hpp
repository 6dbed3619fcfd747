#pragma once
/// Scores of a simulated match, by speed band, as a table and as JSON.
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gk/config/config.hpp"
#include "gk/sim/match.hpp"

namespace gk {

struct BandScore {
  double min_speed = 0.0; ///< m/s, inclusive.
  double max_speed = 0.0; ///< m/s, exclusive (the top band includes it).
  int balls = 0;          ///< Balls rolled with an initial speed in the band.
  int on_target = 0;
  int saves = 0;

  /// saves / on_target, or 0 with no ball on target.
  double saveRate() const { return on_target > 0 ? static_cast<double>(saves) / on_target : 0.0; }
  /// The 95 % confidence interval of the save rate (Wilson's score interval, which stays
  /// inside [0, 1] and is honest at 0 or 100 %); [0, 1] with no ball on target.
  std::pair<double, double> saveRateInterval95() const;
};

/// Where blocked balls went (BallOutcome::rebound_heading, aim_error).
struct ReboundSummary {
  int blocked = 0;      ///< Balls that touched the arm.
  int kept_out = 0;     ///< Of those, balls that did not end in the goal.
  int aimed = 0;        ///< Of those, balls with an aim (rebound mode not block).
  double median_aim_error = 0.0; ///< Radians, median |aim error|.
  int within_20deg = 0; ///< Aimed balls within 20 degrees of their aim.
};

/// Scores thrown balls only: balls that lay on the pitch (ShotResult::lying) are counted
/// apart, never as shots, saves or goals.
class Scoreboard {
public:
  /// The bands 1-1.5, 1.5-2, 2-3, 3-4, 4-5 and 5-6 m/s, and one per m/s above while below speed_max.
  explicit Scoreboard(double speed_max = 6.0);
  void add(const ShotResult& shot);

  int shots() const { return shots_; }
  int balls() const { return total_.balls; }
  int onTarget() const { return total_.on_target; }
  int saves() const { return total_.saves; }
  int goals() const { return goals_; }
  const std::vector<BandScore>& bands() const { return bands_; }
  /// Entry k: the balls of shots that threw k + 1 balls (speed bounds 0), so that one-,
  /// two- and three-ball shots are reported apart; as long as the most balls a shot threw.
  const std::vector<BandScore>& byBallsPerShot() const { return by_count_; }
  double saveRate() const { return total_.saveRate(); }
  ReboundSummary rebounds() const;

  /// The summary table printed after a match.
  std::string table() const;
  /// The match as JSON: seed, counts, save rate, bands, timing settings, one entry per ball.
  /// Deterministic: the same shots give the same bytes.
  /// With `shots_asked`, also "shots_asked" and "complete" (shots() reached it), for a run that
  /// can be stopped before its end (sim --lcm on SIGINT), so that a cut-short JSON says so.
  std::string json(const Config& config, std::optional<int> shots_asked = std::nullopt) const;

  /// One band as the JSON object `json` lists in "bands".
  static std::string bandJson(const BandScore& b);
  const BandScore& total() const { return total_; }

  /// One line describing a finished shot, for the per-shot log.
  static std::string shotLine(const ShotResult& shot);

private:
  int shots_ = 0;
  int goals_ = 0;
  int deflected_in_ = 0; ///< Off-target balls the keeper turned into goals.
  int lying_ = 0;        ///< Balls that lay on the pitch at a shot's start (not scored).
  int lying_moved_ = 0;  ///< Of those, balls something set rolling.
  int lying_in_goal_ = 0;///< Of those, balls that ended in the goal (not goals: nobody shot them).
  BandScore total_;
  std::vector<BandScore> bands_;
  std::vector<BandScore> by_count_;
  std::vector<ShotResult> results_;
};

std::string_view toString(BallFate f);

} // namespace gk
