// Depth of the instrument's tip by matching its head between the channels along the epipolar line: the
// 5 mm baseline of a stereo endoscope gives ~23 px of disparity at 100 mm, so one pixel is ~4 mm of depth
// and the two channels' tips, found one by one, are never that consistent. The instrument's own pixels
// near the tip (the jaws and the shaft's end, told from tissue by the chroma coverage of
// stereo_head_end.h) are the template; tissue around it sits at another depth and is left out.
//
// Search: the left tip ray p(rho) = ray / rho (inverse depth rho, ray with z = 1), projected into the right
// channel at q(rho); the template is moved rigidly by q(rho) - tip_left (exact for a rectified rig, and
// for a near-rectified calibrated one over a template of a few tens of pixels). Cost: the sum over the
// template pixels t of |I_left(t) - I_right(t + q(rho) - tip_left)|^2 over B, G, R, the right image
// bilinear. Coarse: rho in steps moving q by one pixel over the depth range, on every other template
// pixel; fine: the full template at the best step and its neighbours, a parabola through the three gives
// the sub-pixel minimum (in rho, linear in the image shift for a rectified rig).
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "vision/endoscope/stereo_depth.h"
#include "vision/endoscope/stereo_head_end.h"

namespace st::vision {

struct TipDisparityOptions {
  // Depth range searched, mm: from just beyond the lens to past the far side of an insufflated abdomen.
  double min_depth_mm = 15.0;
  double max_depth_mm = 400.0;
  // Template: from this many shaft widths behind the shaft's end to one jaw radius beyond the head's end,
  // across +-band_widths shaft widths; pixels with at least min_coverage instrument coverage.
  double behind_widths = 1.0;
  double band_widths = 1.0;
  double min_coverage = 0.5;
  // Template pixels at most: beyond it they are taken on a regular sub-grid (cost, not precision, grows).
  int max_template_px = 4000;
  int min_template_px = 40;
  std::string Check() const;
};

struct TipDepth {
  double depth_mm = 0;        // z of the tip in the left camera frame
  Eigen::Vector3d tip_in_left_mm = Eigen::Vector3d::Zero();
  Eigen::Vector2d right_tip_px = Eigen::Vector2d::Zero();
  double rms_level = 0;       // RMS colour difference at the match, BGR levels
  int template_px = 0;
};

// left_tip_px: the tip found in the left channel (on its axis); shaft: the left track (borders, axis);
// head: FindHeadEnd's answer for it. nullopt when the template is too small or the best match lies on the
// edge of the depth range.
std::optional<TipDepth> MatchTipDepth(const StereoCamera& stereo, const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                                      const InstrumentTrack& shaft, const HeadEnd& head,
                                      const TipDisparityOptions& options);

}  // namespace st::vision
