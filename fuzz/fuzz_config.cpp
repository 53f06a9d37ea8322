// The service configuration file (serve --config).
#include "server/config/config.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = st::fuzz::AsFile(st::fuzz::Text(data, size), "-config.json");
  try {
    st::server::config::LoadConfigFile(path);
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
