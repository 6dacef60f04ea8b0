// Consumer of the installed hydroid package: builds a parameter set from a parameter table
// (hydroid::models header), writes it, reads it back and checks it against the table through
// hydroid::ident, then prints the value read.

#include <cstdio>
#include <exception>
#include <string>

#include "ident/core/input_error.h"
#include "ident/params/parameter_set.h"
#include "models/core/parameter_info.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: hydroid_consumer PARAMETER_FILE\n");
    return 1;
  }
  const hydroid::ParameterInfo table[] = {
      {"valve.natural_frequency", "omega", "rad/s", 40.5, 5.0, 500.0, 40.5, "report valve dynamics",
       "natural frequency of the spool position response"},
      {"valve.damping_ratio", "eta", "-", 0.989, 0.05, 3.0, 0.989, "report valve dynamics", "damping ratio"},
  };
  try {
    const hydroid::ParameterSet defaults = hydroid::make_parameter_set("consumer", table, 2);
    hydroid::write_parameter_set(defaults, argv[1], /*force=*/true);
    const hydroid::ParameterSet back = hydroid::read_parameter_set(argv[1]);
    hydroid::check_against_table(back, table, 2);
    std::printf("consumer read valve.natural_frequency = %.17g %s from the installed hydroid %s\n",
                back.value("valve.natural_frequency"), back.find("valve.natural_frequency")->unit.c_str(),
                back.hydroid_version.c_str());
  } catch (const hydroid::InputError& e) {
    std::fprintf(stderr, "hydroid_consumer: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hydroid_consumer: %s\n", e.what());
    return 3;
  }
  return 0;
}
