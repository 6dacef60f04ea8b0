#include "ident/io/sha256.h"

#include <openssl/evp.h>

#include <fstream>
#include <sstream>

#include "ident/core/input_error.h"
#include "ident/io/input_file.h"

namespace hydroid {

std::string sha256_hex(const std::string& bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr);
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < length; ++i) {
    out += hex[digest[i] >> 4];
    out += hex[digest[i] & 0xF];
  }
  return out;
}

std::string sha256_of_file(const std::string& path) {
  return sha256_hex(read_input_file(path, "data file", InputFileKind::data));
}

}  // namespace hydroid
