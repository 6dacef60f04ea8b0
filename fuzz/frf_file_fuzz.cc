// libFuzzer harness: the text of an FRF CSV through parse_frf_csv (what read_frf_csv does after
// reading the file). InputError is the expected refusal; anything else escaping, or a sanitizer
// report, is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "ident/core/input_error.h"
#include "ident/frequency/frf_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    hydroid::frequency::parse_frf_csv(text, "fuzz.frf.csv");
  } catch (const hydroid::InputError&) {
  }
  return 0;
}
