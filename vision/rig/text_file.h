// Reads and writes whole text files for the JSON loaders and savers of vision/ (poster map, rig,
// instrument catalog), with the same error wording everywhere.
// Thread-safety: free functions.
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

// Writes text to path through path.tmp and a rename, so that a failed write leaves the old file whole.
// Throws std::invalid_argument("cannot write <what> <path>").
inline void WriteTextFileAtomic(const std::filesystem::path& path, const std::string& text, const std::string& what) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::invalid_argument("cannot write " + what + " " + tmp.string());
    out << text;
    if (!out) throw std::invalid_argument("cannot write " + what + " " + tmp.string());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::invalid_argument("cannot write " + what + " " + path.string() + ": " + ec.message());
}

}  // namespace st::vision
