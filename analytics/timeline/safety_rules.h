// Safety rules on live instrument tips (room frame, mm): a tip inside a no-fly zone (box, sphere or
// half-space), a grasper or retractor holding still longer than a limit (it may be compressing tissue),
// and a tip moving faster than a limit. Each rule fires once when its condition starts and re-arms when
// the condition clears, so an alert is news, not a stream.
// Speed is measured over speed_window_s (the tip moved |p(t) - p(t - w)| / w), which filters the
// frame-to-frame jitter of the pose chain instead of differentiating it.
// Thread-safety: a SafetyMonitor is confined to one thread (one per room); SafetyRules is a value.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "analytics/samples/instrument_sample.h"
#include "analytics/timeline/timeline_event.h"

namespace st::analytics {

struct NoFlyZone {
  enum class Kind { kBox, kSphere, kHalfSpace };
  std::string name;
  Kind kind = Kind::kSphere;
  Eigen::Vector3d a_mm = Eigen::Vector3d::Zero();  // box: min corner; sphere: centre; half-space: a point on its plane
  Eigen::Vector3d b_mm = Eigen::Vector3d::Zero();  // box: max corner; half-space: normal pointing into the zone
  double radius_mm = 0.0;                          // sphere
  // How deep the point is inside the zone, mm (> 0 inside, <= 0 outside).
  double Depth(const Eigen::Vector3d& p_in_room_mm) const;
  std::string Check() const;
};

struct SafetyRules {
  std::vector<NoFlyZone> zones;
  // Instrument types that must not hold still long (they grip or push tissue).
  std::set<std::string> idle_types = {"grasper", "retractor"};
  double idle_limit_s = 300.0;     // still this long fires; 5 min of unmoving traction is worth a look
  double idle_radius_mm = 3.0;     // "still": the tip stays within this distance of where it stopped
  double max_tip_speed_mm_s = 200.0;  // laparoscopic motion rarely passes 100 mm/s; 200 is a jerk
  double speed_window_s = 0.2;
  std::string Check() const;
};

class SafetyMonitor {
 public:
  explicit SafetyMonitor(SafetyRules rules);  // throws std::invalid_argument

  std::vector<Alert> Push(const InstrumentSample& sample);

 private:
  struct Port {
    std::string code;
    std::set<std::string> inside;  // zones the tip is in
    Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
    std::int64_t anchor_us = 0;
    bool idle_fired = false, fast = false, has_anchor = false;
    std::deque<std::pair<std::int64_t, Eigen::Vector3d>> history;
  };
  SafetyRules rules_;
  std::map<std::string, Port> ports_;
};

}  // namespace st::analytics
