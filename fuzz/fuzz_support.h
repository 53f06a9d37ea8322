// Shared helpers of the libFuzzer targets: every target feeds outside input to one parser and accepts
// only the parser's documented refusals (std::invalid_argument, std::runtime_error and the API's
// ApiError); anything else (another exception, a crash, a sanitizer report) is a finding.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace st::fuzz {

inline std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Loaders that take a path get the input through a file of this process (one per process, rewritten
// each run; libFuzzer runs inputs one at a time).
inline std::filesystem::path AsFile(const std::string& bytes, const std::string& extension) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("st-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const auto path = dir / ("input" + extension);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f) {
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
  }
  return path;
}

}  // namespace st::fuzz
