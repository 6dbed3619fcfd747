#pragma once
/// What the processes' shells share when messages arrive. PeerWatch: a peer heard on one channel: once it has been heard, says once when it goes quiet for
/// longer than lcm.peer_timeout (and what to check), and once when it is back. The process
/// keeps running either way; this only tells the user.
#include <string>
#include <utility>

namespace gk {

class PeerWatch {
public:
  /// `what`: the messages, e.g. "detections"; `hint`: what to check, e.g. "is `goalkeeper
  /// vision` running?"; `timeout` in seconds.
  PeerWatch(std::string channel, std::string what, std::string hint, double timeout)
      : channel_(std::move(channel)), what_(std::move(what)), hint_(std::move(hint)), timeout_(timeout) {}

  /// A message came at `now` (seconds, any clock as long as check() uses the same).
  void heard(double now);
  /// Says so if the peer has been quiet too long; true while it is.
  bool check(double now);
  bool gone() const { return gone_; }

private:
  std::string channel_;
  std::string what_;
  std::string hint_;
  double timeout_;
  double last_ = -1.0;  ///< Seconds; negative before the first message.
  bool gone_ = false;
};

/// Whether a decoded message is refused; if so, logs the channel and the reason and counts it.
bool refusedMessage(bool decoded, const std::string& error, const std::string& channel, long& refused);
template <class Decoded>
bool refused(const Decoded& d, const std::string& channel, long& counter) {
  return refusedMessage(d.value.has_value(), d.error, channel, counter);
}

} // namespace gk
