// A simulated two-handed peg transfer for report tests: each hand lifts an object from a peg, carries it
// across the board and lowers it on another peg, in minimum-jerk strokes (the bell-shaped speed profile of
// human reaching), with hand tremor and pauses whose size depends on skill. The tips move about trocar
// pivots, so insertion depth and tilt are those of a real laparoscopic instrument.
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "analytics/samples/instrument_sample.h"

namespace st::testing {

struct PegTransferSkill {
  double stroke_s = 1.2;  // one movement between waypoints
  double pause_s = 0.3;   // between strokes
  double tremor_mm = 0.2;  // amplitude of the hand's 9 Hz physiological tremor
  double overshoot = 0.0;  // fraction of a stroke overshot and corrected
  int transfers = 6;
};

inline PegTransferSkill ExpertPegTransfer() { return {1.1, 0.25, 0.1, 0.0, 6}; }
inline PegTransferSkill NovicePegTransfer() { return {2.4, 1.1, 0.5, 0.25, 6}; }

// Samples at 30 Hz of ports P1 (left hand) and P2 (right hand), ordered by time then port.
inline std::vector<analytics::InstrumentSample> PegTransferSamples(const PegTransferSkill& k, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> tracking(0.0, 0.08);  // the tracker's own noise, mm
  std::uniform_real_distribution<double> phase(0.0, 2 * M_PI);
  std::uniform_real_distribution<double> spread(-8.0, 8.0);
  const Eigen::Vector3d pivots[2] = {{-160, 40, 1150}, {160, 40, 1150}};
  const char* ports[2] = {"P1", "P2"};
  const char* codes[2] = {"red+blue", "green+green"};
  // Waypoints per hand: above a left peg, down, up, across to a right peg, down, up, back.
  std::vector<std::vector<std::pair<double, Eigen::Vector3d>>> plans(2);
  for (int hand = 0; hand < 2; ++hand) {
    double t = 0.4 * hand;  // the hands do not start in step
    const double side = hand == 0 ? -1.0 : 1.0;
    Eigen::Vector3d at(side * 60, -20, 1380);
    plans[hand].push_back({t, at});
    for (int i = 0; i < k.transfers; ++i) {
      const Eigen::Vector3d from(side * 70 + spread(rng), -40 + 16 * (i % 3) + spread(rng) * 0.5, 1400);
      const Eigen::Vector3d to(-side * 20 + spread(rng), 30 - 16 * (i % 3) + spread(rng) * 0.5, 1400);
      for (const Eigen::Vector3d& w : {Eigen::Vector3d(from - Eigen::Vector3d(0, 0, 30)), from,
                                       Eigen::Vector3d(from - Eigen::Vector3d(0, 0, 30)),
                                       Eigen::Vector3d(to - Eigen::Vector3d(0, 0, 30)), to,
                                       Eigen::Vector3d(to - Eigen::Vector3d(0, 0, 30))}) {
        if (k.overshoot > 0) {  // a novice passes the target and comes back
          const Eigen::Vector3d over = w + k.overshoot * (w - at);
          t += k.stroke_s * 0.8;
          plans[hand].push_back({t, over});
          at = over;
        }
        t += k.stroke_s;
        plans[hand].push_back({t, w});
        t += k.pause_s;
        plans[hand].push_back({t, w});
        at = w;
      }
    }
  }
  const double end_s = std::max(plans[0].back().first, plans[1].back().first) + 0.5;
  std::vector<analytics::InstrumentSample> out;
  std::size_t next[2] = {1, 1};
  double tremor_phase[2][3];
  for (auto& hand : tremor_phase)
    for (double& p : hand) p = phase(rng);
  for (int f = 0; f / 30.0 <= end_s; ++f) {
    const double t = f / 30.0;
    for (int hand = 0; hand < 2; ++hand) {
      auto& plan = plans[hand];
      while (next[hand] < plan.size() && plan[next[hand]].first < t) ++next[hand];
      Eigen::Vector3d tip;
      if (t <= plan.front().first) tip = plan.front().second;
      else if (next[hand] >= plan.size()) tip = plan.back().second;
      else {
        const auto& [t0, p0] = plan[next[hand] - 1];
        const auto& [t1, p1] = plan[next[hand]];
        const double s = std::clamp((t - t0) / std::max(t1 - t0, 1e-9), 0.0, 1.0);
        const double mj = s * s * s * (10 - 15 * s + 6 * s * s);  // minimum-jerk profile
        tip = p0 + mj * (p1 - p0);
      }
      const double swell = 1.0 + 0.3 * std::sin(2 * M_PI * 0.3 * t + hand);  // tremor waxes and wanes
      for (int axis = 0; axis < 3; ++axis)
        tip[axis] += k.tremor_mm * swell * std::sin(2 * M_PI * 9.0 * t + tremor_phase[hand][axis]) + tracking(rng);
      analytics::InstrumentSample s;
      s.t_us = static_cast<std::int64_t>(std::llround(t * 1e6));
      s.port = ports[hand];
      s.code = codes[hand];
      const Eigen::Vector3d shaft = tip - pivots[hand];
      s.insertion_mm = shaft.norm();
      s.tilt_deg = std::acos(std::clamp(shaft.normalized().z(), -1.0, 1.0)) * 180 / M_PI;
      s.roll_deg = 0;
      s.tip_in_room_mm = tip;
      s.confidence = 0.97;
      out.push_back(s);
    }
  }
  return out;
}

// The samples of one port between [from_s, to_s) as an ingest batch (DESIGN.md).
inline nlohmann::json BatchOf(const std::vector<analytics::InstrumentSample>& samples, const std::string& port,
                              std::int64_t seq, double from_s, double to_s) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& s : samples) {
    const double t = s.t_us * 1e-6;
    if (s.port != port || t < from_s || t >= to_s) continue;
    list.push_back({{"t_s", t},
                    {"instrument", s.code},
                    {"insertion_mm", s.insertion_mm},
                    {"tilt_deg", s.tilt_deg},
                    {"roll_deg", s.roll_deg},
                    {"tip_mm", {s.tip_in_room_mm.x(), s.tip_in_room_mm.y(), s.tip_in_room_mm.z()}},
                    {"confidence", s.confidence}});
  }
  return {{"port", port}, {"seq", seq}, {"samples", list}};
}

}  // namespace st::testing
