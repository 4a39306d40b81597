#pragma once
// Silences in the sensor streams (doc/ros.md, "Dropped topics"): a topic whose next
// message comes more than max_gap seconds (of header stamps) after its previous one, or
// that has not reached the end of a motion when the sensing node stops waiting for it. A
// motion during which any stream was silent is flagged in its contact event, and the
// probing node probes that point again instead of trusting a contact found on
// interpolated or missing data.
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace tactile::ros_nodes {

struct SensorGap {
  std::string topic;
  double from = 0.0;  // stamp (s) of the last message before the silence
  double to = 0.0;    // stamp of the first one after it, or (open) the motion end it missed
  bool open = false;  // the topic has not come back yet
};

class GapTracker {
 public:
  explicit GapTracker(double max_gap_s) : max_gap_s_(max_gap_s) {}

  // Every accepted message: the gap it ends, if its stamp follows the topic's previous one
  // by more than max_gap (an open gap of the topic is closed at this stamp instead).
  std::optional<SensorGap> on_message(const std::string& topic, double stamp);
  // A topic that did not reach `until` (a motion's end): an open gap from its last stamp
  // (or from `since` when it never sent anything).
  void mark_open(const std::string& topic, double since, double until);
  // The gaps that overlap the interval (after, until] of stamps.
  std::vector<SensorGap> overlapping(double after, double until) const;
  const std::vector<SensorGap>& all() const { return gaps_; }

 private:
  double max_gap_s_;
  std::map<std::string, double> last_;
  std::vector<SensorGap> gaps_;
};

// {"topic", "from", "to", "silent_s", "open"} for each gap.
nlohmann::json gaps_to_json(const std::vector<SensorGap>& gaps);

}  // namespace tactile::ros_nodes
