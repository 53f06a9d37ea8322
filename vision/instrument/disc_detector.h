// Finds the instrument's disc marker close to the trocar camera's lens and reads it: which code (one or
// two palette colours), how deep the instrument is inserted, its tilt and roll in the trocar, and its tip.
//
// Pipeline, per frame:
//  1. Illuminant: the median BGR of the brightest quarter of a pixel grid, which on a ceiling camera is
//     the white paper of the poster and ceiling; dividing by it (von Kries) cancels gain and colour
//     temperature, so marker pixels are those with a balanced chroma (max - min) / max above min_chroma.
//  2. Candidates: connected components of marker pixels (found on a 2x subsampled mask, then traced at
//     full resolution inside their box), largest first, kept only when their box (widened by half) holds
//     a pixel whose ray can carry a disc centre: a point at depth min_depth_mm..max_depth_mm whose direction
//     from the pivot lies within the pose's tilt bound of the trocar axis. Poster crosses and ceiling
//     colour elsewhere in the view are so never fitted. Each pixel votes for its nearest
//     palette chromaticity; the code is the top colour, plus the second when it holds a real share (a
//     split disc), so glare (unsaturated, not voting) and the shaft (dark) do not change the code.
//  3. Rim: along the ray from the component's centre through each outer contour point, the value profile
//     must fall to the black rim; its half-level crossing is a sub-pixel point of the rim's inner edge
//     (radius R - 1.5 mm). Edges against a hand or the ceiling fail this test and are dropped.
//  4. Pose: FitDiscPose (disc_pose.h) with the axis through the pivot; insertion = L - s, tip = -insertion u.
//  5. Roll: the colour pixels back-projected on the fitted disc plane; the mean of half 0 minus the mean of
//     half 1 points into half 0 (instrument_geometry.h's roll convention).
// A fit whose insertion puts the tip above the cannula is rejected.
// Confidence: the angular share of the rim carrying inlier edges times the colour purity. No candidate
// passing every test is the state "no instrument in the port", not an error.
//
// Thread-safety: a DiscDetector is immutable after construction; Detect() is const and may run on
// several threads at once.
#pragma once
#include <Eigen/Geometry>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "vision/camera/camera_model.h"
#include "vision/instrument/disc_pose.h"
#include "vision/rig/instrument_catalog.h"

namespace st::vision {

struct DiscDetectorOptions {
  double min_chroma = 0.5;         // balanced (max-min)/max of a marker pixel: paper < 0.1, skin ~0.4, palette > 0.75
  double min_value = 0.15;         // balanced max channel relative to white: excludes the black rim
  int min_area_px = 250;           // a 15 mm disc at 200 mm covers ~3000 px; poster crosses may be smaller
  int max_candidates = 4;          // components tried, largest first
  double max_palette_distance = 0.13;  // chromaticity distance for a pixel's vote: half the closest pair (0.26)
  double min_vote_share = 0.3;         // of the component's pixels voting for the top two colours (glare desaturates some)
  double min_second_colour_share = 0.12;  // of the votes, for a two-colour code (half a disc is ~0.5)
  double rim_dark_ratio = 0.45;     // the rim's value over the face's, at most (black 20 vs palette >= 170)
  double max_rim_search_px = 30.0;  // how far out of the contour the rim may start
  double min_rim_coverage = 0.45;   // share of 36 angular bins with inlier edges
  double max_rms_px = 0.9;          // of the rim fit
  double rim_width_mm = 1.5;        // DESIGN.md "Markers"
  double min_depth_mm = 20.0;       // camera-frame depth range of a disc centre: the lens's near limit
  double max_depth_mm = 400.0;      // and twice the farthest disc the product reads (200 mm)
  double confident_stop = 0.6;      // a candidate read with this confidence ends the search (largest first)
  double min_insertion_mm = -120.0; // a tip above the pivot is still inside the cannula (about 100 mm long);
                                    // a fit further out is not an instrument in this port
  // The tracking read (Refine): the rim is looked for along track_rays radial lines of the rim where the
  // last reading puts it, from a window inside it of track_window_px plus track_window_share of the rim's
  // image radius: at 30 Hz a disc inserted at 200 mm/s at 60 mm from the lens grows by a tenth of its radius.
  int track_rays = 128;
  double track_window_px = 6.0;
  double track_window_share = 0.2;
  DiscPoseOptions pose;
  std::string Check() const;
};

struct DiscObservation {
  bool present = false;      // false: no instrument in the port (or none readable)
  int colour0 = -1, colour1 = -1;  // palette indices, colour0 <= colour1
  std::optional<CatalogInstrument> instrument;
  double insertion_mm = 0;
  double tilt_x_rad = 0, tilt_y_rad = 0;
  double tilt_deg = 0;                // angle between the axis and the trocar z axis
  std::optional<double> roll_rad;     // two-colour discs only
  Eigen::Vector3d axis_u_in_trocar = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d disc_centre_in_trocar = Eigen::Vector3d::Zero();
  Eigen::Vector3d tip_in_trocar = Eigen::Vector3d::Zero();
  Eigen::Vector2d disc_centre_px = Eigen::Vector2d::Zero();
  double rim_coverage = 0;   // 0..1
  double rms_px = 0;
  double confidence = 0;     // 0..1
};

class DiscDetector {
 public:
  // Throws std::invalid_argument for an invalid camera, an empty catalog or bad options.
  DiscDetector(PinholeCamera camera, Eigen::Isometry3d trocar_from_camera, InstrumentCatalog catalog,
               DiscDetectorOptions options = {});
  // An 8-bit BGR frame of the camera's size (else std::invalid_argument). search_px: where to look for
  // the disc (pixels; empty: the whole frame); the white estimate always reads the whole frame.
  DiscObservation Detect(const cv::Mat& bgr, const cv::Rect& search_px = {}) const;
  // The tracking read: the disc as `last` (a reading of the previous frame) predicts it, its rim looked for
  // near the predicted rim and its pose fitted from the last one, its colours read on the fitted disc.
  // Not present when the rim is not found there, the fit fails a test of Detect, or the code differs
  // from last's (a new instrument is for Detect to find). Skips Detect's colour segmentation, so it costs a
  // fraction of it; the same frame contract as Detect.
  DiscObservation Refine(const cv::Mat& bgr, const DiscObservation& last) const;
  // A square around a reading's disc: its image radius times scale plus margin_px either side of its
  // centre, clipped to the image; empty for an absent reading.
  cv::Rect SearchAround(const DiscObservation& obs, double scale, double margin_px) const;

  const InstrumentCatalog& catalog() const { return catalog_; }
  const DiscDetectorOptions& options() const { return options_; }

 private:
  PinholeCamera camera_;
  Eigen::Isometry3d trocar_from_camera_;
  InstrumentCatalog catalog_;
  DiscDetectorOptions options_;
  cv::Mat rays_;  // CV_32FC2: the undistorted normalised coordinates of every pixel
  // CV_32S integral image, at the candidate mask's 2x subsampled size, of the pixels whose ray can carry
  // a disc centre (see step 2 above).
  cv::Mat centre_feasible_sum_;
  double max_cone_rad_ = 0;  // the largest angle between the trocar axis and an axis within the tilt bounds
};

// The tip in the room: room_from_camera (the trocar pose) after camera_from_trocar (the rig).
Eigen::Vector3d TipInRoom(const Eigen::Isometry3d& room_from_camera, const Eigen::Isometry3d& trocar_from_camera,
                          const Eigen::Vector3d& tip_in_trocar);

}  // namespace st::vision
