#pragma once
// SHA-256 content hashes for provenance (which exact data file a fit used).

#include <string>

namespace hydroid {

/// Lower-case hex SHA-256 of `bytes`.
std::string sha256_hex(const std::string& bytes);

/// SHA-256 of a file's content; throws InputError naming the file if it cannot be read.
std::string sha256_of_file(const std::string& path);

}  // namespace hydroid
