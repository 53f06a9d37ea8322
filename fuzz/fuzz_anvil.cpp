// ANVIL annotation files (XML).
#include "server/io/anvil.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    st::server::ParseAnvil(st::fuzz::Text(data, size), "fuzz.anvil");
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
