#pragma once
// A recording of a reference rig as a data-acquisition system makes it: the command written by a
// digital controller at the record rate and held (zero-order), the rig integrated by the adaptive
// Dormand-Prince integrator between the hold's breakpoints, the chosen outputs passed through
// first-order anti-alias filters (integrated with the rig: tau dz/dt = y - z), sampled at the record
// rate, and seeded white Gaussian noise added.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "tests/reference/dormand_prince.h"
#include "tests/reference/plant.h"

namespace hydroid::reference {

struct Sensor {
  std::string output;     ///< rig output name
  double sigma = 0.0;     ///< white noise standard deviation [SI]
  bool filtered = false;  ///< through the anti-alias filter
};

struct RecordingOptions {
  double duration = 1.0;        ///< [s]
  double rate = 1000.0;         ///< record (and controller) rate [Hz]
  std::vector<Sensor> sensors;
  double filter_cutoff = 1e3;   ///< [Hz] corner of the first-order anti-alias filters
  std::uint64_t seed = 1;       ///< noise
  AdaptiveOptions integrator;
};

struct Recording {
  std::vector<double> time;                                ///< t_k = k / rate, k = 0..n
  std::string command_name;
  std::vector<double> command;                             ///< the held samples
  std::map<std::string, std::vector<double>> measured;     ///< filtered (where chosen) plus noise
  std::map<std::string, std::vector<double>> exact;        ///< every output, unfiltered, noise-free
  std::map<std::string, double> sigma;                     ///< per sensor
  AdaptiveStatistics statistics;
};

/// Records `plant` driven by `command` (sampled at t_k and held) from its rest state.
Recording record(Plant& plant, const std::function<double(double)>& command, const RecordingOptions& options);

}  // namespace hydroid::reference
