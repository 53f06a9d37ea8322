#include "analytics/metrics/grasp.h"

#include <cmath>
#include <stdexcept>

namespace st::analytics {

std::string GraspOptions::Check() const {
  if (!(close_below_rad > 0 && open_above_rad > close_below_rad && open_above_rad < 3.2))
    return "need 0 < close_below_rad < open_above_rad < pi";
  if (!(min_grasp_s >= 0)) return "min_grasp_s must not be negative";
  if (!(max_gap_s > 0)) return "max_gap_s must be positive";
  return "";
}

GraspMetrics ComputeGrasps(const std::vector<std::int64_t>& t_us, const std::vector<double>& gripper_rad, const GraspOptions& options) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("grasp options: " + e);
  if (t_us.size() != gripper_rad.size()) throw std::invalid_argument("grasps: one gripper value per time");
  enum class State { kUnknown, kOpen, kClosed };
  State state = State::kUnknown;
  bool grasping = false;
  std::int64_t grasp_begin = 0, last_t = 0;
  GraspMetrics m;
  const auto max_gap_us = static_cast<std::int64_t>(options.max_gap_s * 1e6);
  auto finish = [&](std::int64_t end_us) {
    if (grasping && static_cast<double>(end_us - grasp_begin) * 1e-6 >= options.min_grasp_s) m.intervals.push_back({grasp_begin, end_us});
    grasping = false;
  };
  for (size_t k = 0; k < t_us.size(); ++k) {
    if (k > 0 && t_us[k] < t_us[k - 1]) throw std::invalid_argument("grasps: time goes backwards at sample " + std::to_string(k));
    const double g = gripper_rad[k];
    // An unknown reading (a frame the tracker lost) is no evidence either way: the state holds until the
    // known readings are farther apart than max_gap_s.
    if (!std::isfinite(g)) continue;
    if (state != State::kUnknown && t_us[k] - last_t > max_gap_us) {
      finish(last_t);
      state = State::kUnknown;
    }
    if (g > options.open_above_rad) {
      if (state == State::kClosed) finish(t_us[k]);
      state = State::kOpen;
    } else if (g < options.close_below_rad) {
      if (state == State::kOpen) grasping = true, grasp_begin = t_us[k];
      state = State::kClosed;
    }
    last_t = t_us[k];
  }
  finish(last_t);
  m.grasps = static_cast<int>(m.intervals.size());
  for (const auto& i : m.intervals) m.grasp_time_s += static_cast<double>(i.end_us - i.begin_us) * 1e-6;
  m.mean_grasp_s = m.grasps > 0 ? m.grasp_time_s / m.grasps : 0.0;
  return m;
}

GraspMetrics ComputeGrasps(const std::vector<InstrumentSample>& samples, const std::string& port, const GraspOptions& options) {
  std::vector<std::int64_t> t;
  std::vector<double> g;
  for (const auto& s : samples)
    if (s.port == port) t.push_back(s.t_us), g.push_back(s.present() ? s.gripper_rad : InstrumentSample::kUnknown);
  return ComputeGrasps(t, g, options);
}

}  // namespace st::analytics
