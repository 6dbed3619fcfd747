#pragma once
/// Pacing a recording's frames onto the wall clock (vision --bag, run --bag): each frame is
/// played as long after the first as it was recorded, except across a jump in the
/// recording's timestamps (a paused recorder, a clock set back, a flipped bit), which is
/// played on at one frame period instead of waited out. Pure: no clock, no threads.
#include <optional>

namespace gk {

class RecordingPace {
public:
  /// `frame_period`: seconds, one frame at the camera's rate; `max_gap`: seconds, the longest
  /// step between consecutive timestamps taken as recorded (longer, or backwards, is a jump).
  RecordingPace(double frame_period, double max_gap) : frame_period_(frame_period), max_gap_(max_gap) {}

  struct Step {
    double offset = 0.0;  ///< Seconds after the first frame at which to play this one.
    std::optional<double> jump;  ///< Seconds the timestamp jumped from the frame before, if it did.
  };

  /// The frame stamped `t_exposure` (seconds, the recording's clock).
  Step next(double t_exposure) {
    Step s;
    if (!started_) {
      started_ = true;
      t_first_ = t_previous_ = t_exposure;
    }
    const double gap = t_exposure - t_previous_;
    if (!(gap >= 0.0 && gap <= max_gap_)) {
      s.jump = gap;
      shift_ += gap - frame_period_;
    }
    t_previous_ = t_exposure;
    s.offset = t_exposure - t_first_ - shift_;
    return s;
  }

private:
  double frame_period_;
  double max_gap_;
  // Plain doubles and a flag (GCC 12 misreads optionals here as maybe uninitialised).
  bool started_ = false;
  double t_first_ = 0.0;     ///< Seconds, the first frame's timestamp.
  double t_previous_ = 0.0;  ///< Seconds, the last frame's timestamp.
  double shift_ = 0.0;       ///< Seconds taken out of the recording's timeline at its jumps.
};

} // namespace gk
