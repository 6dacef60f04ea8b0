#include "ident/control/ziegler_nichols.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace hydroid {

std::string OscillationOptions::Validate() const {
  if (!(tail_fraction > 0.0 && tail_fraction <= 1.0)) return "oscillation tail_fraction must be in (0, 1]";
  if (min_crossings < 2) return "oscillation min_crossings must be >= 2";
  if (!(amplitude_threshold > 0.0)) return "oscillation amplitude_threshold must be > 0";
  if (!(min_ratio > 0.0)) return "oscillation min_ratio must be > 0";
  return "";
}

std::string ZieglerNicholsOptions::Validate() const {
  if (!(initial_gain > 0.0) || !std::isfinite(initial_gain)) return "initial_gain must be finite and > 0";
  if (gain_sign != 1.0 && gain_sign != -1.0) return "gain_sign must be +1 or -1";
  if (!(max_gain > initial_gain)) return "max_gain must exceed initial_gain";
  if (!(min_gain > 0.0 && min_gain < initial_gain)) return "min_gain must be in (0, initial_gain)";
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1.0)) return "relative_tolerance must be in (0, 1)";
  if (max_simulations < 2) return "max_simulations must be >= 2";
  return oscillation.Validate();
}

OscillationMeasure measure_oscillation(const std::vector<double>& t, const std::vector<double>& y, double t_step,
                                       const OscillationOptions& options) {
  OscillationMeasure m;
  if (t.size() != y.size() || t.size() < 4) return m;
  const double t_end = t.back();
  const double t_from = t_end - options.tail_fraction * (t_end - std::max(t_step, t.front()));
  std::vector<double> tt, yy;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= t_from) {
      tt.push_back(t[k]);
      yy.push_back(y[k]);
    }
  }
  if (yy.size() < 4) return m;
  double mean = 0.0;
  for (double v : yy) mean += v;
  mean /= static_cast<double>(yy.size());
  std::vector<double> crossing_times;
  for (std::size_t k = 1; k < yy.size(); ++k) {
    const double a = yy[k - 1] - mean, b = yy[k] - mean;
    if ((a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0)) {
      // Linear interpolation of the crossing time.
      const double f = a / (a - b);
      crossing_times.push_back(tt[k - 1] + f * (tt[k] - tt[k - 1]));
    }
  }
  m.crossings = static_cast<int>(crossing_times.size());
  if (crossing_times.size() >= 2) {
    m.period = 2.0 * (crossing_times.back() - crossing_times.front()) / static_cast<double>(crossing_times.size() - 1);
  }
  auto half_peak_to_peak = [&](std::size_t from, std::size_t to) {
    double lo = yy[from], hi = yy[from];
    for (std::size_t k = from; k < to; ++k) {
      lo = std::min(lo, yy[k]);
      hi = std::max(hi, yy[k]);
    }
    return 0.5 * (hi - lo);
  };
  const std::size_t n = yy.size();
  m.early_amplitude = half_peak_to_peak(0, n / 3);
  m.amplitude = half_peak_to_peak(n - n / 3, n);
  m.sustained = m.crossings >= options.min_crossings && m.amplitude >= options.amplitude_threshold &&
                m.amplitude >= options.min_ratio * m.early_amplitude;
  return m;
}

ZieglerNicholsResult find_critical_gain(const StepResponse& simulate, double t_step,
                                        const ZieglerNicholsOptions& options) {
  ZieglerNicholsResult result;
  const std::string invalid = options.Validate();
  if (!invalid.empty()) {
    result.message = "Ziegler-Nichols options: " + invalid;
    return result;
  }
  auto trial = [&](double magnitude) {
    GainTrial g;
    g.gain = options.gain_sign * magnitude;
    std::vector<double> t, y;
    g.simulated = simulate(g.gain, &t, &y);
    if (g.simulated) {
      g.measure = measure_oscillation(t, y, t_step, options.oscillation);
    } else {
      g.measure.sustained = true;  // diverged: beyond the critical gain
    }
    result.trials.push_back(g);
    return g;
  };
  auto budget_left = [&] { return static_cast<int>(result.trials.size()) < options.max_simulations; };

  double lo = 0.0, hi = 0.0;  // magnitudes: lo does not oscillate, hi oscillates
  GainTrial at_hi;
  GainTrial first = trial(options.initial_gain);
  if (first.measure.sustained) {
    hi = options.initial_gain;
    at_hi = first;
    double k = options.initial_gain;
    while (budget_left()) {
      k *= 0.5;
      if (k < options.min_gain) {
        result.message = "the loop oscillates at every gain down to " + std::to_string(options.min_gain);
        return result;
      }
      const GainTrial g = trial(k);
      if (!g.measure.sustained) {
        lo = k;
        break;
      }
      hi = k;
      at_hi = g;
    }
  } else {
    lo = options.initial_gain;
    double k = options.initial_gain;
    while (budget_left()) {
      k *= 2.0;
      if (k > options.max_gain) {
        result.message = "no sustained oscillation up to gain " + std::to_string(options.max_gain);
        return result;
      }
      const GainTrial g = trial(k);
      if (g.measure.sustained) {
        hi = k;
        at_hi = g;
        break;
      }
      lo = k;
    }
  }
  if (!(lo > 0.0 && hi > 0.0)) {
    result.message = "simulation budget exhausted before the critical gain was bracketed";
    return result;
  }
  while ((hi - lo) > options.relative_tolerance * hi) {
    if (!budget_left()) {
      result.message = "simulation budget exhausted during bisection";
      return result;
    }
    const double mid = 0.5 * (lo + hi);
    const GainTrial g = trial(mid);
    if (g.measure.sustained) {
      hi = mid;
      at_hi = g;
    } else {
      lo = mid;
    }
  }
  result.found = true;
  result.critical_gain = options.gain_sign * hi;
  result.stable_gain = options.gain_sign * lo;
  result.recommended_gain = 0.5 * result.critical_gain;
  result.period = at_hi.measure.period;
  return result;
}

}  // namespace hydroid
