// Dexterity metrics of one instrument's trajectory. Every metric states its formula and unit; p(t) is the
// smoothed tip (mm), v = dp/dt, a = d2p/dt2, j = d3p/dt3 by central differences on the uniform grid,
// s(t) = |v(t)|. Sums and integrals run over the trajectory's segments; nothing is counted across a gap.
//
//   completion_time_s        last - first observation of the instrument, s
//   present_time_s           total duration of the segments, s
//   path_length_mm           sum |p[k+1] - p[k]|, mm
//   depth_path_mm            sum |d[k+1] - d[k]| of the insertion depth d along the shaft, mm; when the depth
//                            is unknown but the axis u is known, sum |(p[k+1] - p[k]) . u[k]|; NaN otherwise
//   economy_of_motion        path length of the tip low-passed at intent_cutoff_hz (the gross, intended
//                            movement) / path_length_mm; 1 = no wasted motion, dimensionless
//   mean_speed_mm_s          path_length_mm / present_time_s, mm/s
//   peak_speed_mm_s          max s(t), mm/s
//   mean_acceleration_mm_s2  mean |a(t)|, mm/s^2
//   log_dimensionless_jerk   LDLJ = -ln( T^3 / max(s)^2 * integral |j|^2 dt ) per window of sparc_window_s
//                            (T its duration), duration-weighted mean; higher is smoother (Hogan & Sternad 2009)
//   jerk_rms_mm_s3           sqrt(mean |j(t)|^2), mm/s^3
//   sparc                    spectral arc length of s(t) per window (Balasubramanian et al. 2015): arc length of
//                            |S(f)|/|S(0)| over [0, fc], fc adaptive (<= 10 Hz, amplitude >= 0.05), negated;
//                            spectrum zero-padded to the next power of two (the paper pads 4 levels more:
//                            its values are slightly longer arcs; ours keep an hour within budget)
//                            duration-weighted mean; closer to 0 is smoother, dimensionless
//   submovements             number of speed peaks above idle_speed_mm_s that rise by at least
//                            submovement_prominence_mm_s above the troughs on both sides, count
//   idle_time_s              total time of runs of at least min_idle_s with s(t) < idle_speed_mm_s, s
//   mean_curvature_radius_mm mean over moving samples (s >= idle_speed_mm_s) of min(R, curvature_radius_cap_mm),
//                            R = |v|^3 / |v x a| (the thesis's mu max(curv, th) with curv the curvature), mm
//   bbox_area_mm2            (max x - min x)(max y - min y) in the room frame (thesis), mm^2
//   hull_area_mm2            convex hull area of the (x, y) projection, mm^2
//   bbox_volume_mm3          product of the x, y, z ranges, mm^3
//   hf_energy_share          energy of the unsmoothed tip above hf_cutoff_hz (Hann-windowed spectra on tiles of
//                            the largest power of two within window_s: 256 samples at 30 Hz)
//                            over its total energy sum |p - mean p|^2 per segment, three axes; 0..1 (tremor;
//                            the thesis's || T(f)_HF / N || as a share, so that it does not scale with the path)
//   mean_distance_to_centre_mm  mean |p - c|, c the centroid of the path (the centre of motion), mm
//   angular_path_rad         sum of angles between successive axis directions, rad; NaN without an axis
//   gripper_path_rad         sum |g[k+1] - g[k]| of the jaw angle, rad; NaN when unknown
// Thread-safety: plain values and free functions; safe from any thread.
#pragma once
#include <string>

#include "analytics/trajectory/trajectory.h"

namespace st::analytics {

struct MetricsOptions {
  // Below this tip speed, mm/s, the hand counts as still: smoothed tracking noise stays under ~2 mm/s,
  // deliberate laparoscopic movements exceed ~10 mm/s.
  double idle_speed_mm_s = 5.0;
  // Shortest stillness, s, counted as idle time: shorter stops are the turn-arounds inside a movement.
  double min_idle_s = 0.5;
  // Rise of a speed peak above its neighbouring troughs, mm/s, for it to count as a sub-movement.
  double submovement_prominence_mm_s = 5.0;
  // Radius of curvature cap, mm: straight stretches have unbounded radius and would dominate the mean.
  double curvature_radius_cap_mm = 1000.0;
  // Tremor band lower edge, Hz: physiological tremor lies at 8-12 Hz, voluntary motion below 5 Hz.
  double hf_cutoff_hz = 6.0;
  // Cut-off of the "intended movement" path for economy of motion, Hz: gross transport movements last
  // a second or more.
  double intent_cutoff_hz = 1.0;
  // Window of the smoothness and spectral measures, s: they are defined for single movements, not hours;
  // 10 s holds a few movements and bounds the FFT size.
  double window_s = 10.0;
  std::string Check() const;
};

struct InstrumentMetrics {
  std::string port, code, instrument;
  double completion_time_s = 0, present_time_s = 0;
  double path_length_mm = 0, depth_path_mm = 0, economy_of_motion = 0;
  double mean_speed_mm_s = 0, peak_speed_mm_s = 0, mean_acceleration_mm_s2 = 0;
  double log_dimensionless_jerk = 0, jerk_rms_mm_s3 = 0, sparc = 0;
  double submovements = 0, idle_time_s = 0, mean_curvature_radius_mm = 0;
  double bbox_area_mm2 = 0, hull_area_mm2 = 0, bbox_volume_mm3 = 0;
  double hf_energy_share = 0, mean_distance_to_centre_mm = 0;
  double angular_path_rad = 0, gripper_path_rad = 0;
};

// Metrics of one trajectory; throws std::invalid_argument when options fail Check(). A trajectory with no
// segment gives zeros and its completion time.
InstrumentMetrics ComputeInstrumentMetrics(const Trajectory& trajectory, const MetricsOptions& options = {});

// The speed s(t), mm/s, of one segment by central differences (one-sided at the ends).
Eigen::VectorXd SegmentSpeed(const TrajectorySegment& segment, double rate_hz);

}  // namespace st::analytics
