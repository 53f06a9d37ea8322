// Reads a whole text file for the JSON loaders of vision/ (poster map, rig, instrument catalog), with the
// same error wording everywhere.
// Thread-safety: a free function.
#pragma once
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace st::vision {

// Throws std::invalid_argument("cannot read <what> <path>") when the file cannot be opened.
inline std::string ReadTextFile(const std::filesystem::path& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read " + what + " " + path.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace st::vision
