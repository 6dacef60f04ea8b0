// libFuzzer harness: the text of a fit configuration through parse_fit_config (keys, types, values,
// bounds; the data files it names are not opened). InputError is the expected refusal; anything else
// escaping, or a sanitizer report, is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "ident/core/input_error.h"
#include "ident/fit/fit_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    hydroid::fit::parse_fit_config(text, "fuzz.fit.json");
  } catch (const hydroid::InputError&) {
  }
  return 0;
}
