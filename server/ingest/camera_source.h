// Frame sources through OpenCV: a video file, a device index or stream URL (cv::VideoCapture), or a
// folder of images in lexicographic order (DESIGN.md, "--frames DIR", t_s from fps).
// Thread-safety: a source is used by one worker thread.
#pragma once
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "server/ingest/frame_processor.h"

namespace st::server::ingest {

// "device:0", "rtsp://...", "http://...": live; anything else: a video file path. Throws
// std::invalid_argument naming the source when OpenCV cannot open it.
std::unique_ptr<FrameSource> OpenVideoSource(const std::string& spec, double fallback_fps = 30.0);

// Images of dir (png, jpg, jpeg, bmp, tif, tiff), frame i at t = i / fps. Throws when the folder has none.
std::unique_ptr<FrameSource> OpenImageFolder(const std::filesystem::path& dir, double fps = 30.0);

}  // namespace st::server::ingest
