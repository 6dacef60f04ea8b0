#include "ident/generate/signals.h"

#include <algorithm>
#include <cmath>

#include "ident/generate/random.h"

namespace hydroid {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kMaxHarmonics = 100000;  // beyond this a spec is a mistake (and O(N K) too slow)

const char* const kTypeNames[] = {"constant", "step",       "stair",     "sine", "chirp",
                                  "multisine", "pink_noise", "reference", "sum"};

double effective_period(const SignalSpec& s, double duration) { return s.period > 0.0 ? s.period : duration; }

/// Harmonic numbers k with k / period in [f_min, f_max].
std::pair<long, long> harmonic_range(const SignalSpec& s, double duration) {
  const double period = effective_period(s, duration);
  const long first = std::max(1L, static_cast<long>(std::ceil(s.f_min * period - 1e-9)));
  const long last = static_cast<long>(std::floor(s.f_max * period + 1e-9));
  return {first, last};
}

double level_at(const SignalSpec& s, double t) {
  if (t < s.start) return s.levels.front();
  const double i = std::floor((t - s.start) / s.dwell);
  const std::size_t index = std::min(static_cast<std::size_t>(i), s.levels.size() - 1);
  return s.levels[index];
}

double reference_at(const SignalSpec& s, double t) {
  if (t < s.start) return s.levels.front();
  const double position = (t - s.start) / s.dwell;
  const std::size_t index = std::min(static_cast<std::size_t>(std::floor(position)), s.levels.size() - 1);
  const double current = s.levels[index];
  if (index == 0 || s.ramp <= 0.0) return current;
  const double since = t - (s.start + static_cast<double>(index) * s.dwell);
  if (since >= s.ramp) return current;
  const double previous = s.levels[index - 1];
  const double w = 0.5 * (1.0 - std::cos(kPi * since / s.ramp));  // raised cosine 0 -> 1, zero slope at both ends
  return previous + (current - previous) * w;
}

// Sum of a_k sin(2 pi f_k t + phi_k) over the grid.
std::vector<double> harmonic_sum(const std::vector<double>& time, const std::vector<double>& frequency,
                                 const std::vector<double>& amplitude, const std::vector<double>& phase) {
  std::vector<double> out(time.size(), 0.0);
  for (std::size_t k = 0; k < frequency.size(); ++k) {
    const double w = 2.0 * kPi * frequency[k];
    for (std::size_t i = 0; i < time.size(); ++i) out[i] += amplitude[k] * std::sin(w * time[i] + phase[k]);
  }
  return out;
}

}  // namespace

const char* signal_type_name(SignalType type) { return kTypeNames[static_cast<int>(type)]; }

std::optional<SignalType> signal_type_from_name(const std::string& name) {
  for (int i = 0; i <= static_cast<int>(SignalType::sum); ++i) {
    if (name == kTypeNames[i]) return static_cast<SignalType>(i);
  }
  return std::nullopt;
}

std::string signal_type_names() {
  std::string out;
  for (int i = 0; i <= static_cast<int>(SignalType::sum); ++i) out += std::string(i ? ", " : "") + kTypeNames[i];
  return out;
}

std::string SignalSpec::Validate(double experiment_duration) const {
  const std::string name = signal_type_name(type);
  if (limits && !(limits->first < limits->second)) return name + ": limits must be [lo, hi] with lo < hi";
  switch (type) {
    case SignalType::constant:
    case SignalType::step:
      return "";
    case SignalType::stair:
    case SignalType::reference:
      if (levels.empty()) return name + ": levels must be a non-empty array of numbers";
      if (!(dwell > 0.0)) return name + ": dwell must be > 0 s";
      if (type == SignalType::reference && !(ramp >= 0.0 && ramp <= dwell))
        return name + ": ramp must be in [0, dwell]";
      return "";
    case SignalType::sine:
      if (!(frequency >= 0.0)) return name + ": frequency must be >= 0 Hz";
      return "";
    case SignalType::chirp:
      if (!(f_start > 0.0) || !(f_end > 0.0)) return name + ": f_start and f_end must be > 0 Hz";
      if (!(duration >= 0.0)) return name + ": duration must be >= 0 s (0 = to the end)";
      if (duration == 0.0 && !(experiment_duration - start > 0.0)) return name + ": starts after the experiment ends";
      return "";
    case SignalType::multisine:
    case SignalType::pink_noise: {
      if (!(f_min > 0.0 && f_max >= f_min)) return name + ": need 0 < f_min <= f_max [Hz]";
      if (!(period >= 0.0)) return name + ": period must be >= 0 s (0 = the experiment's duration)";
      if (!(effective_period(*this, experiment_duration) > 0.0)) return name + ": period must be > 0 s";
      const auto [first, last] = harmonic_range(*this, experiment_duration);
      if (last < first)
        return name + ": no harmonic of 1/period = " + std::to_string(1.0 / effective_period(*this, experiment_duration)) +
               " Hz lies in [f_min, f_max]; widen the band or lengthen the period";
      if (static_cast<std::size_t>(last - first + 1) > kMaxHarmonics)
        return name + ": " + std::to_string(last - first + 1) + " harmonics in the band (more than " +
               std::to_string(kMaxHarmonics) + "); shorten the period or narrow the band";
      if (!(amplitude >= 0.0)) return name + ": amplitude must be >= 0";
      return "";
    }
    case SignalType::sum:
      if (terms.empty()) return name + ": terms must be a non-empty array of signals";
      for (std::size_t i = 0; i < terms.size(); ++i) {
        const std::string m = terms[i].Validate(experiment_duration);
        if (!m.empty()) return "sum term " + std::to_string(i) + ": " + m;
      }
      return "";
  }
  return "";
}

std::vector<double> generate_signal(const SignalSpec& s, const std::vector<double>& time, double duration,
                                    std::uint64_t seed) {
  std::vector<double> out(time.size(), 0.0);
  switch (s.type) {
    case SignalType::constant:
      std::fill(out.begin(), out.end(), s.value + s.offset);
      break;
    case SignalType::step:
      for (std::size_t i = 0; i < time.size(); ++i) out[i] = s.offset + (time[i] < s.time ? s.initial : s.final_value);
      break;
    case SignalType::stair:
      for (std::size_t i = 0; i < time.size(); ++i) out[i] = s.offset + level_at(s, time[i]);
      break;
    case SignalType::reference:
      for (std::size_t i = 0; i < time.size(); ++i) out[i] = s.offset + reference_at(s, time[i]);
      break;
    case SignalType::sine:
      for (std::size_t i = 0; i < time.size(); ++i)
        out[i] = s.offset + s.amplitude * std::sin(2.0 * kPi * s.frequency * time[i] + s.phase);
      break;
    case SignalType::chirp: {
      const double sweep = s.duration > 0.0 ? s.duration : duration - s.start;
      const double f0 = s.f_start, f1 = s.f_end;
      for (std::size_t i = 0; i < time.size(); ++i) {
        const double tau = time[i] - s.start;
        if (tau < 0.0 || tau > sweep) {
          out[i] = s.offset;
          continue;
        }
        double phi;
        if (s.logarithmic && f1 != f0) {
          const double k = f1 / f0;
          phi = 2.0 * kPi * f0 * sweep * (std::pow(k, tau / sweep) - 1.0) / std::log(k);
        } else {
          phi = 2.0 * kPi * (f0 * tau + (f1 - f0) * tau * tau / (2.0 * sweep));
        }
        out[i] = s.offset + s.amplitude * std::sin(phi);
      }
      break;
    }
    case SignalType::multisine: {
      const double period = effective_period(s, duration);
      const auto [first, last] = harmonic_range(s, duration);
      const std::size_t count = static_cast<std::size_t>(last - first + 1);
      std::vector<double> f, a(count, 1.0), phi;
      for (std::size_t j = 0; j < count; ++j) {
        f.push_back(static_cast<double>(first + static_cast<long>(j)) / period);
        const double k = static_cast<double>(j + 1);
        phi.push_back(-kPi * k * (k - 1.0) / static_cast<double>(count));  // Schroeder (1970)
      }
      std::vector<double> sum = harmonic_sum(time, f, a, phi);
      double peak = 0.0;
      for (double v : sum) peak = std::max(peak, std::abs(v));
      const double scale = peak > 0.0 ? s.amplitude / peak : 0.0;
      for (std::size_t i = 0; i < time.size(); ++i) out[i] = s.offset + scale * sum[i];
      break;
    }
    case SignalType::pink_noise: {
      const double period = effective_period(s, duration);
      const auto [first, last] = harmonic_range(s, duration);
      Random random(stream_seed(seed, "pink_noise"));
      std::vector<double> f, a, phi;
      double power = 0.0;
      for (long k = first; k <= last; ++k) {
        const double fk = static_cast<double>(k) / period;
        f.push_back(fk);
        a.push_back(1.0 / std::sqrt(fk));
        power += 0.5 * a.back() * a.back();
        phi.push_back(2.0 * kPi * random.uniform());
      }
      const double scale = power > 0.0 ? s.amplitude / std::sqrt(power) : 0.0;
      for (double& ak : a) ak *= scale;
      const std::vector<double> sum = harmonic_sum(time, f, a, phi);
      for (std::size_t i = 0; i < time.size(); ++i) out[i] = s.offset + sum[i];
      break;
    }
    case SignalType::sum:
      std::fill(out.begin(), out.end(), s.offset);
      for (std::size_t j = 0; j < s.terms.size(); ++j) {
        const std::vector<double> term =
            generate_signal(s.terms[j], time, duration, stream_seed(seed, "term" + std::to_string(j)));
        for (std::size_t i = 0; i < time.size(); ++i) out[i] += term[i];
      }
      break;
  }
  if (s.limits) {
    for (double& v : out) v = std::clamp(v, s.limits->first, s.limits->second);
  }
  return out;
}

}  // namespace hydroid
