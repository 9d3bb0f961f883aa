#pragma once
// Recent exact states of every actor, so a LiDAR sweep can interpolate poses at any instant
// of the last second (a sweep spans several SUMO steps).
#include <deque>
#include <lb/core/pose.hpp>
#include <lb/core/types.hpp>
#include <vector>

namespace lb {

class PoseHistory {
 public:
  explicit PoseHistory(double keep_s = 2.0) : keep_s_(keep_s) {}
  void push(double t_s, const std::vector<ActorState>& states) {
    entries_.push_back({t_s, states});
    while (entries_.size() > 2 && entries_.front().t_s < t_s - keep_s_) entries_.pop_front();
  }
  double earliest_s() const { return entries_.empty() ? 0.0 : entries_.front().t_s; }
  // States at t (poses interpolated; clamped to the known interval).
  std::vector<ActorState> at(double t_s) const {
    if (entries_.empty()) return {};
    if (t_s <= entries_.front().t_s) return entries_.front().states;
    for (size_t i = 1; i < entries_.size(); ++i) {
      const Entry& a = entries_[i - 1];
      const Entry& b = entries_[i];
      if (t_s > b.t_s) continue;
      const double alpha = b.t_s > a.t_s ? (t_s - a.t_s) / (b.t_s - a.t_s) : 1.0;
      std::vector<ActorState> out = b.states;
      for (size_t k = 0; k < out.size() && k < a.states.size(); ++k)
        out[k].T_world_vehicle =
            interpolate(a.states[k].T_world_vehicle, b.states[k].T_world_vehicle, alpha);
      return out;
    }
    return entries_.back().states;
  }

 private:
  struct Entry {
    double t_s;
    std::vector<ActorState> states;
  };
  double keep_s_;
  std::deque<Entry> entries_;
};

}  // namespace lb
