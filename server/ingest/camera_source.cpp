#include "server/ingest/camera_source.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace st::server::ingest {

namespace {

class VideoSource final : public FrameSource {
 public:
  VideoSource(const std::string& spec, double fallback_fps) {
    live_ = spec.rfind("device:", 0) == 0 || spec.find("://") != std::string::npos;
    // Files (uploads are outside input) go to the FFmpeg backend only: left to choose, OpenCV tries
    // GStreamer first, whose pipeline on a garbage upload is where a crash of the job thread was seen.
    const bool opened = spec.rfind("device:", 0) == 0 ? capture_.open(std::stoi(spec.substr(7)))
                        : live_                       ? capture_.open(spec)
                                                      : capture_.open(spec, cv::CAP_FFMPEG);
    if (!opened || !capture_.isOpened()) throw std::invalid_argument("cannot open video source '" + spec + "'");
    fps_ = capture_.get(cv::CAP_PROP_FPS);
    if (!(fps_ > 0 && fps_ < 1000)) fps_ = fallback_fps;
    const double n = capture_.get(cv::CAP_PROP_FRAME_COUNT);
    if (!live_ && n > 0) frames_ = static_cast<std::int64_t>(n);
  }
  std::optional<Frame> next() override {
    Frame f;
    if (!capture_.read(f.image) || f.image.empty()) return std::nullopt;
    f.index = index_++;
    f.t_us = static_cast<std::int64_t>(std::llround(static_cast<double>(f.index) * 1e6 / fps_));
    return f;
  }
  std::optional<double> progress() const override {
    if (live_ || frames_ <= 0) return std::nullopt;
    return std::min(1.0, static_cast<double>(index_) / static_cast<double>(frames_));
  }
  bool live() const override { return live_; }

 private:
  cv::VideoCapture capture_;
  bool live_ = false;
  double fps_ = 30;
  std::int64_t index_ = 0, frames_ = 0;
};

class FolderSource final : public FrameSource {
 public:
  FolderSource(const std::filesystem::path& dir, double fps) : fps_(fps) {
    if (!(fps > 0)) throw std::invalid_argument("fps must be > 0");
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      std::string ext = entry.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
      if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" || ext == ".tiff")
        files_.push_back(entry.path());
    }
    if (ec) throw std::invalid_argument("cannot read image folder '" + dir.string() + "': " + ec.message());
    if (files_.empty()) throw std::invalid_argument("no images in '" + dir.string() + "'");
    std::sort(files_.begin(), files_.end());
  }
  std::optional<Frame> next() override {
    while (index_ < static_cast<std::int64_t>(files_.size())) {
      Frame f;
      f.index = index_;
      f.t_us = static_cast<std::int64_t>(std::llround(static_cast<double>(index_) * 1e6 / fps_));
      f.image = cv::imread(files_[static_cast<std::size_t>(index_++)].string(), cv::IMREAD_COLOR);
      if (!f.image.empty()) return f;  // an unreadable file is a lost frame, not the end
    }
    return std::nullopt;
  }
  std::optional<double> progress() const override {
    return static_cast<double>(index_) / static_cast<double>(files_.size());
  }
  bool live() const override { return false; }

 private:
  double fps_;
  std::vector<std::filesystem::path> files_;
  std::int64_t index_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> OpenVideoSource(const std::string& spec, double fallback_fps) {
  return std::make_unique<VideoSource>(spec, fallback_fps);
}

std::unique_ptr<FrameSource> OpenImageFolder(const std::filesystem::path& dir, double fps) {
  return std::make_unique<FolderSource>(dir, fps);
}

}  // namespace st::server::ingest
