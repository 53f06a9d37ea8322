// Helpers shared by the test suites: where the shared public data and the built executable are.
#pragma once
#include <filesystem>
#include <string>

namespace st::testing {

// ../shared/data beside the project; tests that need it call SKIP_WITHOUT_DATA first.
inline std::filesystem::path shared_data() { return ST_SHARED_DATA; }
inline std::filesystem::path binary_dir() { return ST_BINARY_DIR; }
inline std::filesystem::path source_dir() { return ST_SOURCE_DIR; }

}  // namespace st::testing

// Catch2 v2 has no SKIP: the test passes with a warning naming what was missing.
#define ST_SKIP_WITHOUT(path)                                                             \
  do {                                                                                    \
    if (!std::filesystem::exists(path)) {                                                 \
      WARN("skipped: " << (path) << " is absent (shared data not beside the project)"); \
      return;                                                                             \
    }                                                                                     \
  } while (0)
