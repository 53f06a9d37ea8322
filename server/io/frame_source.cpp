#include "server/io/frame_source.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace st::server {

namespace {

void CheckFps(double fps) {
  if (!(fps > 0 && fps <= 10000)) throw std::invalid_argument("frame rate must be in (0, 10000], got " + std::to_string(fps));
}

bool IsImageFile(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".bmp" || e == ".tif" || e == ".tiff" || e == ".ppm";
}

cv::Mat ToBgr(cv::Mat image) {
  if (image.channels() == 1) cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
  else if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
  if (image.depth() != CV_8U) image.convertTo(image, CV_8U, image.depth() == CV_16U ? 1.0 / 257.0 : 1.0);
  return image;
}

}  // namespace

std::unique_ptr<FrameSource> FrameSource::Video(const std::filesystem::path& path, double fps) {
  CheckFps(fps);
  if (!std::filesystem::is_regular_file(path)) throw std::invalid_argument(path.string() + ": no such video file");
  std::unique_ptr<FrameSource> s(new FrameSource);
  s->fps_ = fps;
  s->video_ = std::make_unique<cv::VideoCapture>(path.string());
  if (!s->video_->isOpened()) throw std::invalid_argument(path.string() + ": cannot be opened as a video");
  s->video_name_ = path.filename().string();
  const double n = s->video_->get(cv::CAP_PROP_FRAME_COUNT);
  if (n > 0 && std::isfinite(n)) s->size_ = static_cast<long long>(n);
  return s;
}

std::unique_ptr<FrameSource> FrameSource::Folder(const std::filesystem::path& dir, double fps) {
  CheckFps(fps);
  if (!std::filesystem::is_directory(dir)) throw std::invalid_argument(dir.string() + ": no such folder of frames");
  std::unique_ptr<FrameSource> s(new FrameSource);
  s->fps_ = fps;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.is_regular_file() && IsImageFile(entry.path())) s->files_.push_back(entry.path());
  std::sort(s->files_.begin(), s->files_.end(),
            [](const auto& a, const auto& b) { return a.filename().string() < b.filename().string(); });
  if (s->files_.empty()) throw std::invalid_argument(dir.string() + ": holds no image frames");
  s->size_ = static_cast<long long>(s->files_.size());
  return s;
}

std::optional<Frame> FrameSource::Next() {
  Frame f;
  f.index = next_;
  f.t_us = static_cast<std::int64_t>(std::llround(static_cast<double>(next_) * 1e6 / fps_));
  if (video_) {
    cv::Mat image;
    if (!video_->read(image) || image.empty()) return std::nullopt;
    f.name = video_name_ + " frame " + std::to_string(next_);
    f.image = ToBgr(std::move(image));
  } else {
    if (next_ >= static_cast<long long>(files_.size())) return std::nullopt;
    const auto& path = files_[static_cast<std::size_t>(next_)];
    f.name = path.filename().string();
    cv::Mat image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
    if (image.empty()) throw std::invalid_argument(path.string() + ": cannot be decoded as an image");
    f.image = ToBgr(std::move(image));
  }
  ++next_;
  return f;
}

}  // namespace st::server
