#include "ident/generate/sensor.h"

#include <algorithm>
#include <cmath>

#include "ident/generate/random.h"

namespace hydroid {

std::string SensorSpec::Validate() const {
  if (!(noise >= 0.0) || !std::isfinite(noise)) return "noise must be a standard deviation >= 0 (SI)";
  if (!std::isfinite(offset)) return "offset must be finite";
  if (!(quantisation >= 0.0) || !std::isfinite(quantisation)) return "quantisation must be a step >= 0 (SI)";
  if (!(sample_rate >= 0.0) || !std::isfinite(sample_rate)) return "sample_rate must be >= 0 Hz (0 = the dataset's; a spec gives > 0 or leaves it out)";
  return "";
}

double SensorSpec::effective_noise() const {
  // The bundled datasets' sidecars hold this value to the last digit: the direct form where it is
  // finite, hypot (no overflow of noise^2) only beyond.
  const double direct = std::sqrt(noise * noise + quantisation * quantisation / 12.0);
  return std::isfinite(direct) ? direct : std::hypot(noise, quantisation / std::sqrt(12.0));
}

std::vector<double> apply_sensor(const SensorSpec& sensor, const std::vector<double>& fine_time,
                                 const std::vector<double>& fine_values, std::size_t oversampling, std::uint64_t seed) {
  Random random(seed);
  std::vector<double> out;
  const std::size_t samples = (fine_time.size() - 1) / oversampling + 1;
  out.reserve(samples);
  const double t0 = fine_time.front();
  const double fine_step =
      fine_time.size() > 1 ? (fine_time.back() - t0) / static_cast<double>(fine_time.size() - 1) : 1.0;
  for (std::size_t k = 0; k < samples; ++k) {
    const std::size_t fine = k * oversampling;
    std::size_t source = fine;
    if (sensor.sample_rate > 0.0) {
      // The sensor's last own sample t0 + n / rate at or before t_k (1e-9 guards rounding at
      // coinciding clocks), then the fine grid point at or before that (the grid is uniform).
      const double n = std::floor((fine_time[fine] - t0) * sensor.sample_rate + 1e-9);
      const double sensor_time = t0 + n / sensor.sample_rate;
      const double j = std::floor((sensor_time - t0) / fine_step + 1e-9);
      source = std::min(fine, static_cast<std::size_t>(std::max(0.0, j)));
    }
    double value = fine_values[source];
    value += sensor.offset;
    if (sensor.noise > 0.0) value += sensor.noise * random.normal();
    if (sensor.quantisation > 0.0) value = sensor.quantisation * std::round(value / sensor.quantisation);
    out.push_back(value);
  }
  return out;
}

}  // namespace hydroid
