// Camera files: OpenCV FileStorage YAML or JSON (DESIGN.md, "File formats"). The first byte picks the
// extension, so both OpenCV parsers are reached.
#include "vision/camera/camera_model.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto path = st::fuzz::AsFile(st::fuzz::Text(data + 1, size - 1), data[0] & 1 ? ".json" : ".yaml");
  try {
    st::vision::LoadCamera(path);
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  } catch (const cv::Exception&) {  // OpenCV's own parse errors (a std::exception); LoadCamera may pass them on
  }
  return 0;
}
