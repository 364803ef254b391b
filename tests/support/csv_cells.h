#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace tcopt::test_support {

/// The comma-separated cells of one CSV line (the project's CSV files quote nothing).
inline std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
  return out;
}

}  // namespace tcopt::test_support
