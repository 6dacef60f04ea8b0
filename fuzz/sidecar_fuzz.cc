// libFuzzer harness: a sidecar NAME.json beside a fixed, valid NAME.csv, through load_experiment, so
// that an accepted sidecar is also applied (units, column mapping, noise, hold, resample, derive,
// decimate). The CSV has every column a bundled sidecar names, so the seeds (datasets/*.json) are
// accepted as they are. InputError is the expected refusal; anything else is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz/scratch_file.h"
#include "ident/core/input_error.h"
#include "ident/data/experiment.h"

namespace {

// 64 samples at 1 kHz of smooth signals in plausible SI ranges (pressures in Pa, positions in m).
std::string fixed_csv() {
  std::ostringstream csv;
  csv << "t,u,x,spool,y,v,a,F,theta,pS,pT,pA,pB,p_supply,p_chamber_1,p_chamber_2,qA,qB,vir,r\n";
  for (int i = 0; i < 64; ++i) {
    const double t = 1e-3 * i;
    const double s = std::sin(2.0 * M_PI * 10.0 * t);
    csv << t << ',' << 0.5 * s << ',' << 0.4 * s << ',' << 0.4 * s << ',' << 0.01 * s << ',' << 0.6 * s
        << ',' << 40.0 * s << ',' << 1000.0 * s << ',' << 0.1 * s << ",1e7,1e5," << 5e6 + 1e5 * s << ','
        << 5e6 - 1e5 * s << ",1e7," << 5e6 + 1e5 * s << ',' << 5e6 - 1e5 * s << ',' << 1e-4 * s << ','
        << -1e-4 * s << ',' << 0.2 * s << ',' << 0.01 * s << '\n';
  }
  return csv.str();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string csv_path = hydroid::fuzz::scratch_folder().write("input.csv", fixed_csv());
  hydroid::fuzz::scratch_folder().write("input.json", data, size);
  try {
    hydroid::load_experiment(csv_path);
  } catch (const hydroid::InputError&) {
  }
  return 0;
}
