// The seam between camera ingest and the vision pipeline: a camera worker reads frames from a source and
// hands each to its port's FrameProcessor, which returns the trocar pose and the instrument sample it
// found. The vision side implements FrameProcessor (poster crosses -> room_from_camera, disc marker ->
// instrument, insertion, tip) and registers a factory; the worker batches the outputs into the same
// ingest pipeline the edge devices use.
// Thread-safety: a FrameProcessor is called from its worker's thread only and need not be thread-safe;
// a FrameProcessorFactory must be thread-safe.
#pragma once
#include <opencv2/core.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "server/store/records.h"

namespace st::server::ingest {

struct Frame {
  cv::Mat image;           // BGR as OpenCV decodes it
  std::int64_t index = 0;  // from 0
  std::int64_t t_us = 0;   // since the source started (from the source's timestamps or its fps)
};

struct FrameOutput {
  std::optional<store::TrocarPose> pose;              // nothing when no pose was found in this frame
  std::optional<analytics::InstrumentSample> sample;  // port and t_us are filled by the worker
};

class FrameProcessor {
 public:
  virtual ~FrameProcessor() = default;
  // Never throws for an ordinary bad frame (returns an empty output); a throw stops the worker.
  virtual FrameOutput process(const Frame& frame) = 0;
};

// Makes the processor of one port (its rig.json text as stored for the port).
using FrameProcessorFactory =
    std::function<std::unique_ptr<FrameProcessor>(const std::string& port, const std::string& rig_json)>;

// Where frames come from: video files, image folders, devices and stream URLs (camera_source.h).
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame, or nothing at the end (files) or on a failure after which the source is finished.
  virtual std::optional<Frame> next() = 0;
  // Fraction done for finite sources (files, folders), nothing for live ones.
  virtual std::optional<double> progress() const = 0;
  // True for live sources (devices, streams), whose frames are dropped rather than waited for.
  virtual bool live() const = 0;
};

}  // namespace st::server::ingest
