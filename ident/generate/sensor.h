#pragma once
// The sensor model of generated data, one per written channel:
//
//   measured(t_k) = Q( true(t_s(k)) + offset + noise * n_k ),   n_k ~ N(0, 1) from the channel's stream
//
//   t_s(k)  the last sensor sample at or before t_k: a sensor with its own `sample_rate` (slower
//           than the dataset) holds its value between its samples (zero-order hold); 0 = the
//           dataset rate (t_s = t_k);
//   Q(x)    quantisation to `quantisation` steps: q round(x / q); 0 = none.
//
// The effective noise standard deviation written to the sidecar is sqrt(noise^2 + q^2 / 12)
// (uniform quantisation error, valid when the signal moves over many steps).

#include <cstdint>
#include <string>
#include <vector>

namespace hydroid {

struct SensorSpec {
  double noise = 0.0;         ///< white noise standard deviation, SI, >= 0
  double offset = 0.0;        ///< constant bias, SI
  double quantisation = 0.0;  ///< step, SI, >= 0; 0 = none
  double sample_rate = 0.0;   ///< [Hz] > 0, or 0 = the dataset's rate (a spec leaves the key out)

  std::string Validate() const;
  /// sqrt(noise^2 + quantisation^2 / 12).
  double effective_noise() const;
};

/// Applies the sensor to one channel. `fine_time`/`fine_values`: the true signal on the simulation's
/// fine grid (uniform; the sample times are a subset: sample k is fine point k * oversampling). The noise
/// stream is Random(seed). Returns one value per sample.
std::vector<double> apply_sensor(const SensorSpec& sensor, const std::vector<double>& fine_time,
                                 const std::vector<double>& fine_values, std::size_t oversampling, std::uint64_t seed);

}  // namespace hydroid
