#include "analytics/metrics/metric_catalog.h"

namespace st::analytics {

const std::vector<MetricInfo>& MetricCatalog() {
  static const std::vector<MetricInfo> kCatalog = {
      {"completion_time_s", "s", Better::kLower, "completion time",
       "Rehearse the task's sequence until each step follows the last without hesitation."},
      {"path_length_mm", "mm", Better::kLower, "path length",
       "Plan each movement before making it and travel straight between targets."},
      {"depth_path_mm", "mm", Better::kLower, "depth travel along the shaft",
       "Set the insertion depth once per step instead of pumping the instrument in and out."},
      {"angular_path_rad", "rad", Better::kLower, "angular travel of the instrument axis",
       "Pivot the shaft less: approach targets from a steady angle and let the wrist or jaws do the fine work."},
      {"gripper_path_rad", "rad", Better::kLower, "jaw opening and closing",
       "Open and close the jaws once per grasp; repeated regrasping costs time and tissue."},
      {"grasps", "1", Better::kLower, "grasps (jaw closings)",
       "Place the jaws before closing them: one deliberate grasp instead of several attempts.", false},
      {"grasp_time_s", "s", Better::kNeither, "time grasping", "", false},
      {"economy_of_motion", "1", Better::kHigher, "economy of motion",
       "Cut corrective back-and-forth: move in one deliberate stroke and stop on target."},
      {"mean_speed_mm_s", "mm/s", Better::kNeither, "mean speed", ""},
      {"peak_speed_mm_s", "mm/s", Better::kNeither, "peak speed", ""},
      {"mean_acceleration_mm_s2", "mm/s^2", Better::kLower, "mean acceleration",
       "Accelerate and brake gently; abrupt starts and stops show up as accelerations."},
      {"log_dimensionless_jerk", "1", Better::kHigher, "smoothness (log dimensionless jerk)",
       "Move in fluid strokes: slow, continuous motions practised at a steady rhythm raise smoothness."},
      {"jerk_rms_mm_s3", "mm/s^3", Better::kLower, "jerk",
       "Avoid jerky corrections: let each movement finish before starting the next."},
      {"sparc", "1", Better::kHigher, "smoothness (spectral arc length)",
       "Join movements into one continuous motion rather than many small stop-start pieces."},
      {"submovements", "1", Better::kLower, "number of sub-movements",
       "Reach each target in one movement instead of several small approaches."},
      {"idle_time_s", "s", Better::kLower, "idle time",
       "Know the next step before finishing the current one so the instruments rarely wait."},
      {"mean_curvature_radius_mm", "mm", Better::kHigher, "mean radius of curvature",
       "Favour broad, direct arcs over tight zig-zags when moving between targets."},
      {"bbox_area_mm2", "mm^2", Better::kLower, "area covered (bounding box)",
       "Keep the instruments within the working field; wide excursions waste motion and risk tissue."},
      {"hull_area_mm2", "mm^2", Better::kLower, "area covered (convex hull)",
       "Work in a compact field near the target rather than sweeping across the box."},
      {"bbox_volume_mm3", "mm^3", Better::kLower, "volume covered",
       "Control depth and lateral excursions so that the tip stays in a small working volume."},
      {"hf_energy_share", "1", Better::kLower, "tremor (high-frequency energy share)",
       "Steady the hands: rest the forearms, relax the grip and brace the instrument at the trocar."},
      {"mean_distance_to_centre_mm", "mm", Better::kLower, "mean distance to the centre of motion",
       "Stay close to the task's centre; return to a home position near the target between steps."},
      {"mean_inter_tip_distance_mm", "mm", Better::kNeither, "mean distance between the tips", ""},
      {"speed_correlation", "1", Better::kNeither, "speed correlation between hands", ""},
      {"dominant_hand_share", "1", Better::kLower, "dominant-hand share of travel",
       "Give the non-dominant hand a working role: exposing, holding and passing rather than waiting."},
      {"attention_meditation_similarity", "eSense", Better::kNeither, "attention/meditation similarity", ""},
  };
  return kCatalog;
}

const MetricInfo* FindMetric(const std::string& name) {
  for (const auto& m : MetricCatalog())
    if (m.name == name) return &m;
  return nullptr;
}

}  // namespace st::analytics
