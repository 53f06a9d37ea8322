// The translation potential of the forceps CRF (the paper's Psi_Conn): how well a joint hypothesis C and a
// tip hypothesis T are connected by a jaw in the thresholded gradient image.
//
// The jaw's centre line is a quadratic Bezier curve B(t) = (1-t)^2 C + 2 t (1-t) P + t^2 T whose control
// point P = (C + T)/2 + dp n is displaced by dp along the normal n of C->T (dp in {-b, 0, +b} |CT|, for
// curved jaws). A rendered or real laparoscopic jaw is several pixels wide, so its edges run on both sides of
// the centre line: the curve is offset by +-h along its normal, h a half-width in {h0, h1, h2} |CT|, and
// each offset curve is sampled once per pixel. Samples on edge pixels form runs s_j; one side scores
//   Conn = (1/k^2) sum_j |s_j|^2                       (the paper's eq. 4, k = samples on the curve)
// which favours long runs over scattered noise; the pair scores the mean of its two sides, maximised over
// dp and h (eq. 5), floored at epsilon. The part of the curve next to the joint, where the two jaws and
// the shaft's end merge, is skipped.
// Thread-safety: an EdgeMap is immutable after construction; Connectivity() is const.
#pragma once
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace st::vision {

struct ConnectivityOptions {
  // Gradient magnitude (central differences on grey, levels per px) above which a pixel is an edge: the
  // steel jaw against tissue gives 20-60, the tissue texture mostly under 10.
  double edge_threshold = 10.0;
  // Control point displacements, fraction of |CT|: 0 for straight jaws, +-0.08 for gently curved ones.
  std::vector<double> control_offsets = {-0.08, 0.0, 0.08};
  // Half-widths of the jaw searched, fraction of |CT|: a 12 mm jaw of 1.1 mm radius seen side-on is 0.094,
  // foreshortened jaws look relatively wider.
  std::vector<double> half_widths = {0.07, 0.1, 0.14, 0.2};
  // Curve parameter range scored: from where the jaws separate from the joint to just short of the tip.
  double t_begin = 0.25, t_end = 0.95;
  // Score of an unconnected pair (the paper's epsilon).
  double epsilon = 1e-3;
  std::string Check() const;
};

class EdgeMap {
 public:
  // grey: CV_8U; region: the part of the image that will be queried (px). Throws std::invalid_argument on
  // an empty image or bad options.
  EdgeMap(const cv::Mat& grey, const cv::Rect& region, const ConnectivityOptions& options);
  double Connectivity(const Eigen::Vector2d& joint_px, const Eigen::Vector2d& tip_px) const;
  bool edge(int x, int y) const {
    x -= region_.x, y -= region_.y;
    return x >= 0 && y >= 0 && x < edges_.cols && y < edges_.rows && edges_.at<uchar>(y, x) != 0;
  }

 private:
  double Side(const Eigen::Vector2d& c, const Eigen::Vector2d& p, const Eigen::Vector2d& t, double offset_px) const;
  ConnectivityOptions options_;
  cv::Rect region_;
  cv::Mat edges_;  // CV_8U, the thresholded gradient dilated by one pixel (curves are sampled at 1 px)
};

}  // namespace st::vision
