#include "gk/sim/scoreboard.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace gk {
namespace {

std::string degOrNull(const std::optional<double>& rad) {
  return rad ? fmt::format("{:.2f}", radToDeg(*rad)) : std::string("null");
}

} // namespace

std::string_view toString(BallFate f) {
  switch (f) {
  case BallFate::Rolling: return "rolling";
  case BallFate::Stopped: return "stopped";
  case BallFate::Goal: return "goal";
  case BallFate::Wide: return "wide";
  case BallFate::Away: return "away";
  }
  return "unknown";
}

std::pair<double, double> BandScore::saveRateInterval95() const {
  if (on_target <= 0) return {0.0, 1.0};
  constexpr double z = 1.959963984540054;  // the normal's 97.5 % quantile
  const double n = on_target;
  const double p = saveRate();
  const double centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
  const double half = z / (1.0 + z * z / n) * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

Scoreboard::Scoreboard(double speed_max) {
  // The bands of the issue tracker's acceptance tests: 1-1.5, 1.5-2, 2-3, 3-4 m/s, and a
  // band per m/s up to 6 m/s (the hard preset's throws) and beyond while below speed_max,
  // so that every preset's figures are reported in the same bands (empty bands are left
  // out of the table, not of the JSON).
  for (const auto& [lo, hi] : {std::pair{1.0, 1.5}, {1.5, 2.0}, {2.0, 3.0}, {3.0, 4.0}, {4.0, 5.0}, {5.0, 6.0}}) {
    BandScore b;
    b.min_speed = lo;
    b.max_speed = hi;
    bands_.push_back(b);
  }
  while (bands_.back().max_speed < speed_max - 1e-9) {
    BandScore b;
    b.min_speed = bands_.back().max_speed;
    b.max_speed = b.min_speed + 1.0;
    bands_.push_back(b);
  }
}

void Scoreboard::add(const ShotResult& shot) {
  ++shots_;
  if (by_count_.size() < shot.balls.size()) by_count_.resize(shot.balls.size());
  for (const BallOutcome& o : shot.balls) {
    const double v = o.release.speed;
    auto count = [&](BandScore& b) {
      ++b.balls;
      b.on_target += o.on_target ? 1 : 0;
      b.saves += o.saved() ? 1 : 0;
    };
    count(total_);
    count(by_count_[shot.balls.size() - 1]);
    for (std::size_t i = 0; i < bands_.size(); ++i) {
      const bool top = i + 1 == bands_.size();
      if (v >= bands_[i].min_speed && (v < bands_[i].max_speed || (top && v <= bands_[i].max_speed))) count(bands_[i]);
    }
    goals_ += o.goal() ? 1 : 0;
    deflected_in_ += (o.goal() && !o.on_target) ? 1 : 0;
  }
  for (const LyingOutcome& l : shot.lying) {
    ++lying_;
    lying_moved_ += l.moved() ? 1 : 0;
    lying_in_goal_ += l.fate == BallFate::Goal ? 1 : 0;
  }
  results_.push_back(shot);
}

std::string Scoreboard::table() const {
  std::string s = fmt::format("{:<14} {:>6} {:>10} {:>6}   {}\n", "speed band", "balls", "on target", "saves",
                              "save rate [95 % interval]");
  auto row = [&](const std::string& name, const BandScore& b) {
    const auto [lo, hi] = b.saveRateInterval95();
    const std::string rate =
        b.on_target > 0 ? fmt::format("{:.1f} %  [{:.1f}, {:.1f}]", 100.0 * b.saveRate(), 100.0 * lo, 100.0 * hi) : "-";
    s += fmt::format("{:<14} {:>6} {:>10} {:>6}   {}\n", name, b.balls, b.on_target, b.saves, rate);
  };
  for (const BandScore& b : bands_)
    if (b.balls > 0) row(fmt::format("{:.1f}-{:.1f} m/s", b.min_speed, b.max_speed), b);
  row("all", total_);
  if (by_count_.size() > 1)
    for (std::size_t k = 0; k < by_count_.size(); ++k)
      if (by_count_[k].balls > 0) row(fmt::format("{}-ball shots", k + 1), by_count_[k]);
  if (deflected_in_ > 0) s += fmt::format("({} off-target balls deflected into the goal)\n", deflected_in_);
  if (lying_ > 0)
    s += fmt::format("({} balls lay on the pitch, not counted above: {} were set rolling, {} ended in the goal)\n",
                     lying_, lying_moved_, lying_in_goal_);
  const ReboundSummary r = rebounds();
  if (r.blocked > 0) {
    s += fmt::format("rebounds: {} balls left the arm, {} stayed out of the goal", r.blocked, r.kept_out);
    if (r.aimed > 0)
      s += fmt::format("; aim error median {:.1f} deg, {:.0f} % within 20 deg", radToDeg(r.median_aim_error),
                       100.0 * r.within_20deg / r.aimed);
    s += "\n";
  }
  return s;
}

ReboundSummary Scoreboard::rebounds() const {
  ReboundSummary r;
  std::vector<double> errors;
  for (const ShotResult& shot : results_) {
    for (const BallOutcome& o : shot.balls) {
      if (!o.rebound_heading) continue;
      ++r.blocked;
      r.kept_out += o.goal() ? 0 : 1;
      if (!o.aim_error) continue;
      errors.push_back(std::abs(*o.aim_error));
      r.within_20deg += std::abs(*o.aim_error) <= degToRad(20.0) ? 1 : 0;
    }
  }
  r.aimed = static_cast<int>(errors.size());
  if (!errors.empty()) {
    std::sort(errors.begin(), errors.end());
    const std::size_t n = errors.size();
    r.median_aim_error = n % 2 == 1 ? errors[n / 2] : 0.5 * (errors[n / 2 - 1] + errors[n / 2]);
  }
  return r;
}

std::string Scoreboard::shotLine(const ShotResult& shot) {
  std::string line;
  for (const BallOutcome& o : shot.balls) {
    const BallRelease& r = o.release;
    const char* verdict = !o.on_target ? (o.goal() ? "off target, deflected in" : "off target")
                                       : (o.saved() ? "on target, SAVED" : "on target, GOAL");
    std::string rebound;
    if (o.rebound_heading)
      rebound = fmt::format(", left the arm at {:+.0f} deg{}", radToDeg(*o.rebound_heading),
                            o.aim_error ? fmt::format(" ({:+.0f} deg off aim)", radToDeg(*o.aim_error)) : "");
    line += fmt::format("shot {:4d}  {:<6}  {:4.2f} m/s  from ({:5.2f}, {:+5.2f}) m  aim y {:+6.3f} m  {}{}{}\n",
                        shot.index + 1, toString(r.color), r.speed, r.p0.x(), r.p0.y(), r.aim_y, verdict,
                        o.on_target ? "" : fmt::format(" ({})", toString(o.fate_unguarded)), rebound);
  }
  return line;
}

std::string Scoreboard::bandJson(const BandScore& b) {
  const auto [lo, hi] = b.saveRateInterval95();
  return fmt::format(R"({{"min_speed": {:.1f}, "max_speed": {:.1f}, "balls": {}, "on_target": {}, "saves": {}, "save_rate": {:.6f}, "save_rate_ci95": [{:.6f}, {:.6f}]}})",
                     b.min_speed, b.max_speed, b.balls, b.on_target, b.saves, b.saveRate(), lo, hi);
}

std::string Scoreboard::json(const Config& config, std::optional<int> shots_asked) const {
  const auto band = &Scoreboard::bandJson;
  std::string s = "{\n";
  s += fmt::format("  \"seed\": {},\n  \"preset\": \"{}\",\n  \"shots\": {},\n  \"balls\": {},\n", config.sim.seed,
                   choiceName(kSimPresetChoices, config.sim.preset), shots_, total_.balls);
  if (shots_asked)
    s += fmt::format("  \"shots_asked\": {},\n  \"complete\": {},\n", *shots_asked, shots_ >= *shots_asked);
  s += fmt::format("  \"on_target\": {},\n  \"saves\": {},\n  \"goals\": {},\n  \"deflected_in\": {},\n",
                   total_.on_target, total_.saves, goals_, deflected_in_);
  s += fmt::format("  \"save_rate\": {:.6f},\n", total_.saveRate());
  s += "  \"bands\": [\n";
  for (std::size_t i = 0; i < bands_.size(); ++i) s += "    " + band(bands_[i]) + (i + 1 < bands_.size() ? ",\n" : "\n");
  s += "  ],\n";
  s += fmt::format("  \"planner\": \"{}\",\n", choiceName(kPlannerKindChoices, config.planner.kind));
  const ReboundSummary rb = rebounds();
  s += fmt::format(
      R"(  "rebound": {{"mode": "{}", "blocked": {}, "kept_out": {}, "aimed": {}, "median_aim_error_deg": {:.3f}, "within_20deg": {}}},)"
      "\n",
      choiceName(kReboundModeChoices, config.planner.rebound.mode), rb.blocked, rb.kept_out, rb.aimed,
      radToDeg(rb.median_aim_error), rb.within_20deg);
  s += fmt::format("  \"sensor\": \"{}\",\n  \"cameras\": {},\n  \"servo_bus\": \"{}\",\n",
                   choiceName(kSensorKindChoices, config.sim.sensor), 1 + config.extra_cameras.size(),
                   choiceName(kServoBusKindChoices, config.sim.servo_bus));
  s += fmt::format(R"(  "timing": {{"camera_rate_hz": {:.3f}, "camera_latency_s": {:.4f}, "control_rate_hz": {:.3f}, "physics_dt_s": {:.6f}}},)"
                   "\n",
                   config.camera.rate, config.camera.latency, config.arm.control_rate, config.sim.physics_dt);
  s += "  \"outcomes\": [\n";
  bool first = true;
  for (const ShotResult& r : results_) {
    for (const BallOutcome& o : r.balls) {
      s += first ? "" : ",\n";
      first = false;
      s += fmt::format(
          R"(    {{"shot": {}, "color": "{}", "speed": {:.4f}, "release": [{:.4f}, {:.4f}], "aim_y": {:.4f}, "rolling_decel": {:.4f}, "on_target": {}, "fate": "{}", "saved": {}, "arm_contacts": {}, "frames": {}, "plans": {}, "unreachable_cycles": {}, "final": [{:.4f}, {:.4f}], "rebound_heading_deg": {}, "aim_error_deg": {}}})",
          r.index + 1, toString(o.release.color), o.release.speed, o.release.p0.x(), o.release.p0.y(),
          o.release.aim_y, o.release.rolling_decel, o.on_target, toString(o.fate), o.saved(), o.arm_contacts,
          r.stats.frames, r.stats.plans, r.stats.unreachable, o.p_final.x(), o.p_final.y(), degOrNull(o.rebound_heading),
          degOrNull(o.aim_error));
      // The throws' effects (issue 15), only when configured: with them off the bytes are today's.
      if (config.sim.shots.release_slip_max > 0.0 || config.sim.shots.hand_time_max > 0.0) {
        s.pop_back();
        s += fmt::format(R"(, "slip": {:.4f}, "hand_time": {:.4f}}})", o.release.slip, o.release.hand_time);
      }
    }
  }
  s += "\n  ]";
  if (config.sim.shots.lying_balls_max > 0) {
    // Balls that lay on the pitch: reported, not scored.
    s += fmt::format(",\n  \"lying\": {{\"balls\": {}, \"moved\": {}, \"in_goal\": {}}}", lying_, lying_moved_,
                     lying_in_goal_);
  }
  s += "\n}\n";
  return s;
}

} // namespace gk
