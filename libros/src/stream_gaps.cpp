#include "stream_gaps.hpp"

#include <algorithm>

namespace tactile::ros_nodes {

std::optional<SensorGap> GapTracker::on_message(const std::string& topic, double stamp) {
  for (SensorGap& g : gaps_) {
    if (g.open && g.topic == topic) {
      g.to = std::max(g.to, stamp);
      g.open = false;
      last_[topic] = stamp;
      return g;
    }
  }
  const auto last = last_.find(topic);
  std::optional<SensorGap> gap;
  if (last != last_.end() && stamp - last->second > max_gap_s_) {
    gap = SensorGap{topic, last->second, stamp, false};
    gaps_.push_back(*gap);
  }
  last_[topic] = stamp;
  return gap;
}

void GapTracker::mark_open(const std::string& topic, double since, double until) {
  for (SensorGap& g : gaps_) {
    if (g.open && g.topic == topic) {
      g.to = std::max(g.to, until);
      return;
    }
  }
  const auto last = last_.find(topic);
  gaps_.push_back({topic, last != last_.end() ? last->second : since, until, true});
}

std::vector<SensorGap> GapTracker::overlapping(double after, double until) const {
  std::vector<SensorGap> out;
  for (const SensorGap& g : gaps_) {
    if (g.from < until && g.to > after) out.push_back(g);
  }
  return out;
}

nlohmann::json gaps_to_json(const std::vector<SensorGap>& gaps) {
  nlohmann::json out = nlohmann::json::array();
  for (const SensorGap& g : gaps) {
    out.push_back({{"topic", g.topic},
                   {"from", g.from},
                   {"to", g.to},
                   {"silent_s", g.to - g.from},
                   {"open", g.open}});
  }
  return out;
}

}  // namespace tactile::ros_nodes
