#include "vision/instrument/disc_tracker.h"

#include <stdexcept>

namespace st::vision {

std::string DiscTrackerOptions::Check() const {
  if (!(search_scale >= 1.0)) return "search_scale must be at least 1 (the disc's own extent)";
  if (!(search_margin_px >= 0)) return "search_margin_px must not be negative";
  return "";
}

DiscTracker::DiscTracker(std::shared_ptr<const DiscDetector> detector, DiscTrackerOptions options)
    : detector_(std::move(detector)), options_(options) {
  if (!detector_) throw std::invalid_argument("disc tracker needs a detector");
  if (const std::string e = options_.Check(); !e.empty()) throw std::invalid_argument("disc tracker options: " + e);
}

DiscObservation DiscTracker::Read(const cv::Mat& bgr) {
  // The rim where the last reading puts it first: a clear reading there is the disc, at a fraction of a
  // search's cost.
  if (last_.present) {
    const DiscObservation refined = detector_->Refine(bgr, last_);
    if (refined.present && refined.confidence >= detector_->options().confident_stop) return last_ = refined;
  }
  const cv::Rect search = detector_->SearchAround(last_, options_.search_scale, options_.search_margin_px);
  DiscObservation obs;
  if (search.area() > 0) obs = detector_->Detect(bgr, search);
  // A port holds one instrument: a clear disc in the square is the reading. Otherwise the whole frame is
  // searched, and the clearer of the two readings kept.
  if (!obs.present || obs.confidence < detector_->options().confident_stop) {
    const DiscObservation whole = detector_->Detect(bgr);
    if (!obs.present || whole.confidence > obs.confidence) obs = whole;
  }
  last_ = obs;
  return obs;
}

}  // namespace st::vision
