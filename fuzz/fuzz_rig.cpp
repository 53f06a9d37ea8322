// The rig file (rig.json) of one port; its camera file is a fixed valid one beside it.
#include <fstream>

#include "vision/rig/rig.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = st::fuzz::AsFile(st::fuzz::Text(data, size), "-rig.json");
  static const bool camera_written = [&] {
    std::ofstream(path.parent_path() / "camera.yaml")
        << "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n   rows: 3\n"
           "   cols: 3\n   dt: d\n   data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]\n"
           "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n";
    return true;
  }();
  (void)camera_written;
  try {
    st::vision::LoadRig(path);
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  } catch (const cv::Exception&) {
  }
  return 0;
}
