#pragma once
// Test helper for tests/data: a private temporary folder per test executable and small file writers.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace hydroid::testing_data {

inline std::filesystem::path temp_dir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("hydroid_data_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/// Writes `text` to temp_dir()/name and returns the full path.
inline std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = temp_dir() / name;
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

}  // namespace hydroid::testing_data
