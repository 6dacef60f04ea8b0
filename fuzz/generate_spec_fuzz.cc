// libFuzzer harness: the text of a generate spec through parse_generate_spec and the work estimate
// generate makes before simulating (estimated_generate_points, which must be a number, never NaN,
// for an accepted spec). The simulation itself is not run: its cost is what the estimate bounds.
// InputError is the expected refusal; anything else escaping, or a sanitizer report, is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "ident/core/input_error.h"
#include "ident/generate/generate_spec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const hydroid::GenerateSpec spec = hydroid::parse_generate_spec(text, "fuzz.spec.json");
    if (std::isnan(hydroid::estimated_generate_points(spec))) std::abort();
  } catch (const hydroid::InputError&) {
  }
  return 0;
}
