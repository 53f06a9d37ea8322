// Files compiled into the executable at build time (schema/ migrations, the OpenAPI spec).
// Thread-safety: immutable data, safe from any thread.
#pragma once
#include <cstddef>
#include <optional>
#include <string_view>

namespace st {

struct EmbeddedFile {
  const char* path;  // relative to its source folder, e.g. "0001_init.sql"
  const char* data;
  std::size_t size;
};

// All embedded files, sorted by path; *count receives their number.
const EmbeddedFile* embedded_files(std::size_t* count);

// The content of one embedded file, or nothing when no file has that path.
inline std::optional<std::string_view> embedded_file(std::string_view path) {
  std::size_t n = 0;
  const EmbeddedFile* files = embedded_files(&n);
  for (std::size_t i = 0; i < n; ++i)
    if (path == files[i].path) return std::string_view(files[i].data, files[i].size);
  return std::nullopt;
}

}  // namespace st
