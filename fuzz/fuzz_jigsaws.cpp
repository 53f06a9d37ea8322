// JIGSAWS kinematics (76 columns) and meta files.
#include <sstream>

#include "server/io/jigsaws.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = st::fuzz::Text(data, size);
  try {
    std::istringstream in(text);
    st::server::ReadJigsawsKinematics(in, "fuzz_kinematics.txt");
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  try {
    std::istringstream in(text);
    st::server::ReadJigsawsMeta(in, "meta_file_fuzz.txt");
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  st::server::ParseJigsawsTrialName(text);
  return 0;
}
