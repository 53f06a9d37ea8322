#include "vision/forceps/instrument_channel.h"

#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace st::vision {

cv::Mat InstrumentChannel(const cv::Mat& image, const InstrumentChannelOptions& options) {
  if (image.empty()) throw std::invalid_argument("instrument channel: empty image");
  if (image.type() == CV_8U) return image;
  if (image.type() != CV_8UC3) throw std::invalid_argument("instrument channel: the image must be 8-bit BGR or grey");
  const double w = options.chroma_weight;
  if (!(w >= 0 && w <= 1)) throw std::invalid_argument("instrument channel: chroma_weight must be in [0, 1]");
  // c = w (R - G) + (1 - w)(0.299 R + 0.587 G + 0.114 B), one linear map of B, G, R.
  const float kb = static_cast<float>((1 - w) * 0.114), kg = static_cast<float>((1 - w) * 0.587 - w),
              kr = static_cast<float>((1 - w) * 0.299 + w);
  cv::Mat out;
  cv::transform(image, out, cv::Matx13f(kb, kg, kr));  // saturates to [0, 255]
  return out;
}

}  // namespace st::vision
