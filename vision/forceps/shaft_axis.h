// The instrument shaft's 3D axis from its image silhouette: the tilt towards or away from the camera from
// perspective. A cylinder of known radius r seen by a pinhole camera has two silhouette lines; each, with
// the camera centre O, spans a plane through O tangent to the cylinder. With n1, n2 their unit normals,
// oriented towards the shaft's interior (n . ray > 0 for a ray through the shaft):
//   a  ~ n1 x n2                          both planes hold lines parallel to the axis
//   X0 = r (n1 + n2) / (1 + n1 . n2)        the axis point nearest O: n1 . X0 = n2 . X0 = r, X0 in span(n1, n2)
// so the whole axis line (4 degrees of freedom) follows from the two lines and r. In image terms: one
// width gives the depth (w = F 2r / z), the convergence of the edges towards the axis' vanishing point
// (the widths along the shaft) gives the elevation and its sign, which a single width cannot.
// Each plane is the least-squares plane through O of the unit rays of the edge points found on profiles
// across the shaft at stations 1.2 to 4 jaw lengths behind the joint (as far as the shaft is in the
// image), after the outliers of an image line fit per side (tissue texture, the border of a vessel).
// The edge of a profile is its strongest step of R - G on a colour image (steel or black is grey, tissue
// red or yellow, the shaft's specular stripe grey too), of the grey level on a grey one.
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/camera/camera_model.h"
#include "vision/forceps/forceps_priors.h"

namespace st::vision {

struct ShaftAxisOptions {
  double shaft_radius_mm = 2.5;    // from the instrument catalogue
  // Half-length of the profile across the shaft scanned for its edges, px: a 5 mm shaft at 40 mm is 57 px.
  double max_half_width_px = 45.0;
  // Stations behind the joint, in longest-jaw image lengths (at least min_jaw_px): behind the joint the
  // shaft's silhouette is straight (its rounded end lies in front of the joint), and the span gives the
  // edges' convergence. From 0.6 rather than 1.2 jaw lengths, and 0.15 apart rather than 0.25: a shaft
  // leaving the image a jaw length or two behind the joint still gets its stations (rendered sequences of
  // `eval forceps` seeds 1-8, every 3rd frame with the true parts: axis measured in 1364 rather than 1173 of
  // 1389 frames, direction error median 0.22 rather than 0.30 deg, p90 1.3 rather than 1.8 deg).
  double first_station_jaws = 0.6, last_station_jaws = 4.0, station_step_jaws = 0.15;
  // The clevis' length in jaw lengths (instrument_geometry.h; 0 without one): the shaft's silhouette starts
  // that much further behind the joint, so every station moves back by it (a clevis is narrower than the
  // shaft and tapers, and its edges would bend the lines).
  double clevis_jaws = 0.0;
  double min_jaw_px = 20.0;
  // Smallest step of the profile channel, 8-bit levels, for an edge.
  double min_step = 4.0;
  // Edge points farther than this from their side's image line fit, px, are outliers.
  double max_edge_residual_px = 1.5;
  // At least this many inlier stations per side, spanning min_span_px along the shaft, for an axis.
  int min_stations = 4;
  double min_span_px = 40.0;
  std::string Check() const;
};

// value(x, y), a pixel's value, interpolated bilinearly at p; nullopt where p's 2x2 pixels leave the image.
template <class PixelValue>
std::optional<double> BilinearSample(const cv::Mat& image, const Eigen::Vector2d& p, PixelValue value) {
  const int x = static_cast<int>(std::floor(p.x())), y = static_cast<int>(std::floor(p.y()));
  if (x < 0 || y < 0 || x + 1 >= image.cols || y + 1 >= image.rows) return std::nullopt;
  const double fx = p.x() - x, fy = p.y() - y;
  return (1 - fy) * ((1 - fx) * value(x, y) + fx * value(x + 1, y)) + fy * ((1 - fx) * value(x, y + 1) + fx * value(x + 1, y + 1));
}

// The profile channel at p, bilinear: R - G of an 8-bit BGR image, the grey level of a grey one; nullopt
// outside the image.
std::optional<double> ProfileSample(const cv::Mat& image, const Eigen::Vector2d& p);

// A shaft edge's image line, by total least squares: the points' mean and their principal direction (unit).
struct EdgeLine {
  Eigen::Vector2d point = Eigen::Vector2d::Zero(), direction = Eigen::Vector2d::UnitX();
};
EdgeLine FitEdgeLine(const std::vector<Eigen::Vector2d>& points);

struct ShaftEdges {
  std::vector<Eigen::Vector2d> side_px[2];  // inlier edge points, px: [0] left of joint -> shaft, [1] right
  double width_px = 0.0;                    // at the first inlier station
  Eigen::Vector2d width_at_px = Eigen::Vector2d::Zero();
};

// The two edges of one profile across the shaft centred at q (n: unit normal of the shaft's image direction
// u): the offsets along n, px, sub-pixel, of the strongest step on each side at least 2 px from q; nullopt
// when a side has no step of min_step. Three samples along u per offset smooth the texture beside the shaft.
// A profile that leaves the image is cut at its border; an edge on a cut side must lie 3 px inside the cut
// and be at least half as strong as the other side's. A shaft running along the image's border so keeps
// its stations where its far edge is in view (a whole profile of half_px = 45 lost them all 45 px from the
// border, and with them the axis).
std::optional<Eigen::Vector2d> ShaftProfileEdges(const cv::Mat& image, const Eigen::Vector2d& q, const Eigen::Vector2d& u, const Eigen::Vector2d& n,
                                                 int half_px, double min_step);

// The edge points of the shaft behind parts.joint along parts.joint -> parts.shaft. nullopt when too few
// stations have both edges. Throws std::invalid_argument for an image that is not 8-bit BGR or grey.
std::optional<ShaftEdges> FindShaftEdges(const cv::Mat& image, const PartPoints& parts, const ShaftAxisOptions& options = {});

struct ShaftAxis {
  Eigen::Vector3d point_in_camera = Eigen::Vector3d::Zero();  // X0, mm
  Eigen::Vector3d axis_in_camera = Eigen::Vector3d::UnitZ();  // unit, projecting from the joint towards the shaft
  Eigen::Vector3d normal_in_camera[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // n1, n2 (left, right)
  ShaftEdges edges;
};

// The axis from the edges (the closed form above). nullopt when the edges are too few or the planes too
// near parallel for a finite distance. Throws std::invalid_argument when the options fail Check().
std::optional<ShaftAxis> MeasureShaftAxis(const cv::Mat& image, const PinholeCamera& camera, const PartPoints& parts,
                                          const ShaftAxisOptions& options = {});

// The axis point nearest the viewing ray `ray` (camera frame, through O): where the axis passes the pixel
// of the ray, e.g. the joint on the axis from the joint's image point.
Eigen::Vector3d AxisPointNearestRay(const ShaftAxis& axis, const Eigen::Vector3d& ray);

// The normal of the plane through O tangent to the cylinder of radius r about the line (J, a) on the side
// of `side` (the plane whose normal is nearest `side`); nullopt when O lies inside the cylinder.
std::optional<Eigen::Vector3d> TangentPlaneNormal(const Eigen::Vector3d& J, const Eigen::Vector3d& a, double r, const Eigen::Vector3d& side);

}  // namespace st::vision
