// What an endoscope tracker reports per frame, and the one interface both trackers (the monocular Frangi
// tracker and the stereo Hough tip tracker) implement, so that commands and evaluations treat them alike.
//
// Image frame: pixels of the (left) input image, x right, y down, origin at the top-left pixel's centre.
// Camera frame: OpenCV's, millimetres. An axis direction points from the tip towards the handle, so that
// it leaves the image through the border where the instrument enters.
//
// Thread-safety: InstrumentTrack and TrackedFrame are values. An EndoscopeTracker keeps the previous
// frame's tracks, so one tracker object serves one video stream from one thread at a time.
#pragma once
#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

namespace st::vision {

// An image line through point_px with unit direction dir (both in pixels of the input image).
struct ImageLine {
  Eigen::Vector2d point_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d dir = Eigen::Vector2d::UnitX();
  // Signed distance of p from the line, positive on the left of dir (x right, y down).
  double signed_distance(const Eigen::Vector2d& p) const {
    return dir.x() * (p.y() - point_px.y()) - dir.y() * (p.x() - point_px.x());
  }
};

struct InstrumentTrack {
  int track_id = -1;                            // stable across frames while the instrument is tracked
  Eigen::Vector2d tip_px = Eigen::Vector2d::Zero();  // distal tip (where the jaws close), pixels
  // The head's centre, between the end of the full-width tube (the clevis) and the distal tip: what
  // annotations of an instrument's "head" mark (../shared/data/lap-tool-tracking). When a tracker does not
  // tell the head from the tip, it is the tip.
  std::optional<Eigen::Vector2d> head_px;
  ImageLine axis;                               // shaft axis, dir from tip towards the handle
  std::array<ImageLine, 2> borders;             // the two shaft borders (silhouette lines)
  double confidence = 0.0;                      // 0..1
  // 3D, in the camera frame (mm), when a camera model (and shaft radius or stereo) allows.
  std::optional<Eigen::Vector3d> tip_in_camera_mm;
  std::optional<Eigen::Vector3d> axis_point_in_camera_mm;  // a point on the 3D axis
  std::optional<Eigen::Vector3d> axis_dir_in_camera;       // unit, from tip towards the handle
  // Stereo only: the tip in the right image, pixels.
  std::optional<Eigen::Vector2d> right_tip_px;
};

struct TrackedFrame {
  std::vector<InstrumentTrack> instruments;
};

class EndoscopeTracker {
 public:
  virtual ~EndoscopeTracker() = default;
  // One BGR frame (monocular) or the left frame with the right one (stereo; right is empty for a
  // monocular tracker). Throws std::invalid_argument for an empty or wrongly sized image.
  virtual TrackedFrame track(const cv::Mat& left_bgr, const cv::Mat& right_bgr = cv::Mat()) = 0;
  // Forgets the previous frames (a cut in the video).
  virtual void reset() = 0;
};

}  // namespace st::vision
