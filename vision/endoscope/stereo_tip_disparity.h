// Depth of the instrument's tip by matching its head between the channels along the epipolar line: the
// 5 mm baseline of a stereo endoscope gives ~23 px of disparity at 100 mm, so one pixel is ~4 mm of depth
// and the two channels' tips, found one by one, are never that consistent. The instrument's own pixels
// near the tip (the jaws and the shaft's end, told from tissue by the chroma coverage of
// stereo_head_end.h) are the template; tissue around it sits at another depth and is left out.
//
// Search: the left tip ray p(rho) = ray / rho (inverse depth rho, ray with z = 1), projected into the right
// channel at q(rho); the template is moved by q(rho) - tip_left along the epipolar direction e (exact for
// a rectified rig, and for a near-rectified calibrated one over a template of a few tens of pixels), each
// pixel further by v (s - s_c) e, s its station along the axis over the template's length and s_c their
// mean: the shaft behind the tip is nearer or farther than the tip, and a rigid template measures the
// disparity of its mean station (1.5-3.6 px too much for the tip at 50-80 mm on rendered scenes).
// Cost: the sum over the template pixels of the squared B, G, R differences, the right image bilinear.
// Coarse: rho in steps moving q by one pixel over the depth range, on every fourth template pixel. Fine:
// v on a half-pixel grid, then the shift u at s_c and v by coordinate descent with a parabola through
// three costs and halving steps. The tip's shift is u - v s_c.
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
  // Template: from behind_widths shaft widths behind the shaft's end to beyond_widths past the head's
  // silhouette end (its blurred edge, not the tissue or highlights beyond, which sit at another depth),
  // across +-band_widths shaft widths; pixels with at least min_coverage instrument coverage.
  double behind_widths = 1.0;
  double beyond_widths = 0.1;
  double band_widths = 1.0;
  double min_coverage = 0.5;
  // Template pixels at most: beyond it they are taken on a regular sub-grid (cost, not precision, grows).
  int max_template_px = 1500;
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
