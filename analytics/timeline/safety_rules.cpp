#include "analytics/timeline/safety_rules.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace st::analytics {

double NoFlyZone::Depth(const Eigen::Vector3d& p) const {
  switch (kind) {
    case Kind::kBox: {
      const Eigen::Vector3d lo = p - a_mm, hi = b_mm - p;
      return std::min(lo.minCoeff(), hi.minCoeff());
    }
    case Kind::kSphere: return radius_mm - (p - a_mm).norm();
    case Kind::kHalfSpace: return (p - a_mm).dot(b_mm.normalized());
  }
  return -1.0;
}

std::string NoFlyZone::Check() const {
  if (!a_mm.allFinite() || !b_mm.allFinite()) return "zone '" + name + "' has non-finite coordinates";
  if (kind == Kind::kBox && !(b_mm.array() > a_mm.array()).all()) return "box zone '" + name + "' needs max > min on every axis";
  if (kind == Kind::kSphere && !(radius_mm > 0)) return "sphere zone '" + name + "' needs a positive radius";
  if (kind == Kind::kHalfSpace && !(b_mm.norm() > 0)) return "half-space zone '" + name + "' needs a non-zero normal";
  return "";
}

std::string SafetyRules::Check() const {
  for (const auto& z : zones)
    if (auto e = z.Check(); !e.empty()) return e;
  if (!(idle_limit_s > 0)) return "idle_limit_s must be positive";
  if (!(idle_radius_mm > 0)) return "idle_radius_mm must be positive";
  if (!(max_tip_speed_mm_s > 0)) return "max_tip_speed_mm_s must be positive";
  if (!(speed_window_s > 0)) return "speed_window_s must be positive";
  return "";
}

SafetyMonitor::SafetyMonitor(SafetyRules rules) : rules_(std::move(rules)) {
  if (const auto e = rules_.Check(); !e.empty()) throw std::invalid_argument(e);
}

std::vector<Alert> SafetyMonitor::Push(const InstrumentSample& s) {
  std::vector<Alert> out;
  Port& p = ports_[s.port];
  if (!s.present() || !s.has_tip()) {
    if (!s.present()) p = Port{};
    return out;
  }
  if (s.code != p.code) {
    p = Port{};
    p.code = s.code;
  }
  const std::string who = s.instrument.empty() ? s.code : s.instrument;
  const Eigen::Vector3d tip = s.tip_in_room_mm;
  for (const auto& z : rules_.zones) {
    const double depth = z.Depth(tip);
    if (depth > 0 && !p.inside.count(z.name)) {
      p.inside.insert(z.name);
      out.push_back({s.t_us, s.port, who, "no_fly_zone", depth,
                     AlertText("tip entered no-fly zone '%s', %.1f mm inside", z.name, depth)});
    } else if (depth <= 0) {
      p.inside.erase(z.name);
    }
  }
  if (rules_.idle_types.count(s.type)) {
    if (!p.has_anchor || (tip - p.anchor).norm() > rules_.idle_radius_mm) {
      p.anchor = tip;
      p.anchor_us = s.t_us;
      p.has_anchor = true;
      p.idle_fired = false;
    } else if (!p.idle_fired && (s.t_us - p.anchor_us) / 1e6 >= rules_.idle_limit_s) {
      p.idle_fired = true;
      const double still_s = (s.t_us - p.anchor_us) / 1e6;
      out.push_back({s.t_us, s.port, who, "idle_instrument", still_s,
                     AlertText("%s has not moved for %.0f s", s.type, still_s)});
    }
  }
  const auto window_us = static_cast<std::int64_t>(rules_.speed_window_s * 1e6);
  p.history.emplace_back(s.t_us, tip);
  while (p.history.size() > 2 && p.history[1].first <= s.t_us - window_us) p.history.pop_front();
  const auto& [t0, p0] = p.history.front();
  if (s.t_us - t0 >= window_us / 2 && s.t_us > t0) {
    const double speed = (tip - p0).norm() / ((s.t_us - t0) / 1e6);
    if (speed > rules_.max_tip_speed_mm_s && !p.fast) {
      p.fast = true;
      out.push_back({s.t_us, s.port, who, "tip_speed", speed, AlertText("%s tip moving at %.0f mm/s", who, speed)});
    } else if (speed <= rules_.max_tip_speed_mm_s * 0.8) {
      p.fast = false;  // re-arm with some hysteresis
    }
  }
  return out;
}

}  // namespace st::analytics
