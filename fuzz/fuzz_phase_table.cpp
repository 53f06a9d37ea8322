// Phase tables (Cholec80-style "Frame Phase" files) and video-length tables.
#include "server/io/phase_table.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = st::fuzz::AsFile(st::fuzz::Text(data, size), "-phase.txt");
  try {
    st::server::ReadPhaseTable(path, 25.0);
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  try {
    st::server::ReadVideoLengths(path, 25.0);
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
