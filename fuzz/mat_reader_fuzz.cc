// libFuzzer harness: a MATLAB file NAME.mat (no sidecar) through load_experiment: libmatio's reading
// (not instrumented: a Debian library) and hydroid's struct/vector extraction and contract checks.
// InputError is the expected refusal; anything else escaping, or a sanitizer report, is a bug.
#include <cstddef>
#include <cstdint>

#include "fuzz/scratch_file.h"
#include "ident/core/input_error.h"
#include "ident/data/experiment.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = hydroid::fuzz::scratch_folder().write("input.mat", data, size);
  try {
    hydroid::load_experiment(path);
  } catch (const hydroid::InputError&) {
  }
  return 0;
}
