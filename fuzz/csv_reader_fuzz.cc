// libFuzzer harness: a data file NAME.csv (no sidecar) through load_experiment, the data contract's
// whole path (header, numbers, time rules, units of standard names). InputError is the expected
// refusal; anything else escaping, or a sanitizer report, is a bug.
#include <cstddef>
#include <cstdint>

#include "fuzz/scratch_file.h"
#include "ident/core/input_error.h"
#include "ident/data/experiment.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = hydroid::fuzz::scratch_folder().write("input.csv", data, size);
  try {
    hydroid::load_experiment(path);
  } catch (const hydroid::InputError&) {
  }
  return 0;
}
