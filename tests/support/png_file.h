#pragma once
// Whether a figure the plotting module was asked for was written. Test code only.

#include <filesystem>
#include <fstream>
#include <string>

namespace tcopt::test_support {

/// True when `path` is a file that starts with the PNG signature.
inline bool is_png(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic(8, '\0');
  in.read(magic.data(), 8);
  return in && magic == std::string("\x89PNG\r\n\x1a\n", 8);
}

}  // namespace tcopt::test_support
