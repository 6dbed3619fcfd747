#pragma once
// Private to gk::planner: the trackers' detection-to-ball assignment.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace gk::detail {

struct AssignPair {
  double cost;             ///< Smaller is better (a distance, a squared Mahalanobis distance).
  std::size_t ball;
  std::size_t detection;
};

struct Assignment {
  std::vector<bool> ball_matched;
  std::vector<bool> detection_matched;
  std::vector<AssignPair> matches; ///< In the order they were made, cheapest first.
};

/// Greedy global nearest neighbour: cheapest pairs first, each ball and each detection
/// used at most once. Ties are broken by index so the result never depends on sort stability.
inline Assignment assignGreedy(std::vector<AssignPair> pairs, std::size_t balls, std::size_t detections) {
  std::sort(pairs.begin(), pairs.end(), [](const AssignPair& a, const AssignPair& b) {
    if (a.cost != b.cost) return a.cost < b.cost;
    if (a.ball != b.ball) return a.ball < b.ball;
    return a.detection < b.detection;
  });
  Assignment out{std::vector<bool>(balls, false), std::vector<bool>(detections, false), {}};
  for (const AssignPair& p : pairs) {
    if (out.ball_matched[p.ball] || out.detection_matched[p.detection]) continue;
    out.ball_matched[p.ball] = true;
    out.detection_matched[p.detection] = true;
    out.matches.push_back(p);
  }
  return out;
}

} // namespace gk::detail
