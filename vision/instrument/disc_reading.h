// Pieces shared by the disc marker's two reads (disc_detector.h): the whole-frame search, which finds
// the disc by its colour, and the tracking read, which looks for the rim where the last reading puts it.
// Both balance the frame by the same white, take rim edges by the same profile test, and turn a fitted
// pose into a reading the same way, so a disc reads alike whichever path found it.
//
// Thread-safety: free functions on values; a BalancedImage and a PaletteVoter are immutable views.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/camera/camera_model.h"
#include "vision/instrument/disc_detector.h"
#include "vision/instrument/disc_pose.h"
#include "vision/poster/palette.h"

namespace st::vision::disc {

// The median of each channel over the brightest quarter of a 4 px grid: on a ceiling camera, the white
// paper of the poster and the ceiling.
cv::Vec3d EstimateWhite(const cv::Mat& bgr);

// A BGR frame divided by the white (von Kries): its balanced value max(B/Wb, G/Wg, R/Wr), bilinear
// between pixels, and the marker test of one pixel. Holds a reference to the frame.
class BalancedImage {
 public:
  BalancedImage(const cv::Mat& bgr, const cv::Vec3d& white, const DiscDetectorOptions& options);
  float value(int u, int v) const {
    const cv::Vec3b& p = bgr_.at<cv::Vec3b>(v, u);
    return std::max({p[0] * gain_[0], p[1] * gain_[1], p[2] * gain_[2]});
  }
  // Bilinear between the four pixels' values; x, y clamped into the frame.
  float Value(double x, double y) const;
  // A marker pixel: bright (above min_value of white) and of balanced chroma above min_chroma.
  bool Marker(const cv::Vec3b& p) const {
    const float b = p[0] * gain_[0], g = p[1] * gain_[1], r = p[2] * gain_[2];
    const float mx = std::max({b, g, r}), mn = std::min({b, g, r});
    return mx > min_value_ && mx - mn > min_chroma_ * mx;
  }
  bool Inside(double x, double y) const { return x >= 0 && y >= 0 && x <= bgr_.cols - 1 && y <= bgr_.rows - 1; }
  const cv::Mat& bgr() const { return bgr_; }
  const cv::Vec3d& white() const { return white_; }

 private:
  const cv::Mat& bgr_;
  cv::Vec3d white_;
  std::array<float, 3> gain_;
  float min_value_, min_chroma_;
};

// The palette colour a pixel votes for: the nearest balanced chromaticity within max_palette_distance,
// or -1.
class PaletteVoter {
 public:
  PaletteVoter(const cv::Vec3d& white, double max_palette_distance);
  int Vote(const cv::Vec3b& p) const;

 private:
  cv::Vec3d white_;
  double max_d2_;
  std::array<std::array<double, 3>, kPaletteSize> chroma_;
};

// The undistorted normalised coordinates at a sub-pixel point, bilinear in a CV_32FC2 map of every pixel's.
Eigen::Vector2d RayAt(const cv::Mat& rays, double x, double y);

// The colours voted for: the top one, and the second when it holds a real share (a split disc).
struct CodeVotes {
  std::array<int, kPaletteSize> count{};
  int Total() const;
  // false when no colour has votes or the top two hold less than min_vote_share of `area`.
  bool Decide(int area, const DiscDetectorOptions& o, int* c0, int* c1, bool* two, int* voted) const;
};

// The half-level crossing of the face-to-rim fall along p + t dir (t in px), searched from inside_px
// before p to max_rim_search_px after it; the fall must come within 2 inside_px + 3 px of the start and
// be followed by a rim darker than rim_dark_ratio of the face.
std::optional<Eigen::Vector2d> RimEdge(const BalancedImage& image, const Eigen::Vector2d& p, const Eigen::Vector2d& dir,
                                       double inside_px, const DiscDetectorOptions& o);

// The first and second axes of the disc plane for roll angles: the trocar's x axis projected on the
// plane, and u x e0 (camera frame).
void DiscPlaneBasis(const Eigen::Isometry3d& camera_from_trocar, const Eigen::Vector3d& u_cam, Eigen::Vector3d* e0,
                    Eigen::Vector3d* e1);

// A reading's geometry from a fitted pose: axis, tilt, disc centre, insertion, tip, centre pixel and the
// angular share of the rim with inlier edges. nullopt when the tip is above min_insertion_mm or the
// coverage below min_rim_coverage. Code and roll are left to the caller; confidence is not set.
std::optional<DiscObservation> GeometryFromFit(const DiscPoseFit& fit, const std::vector<Eigen::Vector2d>& edges_px,
                                               const CatalogInstrument& instrument, const Eigen::Isometry3d& camera_from_trocar,
                                               const PinholeCamera& camera, const DiscDetectorOptions& o);

// Rim coverage (scaled so 0.7 counts fully) times colour purity times the fit's sharpness.
double ReadingConfidence(double rim_coverage, double purity, double rms_px, const DiscDetectorOptions& o);

}  // namespace st::vision::disc
