// libFuzzer harness: the text of a parameter file through what read_parameter_set does after reading
// the file: parse and validate (parameter_set_from_text), then the system's checks
// (check_parameter_set: names, units, domains, effects, structure). InputError is the expected
// refusal; anything else escaping, or a sanitizer report, is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "ident/core/input_error.h"
#include "ident/params/parameter_set.h"
#include "ident/simulation/parameter_file_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const hydroid::ParameterSet set = hydroid::parameter_set_from_text(text, "fuzz.params.json");
    hydroid::check_parameter_set(set);
  } catch (const hydroid::InputError&) {
  }
  return 0;
}
