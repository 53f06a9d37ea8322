// Sub-pixel corners of a cross silhouette from its twelve straight outer edges.
//
// A cross prints as a dark 12-sided silhouette on white paper. Each outer edge is located to sub-pixel
// precision at several stations along it: on the normal through a station, the edge is where the
// brightness falls from the paper to the ink (centroid of the sampled fall about its strongest point).
// A line is fitted to each edge's stations by total least squares, and each corner is the intersection
// of its two edges. In the min(B, G, R) image the outline and the colour patches are both ink, so the
// outer boundary is a single step: the ~1.5 px outline does not make a thin line whose two blurred edges
// would push each other apart, as it does in a grey or max-channel image.
// Edges are 12-20 px long, over which lens distortion bends a line by well under 0.03 px: the fit is done
// in distorted pixels, and a caller that knows the bows removes what they leave at the corners
// (EdgeBowBias below).
// Thread-safety: free function on values.
#pragma once
#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <optional>

namespace st::vision {

struct CrossEdgeOptions {
  // Search half-length along each edge normal, pixels: how far the approximate corners may be off.
  double search_px = 3.0;
  // Stations per edge; more is steadier, linearly slower.
  int stations = 9;
  // Stations keep this fraction of the edge length clear of each corner, where the two edges' blur mixes.
  double corner_clearance = 0.2;
  // Smallest paper-to-outline contrast, grey levels, for a station to count.
  double min_contrast = 25.0;
  // An edge with fewer good stations, or a line fit RMS above max_fit_rms_px, fails the cross.
  int min_stations = 3;
  // Half-width of the window over which the brightness drop's centroid gives the edge, pixels: the
  // support of a standard blurred edge (lens blur 0.7 px, pixel and texture footprint ~1 px) with the
  // outline's inner edge (~2 px in) kept out by counting only falls in brightness.
  double centroid_half_width_px = 2.0;
  double max_fit_rms_px = 0.6;
};

// vertices: the 12 approximate corners in order around the silhouette; either orientation.
// grey: 8-bit single-channel image with the silhouette dark on bright paper (the min of B, G, R), or the
// 8-bit BGR image itself, whose min(B, G, R) is then taken at each sample.
// Returns the refined corners in the same order, or nothing when an edge cannot be found (occluded, off
// the image, not a cross).
std::optional<std::array<Eigen::Vector2d, 12>> RefineCrossCorners(const cv::Mat& grey,
                                                                  const std::array<Eigen::Vector2d, 12>& vertices,
                                                                  const CrossEdgeOptions& options = {});

// How each corner of a 12-sided silhouette moves when one of its two edges moves one pixel outwards (a
// dilated print, PlanarCorrespondence::dilation_px), first for the edge ending at it, then for the edge
// starting at it: the columns of [n1^T; n2^T]^-1 for the edges' outward normals. Both together move a
// right-angled corner sqrt(2) along its bisector, outwards at a convex corner and inwards at a concave
// one. Zero for a corner whose edges are nearly parallel. Corners in order, either orientation.
std::array<std::array<Eigen::Vector2d, 2>, 12> CornerDilation(const std::array<Eigen::Vector2d, 12>& corners);

// The lens bows each edge, and a straight line fitted to the stations sits off the chord between the
// corners: for a bow of sagitta s (px, towards the outward normal) the stations at fractions f lie at
// s 4 f (1 - f) off the chord, so the fitted line is 4 s mean(f (1 - f)) out, parallel to it (0.85 s for
// the default stations), and the corners RefineCrossCorners reports are those of a silhouette dilated
// edge by edge by that much. corners: the corners as the camera model projects them; sagitta_px[e]: edge
// e's bow (from corner e to corner e + 1). Returns what to subtract from each reported corner.
std::array<Eigen::Vector2d, 12> EdgeBowBias(const std::array<Eigen::Vector2d, 12>& corners, const std::array<double, 12>& sagitta_px,
                                            const CrossEdgeOptions& options = {});

}  // namespace st::vision
