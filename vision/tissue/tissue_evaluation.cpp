#include "vision/tissue/tissue_evaluation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "vision/timing/thread_cpu_clock.h"

namespace st::vision {
namespace {

double MedianOf(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

std::string TissueEvaluationOptions::Check() const {
  if (auto e = scene.Check(); !e.empty()) return "scene: " + e;
  if (calibration_frames < 1 || calibration_frames > 50) return "calibration_frames must be in [1, 50]";
  if (!(calibration_span_mm >= 0 && calibration_span_mm < scene.tissue_depth_mm)) return "calibration_span_mm must be in [0, tissue depth)";
  if (contact_points < 1 || contact_points > 500) return "contact_points must be in [1, 500]";
  if (!(press_mm > 0 && press_mm < 20)) return "press_mm must be in (0, 20)";
  for (const std::string& e : {rectification.Check(), disparity.Check(), sphere.Check(), indentation.Check(), segmentation.Check()})
    if (!e.empty()) return e;
  return "";
}

TissueEvaluation EvaluateTissueDepth(const TissueEvaluationOptions& o, const TissueContactView& on_contact) {
  if (auto e = o.Check(); !e.empty()) throw std::invalid_argument("tissue evaluation: " + e);
  const TissueScenes scenes(o.scene);
  const PinholeCamera& camera = scenes.camera();
  TissueEvaluation out;
  // 1. Rows.
  const StereoFrame bare = scenes.Calibration(0.0, 0);
  out.rectification = CheckRectification(bare.left.image, bare.right.image, o.rectification);
  const double dy = out.rectification.measured ? out.rectification.vertical_offset_px : 0.0;
  // 2. Offset, from the central part of each calibration frame.
  StereoDisparityOptions raw_options = o.disparity;
  raw_options.offset_px = 0;
  const StereoDisparity raw(raw_options);
  std::vector<DisparityCalibrationPoint> points;
  const cv::Rect centre(camera.width / 4, camera.height / 4, camera.width / 2, camera.height / 2);
  for (int k = 0; k < o.calibration_frames; ++k) {
    const double advance = o.calibration_frames == 1 ? 0.0 : -0.5 * o.calibration_span_mm + o.calibration_span_mm * k / (o.calibration_frames - 1);
    const StereoFrame c = scenes.Calibration(advance, k + 1);
    const cv::Mat disparity = raw.Compute(c.left.image, ShiftRows(c.right.image, dy), centre);
    const auto p = SampleCalibrationPoints(disparity, c.left.depth_mm, centre, 3, 31);
    points.insert(points.end(), p.begin(), p.end());
  }
  out.offset = FitDisparityOffset(points, camera.fx, o.scene.baseline_mm);
  StereoDisparityOptions fitted = o.disparity;
  fitted.offset_px = out.offset.offset_px;
  const StereoDisparity disparity(fitted);
  const PriorSegmenter segmenter(camera, o.segmentation);
  // 3. Contacts.
  std::vector<double> pooled;
  for (int i = 0; i < o.contact_points; ++i) {
    const TissueFrame hover = scenes.Contact(i, 0.0), again = scenes.Contact(i, 0.0, 1), pressed = scenes.Contact(i, o.press_mm);
    TissueContactResult result;
    auto depth = [&](const TissueFrame& f, bool timed) {
      const double t0 = ThreadCpuMs();
      const cv::Mat right = ShiftRows(f.pair.right.image, dy);
      const cv::Mat instrument = segmenter.Segment(f.pair.left.image, f.instrument).mask;
      // The prior in the right camera: the rig's calibrated translation (the toe-in is the alignment's
      // to absorb).
      InstrumentPrior in_right = f.instrument;
      in_right.tip_in_camera.x() -= o.scene.baseline_mm;
      const cv::Mat right_instrument = segmenter.Segment(right, in_right).mask;
      auto map = TipSphereDepth(f.pair.left.image, right, instrument, right_instrument, camera, o.scene.baseline_mm, f.instrument.tip_in_camera,
                                disparity, o.sphere);
      if (timed) result.ms_per_frame = ThreadCpuMs() - t0;
      return map;
    };
    const auto m_hover = depth(hover, true), m_again = depth(again, false), m_pressed = depth(pressed, false);
    if (!m_hover || !m_again || !m_pressed) continue;
    std::vector<double> errors;
    for (int v = m_hover->region.y; v < m_hover->region.y + m_hover->region.height; ++v)
      for (int u = m_hover->region.x; u < m_hover->region.x + m_hover->region.width; ++u) {
        const float z = m_hover->depth_mm.at<float>(v, u);
        if (!std::isfinite(z) || hover.pair.left.mask.at<uchar>(v, u) != 0) continue;  // tissue pixels by the truth
        errors.push_back(std::abs(z - hover.pair.left.depth_mm.at<float>(v, u)));
      }
    if (errors.empty()) continue;
    result.pixels = static_cast<int>(errors.size());
    result.median_error_mm = MedianOf(errors);
    pooled.insert(pooled.end(), errors.begin(), errors.end());
    result.pressed = MeasureIndentation(*m_hover, *m_pressed, o.indentation);
    result.unpressed = MeasureIndentation(*m_hover, *m_again, o.indentation);
    out.contacts.push_back(result);
    if (on_contact) on_contact(i, hover, pressed, *m_hover, *m_pressed);
  }
  out.pooled_median_error_mm = MedianOf(pooled);
  return out;
}

}  // namespace st::vision
