// Shaft detection by line pairs, per image channel (Dockter, Sweet and Kowalewski, "A fast, low-cost,
// computer vision approach for tracking surgical tools", IROS 2014, Algorithm 1): grey, Gaussian blur,
// Sobel gradient magnitude, an edge threshold adapted to the edge-pixel count, the probabilistic Hough
// transform (Matas et al.), then pairs of segments chosen by the paper's constraints: nearly parallel,
// endpoints near each other, the longest pair, near the last location; the tip is the midpoint of the
// pair's two endpoints nearest the prior (the image centre at initialisation).
//
// The paper raises or lowers its threshold from frame to frame until the edge count falls in a band; the
// fixed point of that loop is the gradient quantile giving the target count, which is computed directly
// here (no state, the same threshold on the first frame).
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/endoscope/instrument_track.h"

namespace st::vision {

struct HoughShaftOptions {
  // Blur standard deviation as a fraction of the image width: 0.003 (2 px at 640) removes sensor noise
  // and compression blocks but keeps a 3 % shaft's borders apart.
  double blur_sigma_fraction = 0.003;
  // Share of the image's pixels that are edges after the adaptive threshold. 0.06: a shaft border pair
  // across the view is ~1 %; tissue texture and speculars take the rest.
  double edge_fraction = 0.06;
  // Segment length, fraction of the image diagonal: a shaft border crosses a good part of the view.
  double min_segment_fraction = 0.08;
  // Largest gap bridged within a segment, fraction of the diagonal (occlusion by smoke, a specular).
  double max_gap_fraction = 0.02;
  // Hough votes, fraction of the diagonal: a segment must be supported by this many edge pixels.
  double votes_fraction = 0.05;
  // Pair constraints: angle between the segments (degrees), separation across (fraction of the image
  // width: a shaft 5 mm wide from 30 to 250 mm away covers 2-25 % of a 70 degree view), and the share of
  // the shorter segment overlapping the longer along the shaft.
  double max_pair_angle_deg = 6.0;
  double min_separation_fraction = 0.015;
  double max_separation_fraction = 0.25;
  double min_overlap = 0.5;
  // Endpoint constraint: the two tip-side endpoints within this many separations of each other.
  double max_endpoint_gap = 1.5;
  // Prior constraint: a pair's tip farther than this fraction of the diagonal from the prior is skipped
  // while a prior is given.
  double max_prior_distance_fraction = 0.25;
  std::string Check() const;
};

struct ShaftPair {
  std::array<ImageLine, 2> borders;
  std::array<Eigen::Vector2d, 2> tip_end_px;     // the tip-side endpoint of each segment
  std::array<Eigen::Vector2d, 2> handle_end_px;  // the other endpoint
  Eigen::Vector2d tip_px = Eigen::Vector2d::Zero();
  double length_px = 0;     // summed segment lengths
  double separation_px = 0;
};

// The edge map of the paper's front end (CV_8U, 255 at edges) of a BGR or grey 8-bit image.
cv::Mat AdaptiveEdges(const cv::Mat& image, const HoughShaftOptions& options);

// The probabilistic Hough segments of the adaptive edge map, endpoints in pixels.
struct EdgeSegment {
  Eigen::Vector2d a, b;
};
std::vector<EdgeSegment> DetectEdgeSegments(const cv::Mat& image, const HoughShaftOptions& options);

// Pairs of segments in decreasing length (the paper keeps the longest). prior_px: the tip of the last
// frame, when tracking. image_size: of the image the segments come from.
std::vector<ShaftPair> PairSegments(const std::vector<EdgeSegment>& segments, cv::Size image_size,
                                    const HoughShaftOptions& options,
                                    const std::optional<Eigen::Vector2d>& prior_px = std::nullopt);

// DetectEdgeSegments then PairSegments. Throws std::invalid_argument for an empty image or bad options.
std::vector<ShaftPair> DetectShaftPairs(const cv::Mat& image, const HoughShaftOptions& options,
                                        const std::optional<Eigen::Vector2d>& prior_px = std::nullopt);

}  // namespace st::vision
