#pragma once
// Test helper for tests/data: a private temporary folder per test executable, small file writers,
// and the message of an expected InputError.

#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "ident/core/input_error.h"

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

/// The message of the InputError `load` throws ("" and a test failure if it throws none).
inline std::string input_error_message(const std::function<void()>& load) {
  try {
    load();
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "expected InputError";
  return "";
}

}  // namespace hydroid::testing_data
