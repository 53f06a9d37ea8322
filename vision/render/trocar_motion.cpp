#include "vision/render/trocar_motion.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace st::vision {
namespace {

// A smooth random signal in [-1, 1]: three sinusoids with seeded frequencies (0.03-0.35 Hz) and phases.
struct Wander {
  double f[3], p[3], a[3];
  explicit Wander(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    double total = 0;
    for (int k = 0; k < 3; ++k) {
      f[k] = 0.03 + 0.32 * uni(rng) / (k + 1);
      p[k] = 2 * M_PI * uni(rng);
      a[k] = 1.0 / (k + 1);
      total += a[k];
    }
    for (double& x : a) x /= total;
  }
  double operator()(double t) const {
    double s = 0;
    for (int k = 0; k < 3; ++k) s += a[k] * std::sin(2 * M_PI * f[k] * t + p[k]);
    return s;
  }
};

}  // namespace

std::string TrocarMotionOptions::Check() const {
  if (!pivot_in_room.allFinite() || !(pivot_in_room.z() > 200)) return "pivot_in_room must be finite and at least 200 mm below the ceiling";
  if (!(max_tilt_deg >= 0 && max_tilt_deg <= 45)) return "max_tilt_deg must be in [0, 45]";
  if (!(fps > 0 && fps <= 1000)) return "fps must be in (0, 1000]";
  if (!(insertion_min_mm <= insertion_max_mm)) return "insertion_min_mm must not exceed insertion_max_mm";
  if (!(max_instrument_tilt_deg >= 0 && max_instrument_tilt_deg < 10)) return "max_instrument_tilt_deg must be in [0, 10)";
  InstrumentState probe = instrument;
  probe.insertion_mm = insertion_max_mm;
  if (auto e = probe.Check(); !e.empty()) return "instrument: " + e;
  probe.insertion_mm = insertion_min_mm;
  if (auto e = probe.Check(); !e.empty()) return "instrument: " + e;
  return "";
}

Eigen::Matrix3d TrocarRotation(double spin_rad, double tilt_x_rad, double tilt_y_rad) {
  const Eigen::Matrix3d base = Eigen::Vector3d(1, -1, -1).asDiagonal();
  return (Eigen::AngleAxisd(spin_rad, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(tilt_x_rad, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(tilt_y_rad, Eigen::Vector3d::UnitY()))
             .toRotationMatrix() *
         base;
}

std::vector<TrocarMotionSample> GenerateTrocarMotion(const TrocarMotionOptions& o, int frames) {
  if (auto e = o.Check(); !e.empty()) throw std::invalid_argument("trocar motion: " + e);
  if (frames < 0) throw std::invalid_argument("trocar motion: frames must not be negative");
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const Wander tilt_x(rng), tilt_y(rng), spin(rng), insertion(rng), itx(rng), ity(rng), roll(rng);
  const double deg = M_PI / 180.0;
  const bool hesitant = o.profile == MotionProfile::kHesitant;
  // Tremor: 8-12 Hz, independent phases per axis.
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double f_tremor = 8.0 + 4.0 * uni(rng), ph[4] = {2 * M_PI * uni(rng), 2 * M_PI * uni(rng), 2 * M_PI * uni(rng), 2 * M_PI * uni(rng)};
  std::vector<TrocarMotionSample> out;
  out.reserve(static_cast<size_t>(frames));
  double progress = 0, pause_left = 0, speed = 1;
  double drift_x = 0, drift_y = 0;
  const double dt = 1.0 / o.fps;
  for (int n = 0; n < frames; ++n) {
    const double t = n * dt;
    if (hesitant) {
      // Stop and go: pauses of 0.3-1.2 s, then moves at a varying speed with occasional small reversals.
      if (pause_left > 0) {
        pause_left -= dt;
      } else {
        if (uni(rng) < 0.6 * dt) pause_left = 0.3 + 0.9 * uni(rng);
        if (uni(rng) < 1.0 * dt) speed = 0.4 + 1.4 * uni(rng) * (uni(rng) < 0.15 ? -0.6 : 1.0);
        progress += speed * dt;
      }
      drift_x = 0.98 * drift_x + 0.02 * gauss(rng) * 0.8;
      drift_y = 0.98 * drift_y + 0.02 * gauss(rng) * 0.8;
    } else {
      progress = t;
    }
    const double tremor = hesitant ? 1.0 : 0.0;
    auto tr = [&](int k) { return tremor * std::sin(2 * M_PI * f_tremor * t + ph[k]); };
    TrocarMotionSample s;
    s.t_s = t;
    const double ax = o.max_tilt_deg * deg * (0.85 * tilt_x(progress)) + (0.3 * tr(0) + drift_x) * deg;
    const double ay = o.max_tilt_deg * deg * (0.85 * tilt_y(progress)) + (0.3 * tr(1) + drift_y) * deg;
    const double sp = (o.spin_deg + 0.5 * o.spin_range_deg * spin(progress)) * deg;
    s.room_from_trocar.linear() = TrocarRotation(sp, ax, ay);
    s.room_from_trocar.translation() = o.pivot_in_room;
    s.instrument = o.instrument;
    s.instrument.present = true;
    const double mid = 0.5 * (o.insertion_min_mm + o.insertion_max_mm), half = 0.5 * (o.insertion_max_mm - o.insertion_min_mm);
    s.instrument.insertion_mm = std::clamp(mid + half * 0.95 * insertion(progress * 1.3) + 0.5 * tr(2), o.insertion_min_mm, o.insertion_max_mm);
    s.instrument.tilt_x_rad = o.max_instrument_tilt_deg * deg * itx(progress);
    s.instrument.tilt_y_rad = o.max_instrument_tilt_deg * deg * ity(progress);
    s.instrument.roll_rad = std::remainder(3.0 * M_PI * roll(progress * 0.7) + 0.02 * tr(3), 2 * M_PI);
    out.push_back(s);
  }
  return out;
}

}  // namespace st::vision
