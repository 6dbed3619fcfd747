#include "gk/processes/peer_watch.hpp"

#include <spdlog/spdlog.h>

namespace gk {

void PeerWatch::heard(double now) {
  if (gone_) spdlog::info("{}: {} are back", channel_, what_);
  gone_ = false;
  last_ = now;
}

bool PeerWatch::check(double now) {
  if (last_ < 0.0 || gone_ || now - last_ <= timeout_) return gone_;
  gone_ = true;
  spdlog::warn("{}: no {} for {:.1f} s: {} Waiting.", channel_, what_, now - last_, hint_);
  return true;
}

bool refusedMessage(bool decoded, const std::string& error, const std::string& channel, long& refused) {
  if (decoded) return false;
  ++refused;
  spdlog::warn("{}: message refused: {}", channel, error);
  return true;
}

} // namespace gk
