// The tool CSV of DESIGN.md (track output, trajectory import).
#include <sstream>

#include "server/io/tool_csv.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(st::fuzz::Text(data, size));
  try {
    st::server::ReadToolCsv(in, "fuzz.csv");
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
