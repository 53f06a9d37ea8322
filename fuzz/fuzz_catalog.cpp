// The instrument catalog (instruments.json).
#include "vision/rig/instrument_catalog.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = st::fuzz::AsFile(st::fuzz::Text(data, size), "-instruments.json");
  try {
    st::vision::LoadInstrumentCatalog(path);
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
