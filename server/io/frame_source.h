// Frames from a video file or a folder of images, numbered from 0 with times from a frame rate
// (DESIGN.md "Command line": --frames DIR reads DIR's images in lexicographic order).
// Thread-safety: a FrameSource is confined to the thread that reads it.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace st::server {

struct Frame {
  long long index = 0;
  std::int64_t t_us = 0;
  std::string name;  // file name, or "video frame N"
  cv::Mat image;     // 8-bit BGR
};

class FrameSource {
 public:
  // Opens a video file (anything OpenCV's videoio reads). Throws std::invalid_argument when it cannot.
  static std::unique_ptr<FrameSource> Video(const std::filesystem::path& path, double fps);
  // Lists the images (.png .jpg .jpeg .bmp .tif .tiff .ppm, any case) of a folder. Throws when the folder
  // is missing or holds no image.
  static std::unique_ptr<FrameSource> Folder(const std::filesystem::path& dir, double fps);

  // The next frame, or nothing at the end. Throws std::invalid_argument naming the file when a frame
  // cannot be decoded, so that a damaged input is reported, not silently shortened.
  std::optional<Frame> Next();
  // Frames in the source when known (folders; videos that say), else -1.
  long long size() const { return size_; }

 private:
  FrameSource() = default;
  double fps_ = 30.0;
  long long next_ = 0;
  long long size_ = -1;
  std::vector<std::filesystem::path> files_;
  std::unique_ptr<cv::VideoCapture> video_;
  std::string video_name_;
};

}  // namespace st::server
