// The poster map (poster.json).
#include "vision/poster/poster_map.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = st::fuzz::AsFile(st::fuzz::Text(data, size), "-poster.json");
  try {
    st::vision::LoadPosterMap(path);
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
