// The poster of coloured crosses as a ceiling target: finds crosses in a trocar-camera image, names
// them from their arm colours, and returns their twelve silhouette corners as room correspondences.
//
// Full detection: every printed part of a cross is dark in at least one channel and the paper in none, so
// the image's per-pixel min(B, G, R) against its local mean gives the cross's solid silhouette whatever
// the light's colour. Outer contours of the dark mask that simplify to 12 vertices with the cross's
// 8-convex / 4-concave pattern, within the span expected from the ceiling distance, are candidates. The
// arm colours, balanced against the paper just outside the cross, are matched against every code of the
// map in every rotation; the best code, when clearly better than any other, gives the cross id and which
// arm is arm 0. Corners are then refined from the outer edges (cross_edges.h).
// Tracking mode: with a predicted pose, each cross's corners are projected and refined in place; the
// identity comes from the prediction, so no colour is read and no contour is traced, and the bias of
// fitting straight lines to lens-bowed edges is taken off (EdgeBowBias, from the predicted bows).
// Correspondences carry each corner's dilation terms (CornerDilation), one dilation class per arm colour:
// how far the outline's blur shifts an edge depends on the colour inside it.
// Codes that the map uses more than once are named only in tracking mode.
//
// Thread-safety: a CrossTarget is immutable after construction; Detect is const and may be called from
// several ingest workers at once.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "vision/poster/poster_map.h"
#include "vision/trocar/ceiling_target.h"
#include "vision/trocar/cross_edges.h"

namespace st::vision {

struct CrossTargetOptions {
  // Ceiling distance range the camera may be at, mm; gates the size of candidate crosses.
  double min_distance_mm = 700.0;
  double max_distance_mm = 2600.0;
  // Dark-mask threshold: a pixel is ink when min(B, G, R) is below this fraction of the local mean. The
  // outline and every palette colour print at <= 20 % of the paper in their darkest channel, so 0.55
  // sits in the middle with room for blur and a warm or cool light.
  double dark_ratio = 0.55;
  // Local-mean window, as a fraction of the image width: a few cross spans, so that vignetting and uneven
  // light cancel but a cross does not darken its own reference.
  double local_window_fraction = 0.12;
  // Mean per-arm palette distance above which a code is not accepted, and the margin by which the best
  // code (in its best rotation) must beat the next. The closest palette pair is 0.26 apart.
  double max_colour_distance = 0.11;
  double min_colour_margin = 0.08;
  // Tracking mode: crosses whose projected span is below this, pixels, are skipped (too small to refine).
  double min_span_px = 16.0;
  // At most this many crosses enter a frame's solve in tracking mode, spread over the view: beyond ~24
  // the pose gains little and the solve costs linearly.
  int max_tracked_crosses = 24;
  CrossEdgeOptions edges;
  std::string Check() const;
};

// A cross found in an image, for diagnostics and tests.
struct DetectedCross {
  int cross_id = -1;
  std::array<Eigen::Vector2d, 12> corners_px;  // silhouette corners in the map's feature order below
  double colour_distance = 0;                 // mean palette distance of the accepted code (full detection)
};

class CrossTarget : public CeilingTarget {
 public:
  // Throws std::invalid_argument when the map or options are invalid.
  CrossTarget(PosterMap map, CrossTargetOptions options = {});

  const PosterMap& map() const { return map_; }
  std::vector<PlanarCorrespondence> Detect(const cv::Mat& image, const PinholeCamera& camera,
                                           const Eigen::Isometry3d* predicted_room_from_camera) const override;
  int min_points() const override { return 12; }

  // Full detection only, with per-cross detail.
  std::vector<DetectedCross> DetectCrosses(const cv::Mat& image, const PinholeCamera& camera) const;
  // Tracking mode only.
  std::vector<DetectedCross> TrackCrosses(const cv::Mat& image, const PinholeCamera& camera,
                                          const Eigen::Isometry3d& predicted_room_from_camera) const;

  // The silhouette corners of a cross in room mm, in the order used everywhere here: around the
  // silhouette counter-clockwise on the printed face, arm k contributing end_cw, end_ccw, corner k.
  const std::array<Eigen::Vector3d, 12>& silhouette(int cross_id) const { return silhouettes_[cross_id]; }

 private:
  std::vector<PlanarCorrespondence> ToCorrespondences(const std::vector<DetectedCross>& crosses) const;

  PosterMap map_;
  CrossTargetOptions options_;
  std::vector<std::array<Eigen::Vector3d, 12>> silhouettes_;
  // Necklace (smallest rotation of the arm colours) -> ids of the crosses printed with it.
  std::map<std::array<int, 4>, std::vector<int>> crosses_by_code_;
};

}  // namespace st::vision
