// Reads one port's disc marker frame after frame: each frame is read first by DiscDetector::Refine from
// the last reading (the rim where it was, no colour segmentation), then searched around the last reading
// (at 30 Hz a disc moves a few pixels between frames, and its search square is a fraction of the frame),
// and the whole frame is searched when that finds no clear disc, so a disc that jumped, appeared or was
// lost is found as a single DiscDetector::Detect would find it.
//
// Thread-safety: keeps the last reading; one tracker per port, used by one thread.
#pragma once
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "vision/instrument/disc_detector.h"

namespace st::vision {

struct DiscTrackerOptions {
  double search_scale = 1.6;     // search half-size in disc radii: the disc's own extent plus its growth when inserted
  double search_margin_px = 32;  // plus this: a disc moving 1 m/s across the view at 30 Hz and 100 mm
  std::string Check() const;
};

class DiscTracker {
 public:
  // Throws std::invalid_argument for a null detector or bad options.
  explicit DiscTracker(std::shared_ptr<const DiscDetector> detector, DiscTrackerOptions options = {});
  DiscObservation Read(const cv::Mat& bgr);
  // Forgets the last reading (after a gap in the stream): the next frame is searched whole.
  void Reset() { last_ = {}; }

 private:
  std::shared_ptr<const DiscDetector> detector_;
  DiscTrackerOptions options_;
  DiscObservation last_;
};

}  // namespace st::vision
