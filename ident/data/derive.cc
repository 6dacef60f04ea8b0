#include "ident/data/derive.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "ident/core/number_text.h"
#include "ident/data/resample.h"
#include "ident/data/signal_filters.h"
#include "ident/data/units.h"

namespace hydroid {
namespace {

std::string signal_list(const Experiment& e) {
  std::string out = "t";
  for (const auto& s : e.signals) out += ", " + s.name;
  return out;
}

/// A derived signal before trimming: full length, the first/last `lost` samples not valid.
struct Valid {
  std::size_t start = 0;
  std::size_t end = 0;
};

std::string filter_text(const DerivativeFilter& f) {
  if (f.type == DerivativeFilterType::butterworth) {
    return "Butterworth order " + std::to_string(f.order) + " zero-phase (forward-backward), -3 dB at " +
           message_number(f.cutoff) + " Hz";
  }
  return "Savitzky-Golay window " + std::to_string(f.window) + " order " + std::to_string(f.order);
}

/// The operator of a derivative entry (filter, then differences) and the samples it loses per end.
struct DerivativeOperator {
  std::function<std::vector<double>(const std::vector<double>&)> apply;
  std::size_t lost = 0;
  std::size_t impulse_half_length = 0;
};

DerivativeOperator derivative_operator(const DeriveEntry& e, double sample_rate) {
  const double step = 1.0 / sample_rate;
  const int order = e.derivative_order;
  DerivativeOperator op;
  if (e.filter.type == DerivativeFilterType::butterworth) {
    ZeroPhaseButterworth filter;
    try {
      filter = design_zero_phase_butterworth(e.filter.order, e.filter.cutoff, sample_rate);
    } catch (const std::invalid_argument& error) {
      throw InputError(e.filter.cutoff_where, e.origin + ": derived signal '" + e.name + "': " + error.what() +
                                                  " (the data are sampled at " + message_number(sample_rate) + " Hz)");
    }
    op.lost = filter.transient_samples + central_difference_lost_per_order * static_cast<std::size_t>(order);
    op.impulse_half_length = 2 * op.lost + 8;
    op.apply = [filter, step, order](const std::vector<double>& x) {
      std::vector<double> y = filter_zero_phase(filter, x);
      return order > 0 ? central_difference_derivative(y, step, order) : y;
    };
  } else {
    const std::vector<double> weights = savitzky_golay_weights(e.filter.window, e.filter.order, order, step);
    op.lost = static_cast<std::size_t>(e.filter.window - 1) / 2;
    op.impulse_half_length = op.lost + 1;
    op.apply = [weights](const std::vector<double>& x) { return apply_centred_fir(weights, x); };
  }
  return op;
}

void derive_one(Experiment& experiment, const DeriveEntry& e, std::map<std::string, Valid>& valid) {
  if (const Signal* existing = experiment.find(e.name)) {
    throw InputError(e.where, e.origin + ": derived signal '" + e.name + "' exists already" +
                                  (existing->derivation.empty() ? " (column '" + existing->source_column + "')" : "") +
                                  "; give the derived signal another name or map the column away");
  }
  std::vector<const Signal*> operands;
  for (std::size_t i = 0; i < e.operands.size(); ++i) {
    const Signal* s = experiment.find(e.operands[i]);
    if (s == nullptr) {
      throw InputError(e.operand_where[i], e.origin + ": derived signal '" + e.name + "': unknown operand '" +
                                               e.operands[i] + "'; the signals (after column mapping) are: " +
                                               signal_list(experiment));
    }
    operands.push_back(s);
  }
  Signal out;
  out.name = e.name;
  out.hold_source = "derived from " + e.operands.front();
  Valid range;
  for (const Signal* s : operands) {
    range.start = std::max(range.start, valid[s->name].start);
    range.end = std::max(range.end, valid[s->name].end);
  }
  const Signal& x = *operands.front();

  if (e.kind == DeriveKind::gain) {
    const StandardSignal* standard = find_standard_signal(e.name);
    const UnitScale* unit = e.unit.empty() ? nullptr : find_unit(e.unit);
    const double scale = unit ? unit->factor : 1.0;
    out.si_unit = unit ? unit->si_unit : (standard ? standard->si_unit : "");
    out.values.resize(x.values.size());
    for (std::size_t i = 0; i < x.values.size(); ++i) out.values[i] = scale * (e.factor * x.values[i] + e.offset);
    out.noise_std = std::abs(scale * e.factor) * x.noise_std;
    // A gain renames a signal into a role (a command logged in volts becomes u): an operand that
    // only had its name's default hold gives the result its own name's default.
    out.hold = x.hold_source.rfind("default", 0) == 0 ? standard_input_hold(e.name) : x.hold;
    const std::string result_unit = e.unit.empty() ? (out.si_unit.empty() ? "SI" : out.si_unit) : e.unit;
    out.file_unit = e.unit;
    out.derivation = "gain: " + message_number(e.factor) + " " + result_unit + " per " +
                     (x.si_unit.empty() ? std::string("unit") : x.si_unit) + " of " + x.name +
                     (e.offset != 0.0 ? " + " + message_number(e.offset) + " " + result_unit : std::string());
  } else if (e.kind == DeriveKind::sum || e.kind == DeriveKind::difference) {
    out.si_unit = x.si_unit;
    for (std::size_t i = 1; i < operands.size(); ++i) {
      if (operands[i]->si_unit != x.si_unit) {
        throw InputError(e.operand_where[i], e.origin + ": derived signal '" + e.name + "': operands must share one SI unit, but " +
                                                 x.name + " is in " + (x.si_unit.empty() ? "an unknown unit" : x.si_unit) +
                                                 " and " + operands[i]->name + " in " +
                                                 (operands[i]->si_unit.empty() ? "an unknown unit" : operands[i]->si_unit) +
                                                 " (give the columns' units in \"units\")");
      }
    }
    out.values = x.values;
    const double sign = e.kind == DeriveKind::difference ? -1.0 : 1.0;
    double variance = 0.0;
    bool all_stated = true;
    bool all_held = true;
    std::string text = x.name;
    for (const Signal* s : operands) {
      variance += s->noise_std * s->noise_std;
      all_stated = all_stated && s->noise_std > 0.0;
      all_held = all_held && s->hold == InputHold::zero_order;
      if (s == &x) continue;
      for (std::size_t i = 0; i < out.values.size(); ++i) out.values[i] += sign * s->values[i];
      text += (sign > 0 ? " + " : " - ") + s->name;
    }
    out.noise_std = all_stated ? std::sqrt(variance) : 0.0;
    out.hold = all_held ? InputHold::zero_order : InputHold::linear;
    out.derivation = (e.kind == DeriveKind::sum ? "sum: " : "difference: ") + text;
  } else {
    if (!experiment.uniform_sampling) {
      throw InputError(e.where, e.origin + ": derived signal '" + e.name + "' differentiates " + x.name +
                                    ", which needs uniformly sampled data, but the time steps of " + experiment.path +
                                    " vary; add \"resample\": {\"tolerance\": 0.05} to put a jittered clock on a uniform grid");
    }
    const DerivativeOperator op = derivative_operator(e, 1.0 / experiment.sample_period);
    out.values = op.apply(x.values);
    out.si_unit = derivative_unit(x.si_unit, e.derivative_order);
    out.noise_std = x.noise_std * white_noise_gain(op.apply, op.impulse_half_length);
    out.hold = InputHold::linear;
    range.start += op.lost;
    range.end += op.lost;
    out.derivation = (e.derivative_order == 0 ? "filtered " + x.name
                                              : "derivative order " + std::to_string(e.derivative_order) + " of " + x.name) +
                     ", " + filter_text(e.filter) + ", delay 0, " + std::to_string(op.lost) + "+" +
                     std::to_string(op.lost) + " samples lost at the ends";
  }
  out.derivation += " (" + e.origin + ")";
  valid[out.name] = range;
  experiment.signals.push_back(std::move(out));
}

void trim(Experiment& experiment, std::size_t start, std::size_t end) {
  auto cut = [&](std::vector<double>& v) {
    v.erase(v.end() - static_cast<std::ptrdiff_t>(end), v.end());
    v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(start));
  };
  cut(experiment.time);
  for (Signal& s : experiment.signals) cut(s.values);
}

void derive_all(Experiment& experiment, const std::vector<DeriveEntry>& entries) {
  std::map<std::string, Valid> valid;
  Valid common;
  const DeriveEntry* widest = nullptr;
  for (const DeriveEntry& e : entries) {
    derive_one(experiment, e, valid);
    const Valid& v = valid[e.name];
    if (widest == nullptr || v.start + v.end > common.start + common.end) widest = &e;
    common.start = std::max(common.start, v.start);
    common.end = std::max(common.end, v.end);
  }
  const std::size_t n = experiment.size();
  if (common.start + common.end + 2 > n) {
    throw InputError(widest->where, widest->origin + ": the derived signals lose " + std::to_string(common.start) + "+" +
                                        std::to_string(common.end) + " samples at the ends, but " + experiment.path +
                                        " has only " + std::to_string(n) + "; use a shorter filter (higher cut-off, "
                                        "smaller window) or longer data");
  }
  if (common.start + common.end == 0) return;
  const double t_start = experiment.time[common.start];
  const double t_end = experiment.time[n - 1 - common.end];
  trim(experiment, common.start, common.end);
  ProcessingStep step;
  step.description = "derived signals: every signal trimmed to the range where all are valid, t = " + message_number(t_start) +
                     " .. " + message_number(t_end) + " s";
  step.dropped_start = common.start;
  step.dropped_end = common.end;
  experiment.processing.push_back(std::move(step));
}

void decimate(Experiment& experiment, int factor, const SourceLocation& where) {
  if (factor <= 1) return;
  if (!experiment.uniform_sampling) {
    throw InputError(where, "\"decimate\" needs uniformly sampled data, but the time steps of " + experiment.path +
                                " vary; add \"resample\": {\"tolerance\": 0.05}");
  }
  const double rate = 1.0 / experiment.sample_period;
  const double cutoff = decimation_cutoff_fraction * rate / (2.0 * factor);
  ZeroPhaseButterworth filter;
  try {
    filter = design_zero_phase_butterworth(decimation_filter_order, cutoff, rate);
  } catch (const std::invalid_argument& error) {
    throw InputError(where, std::string("\"decimate\": ") + error.what());
  }
  const std::size_t lost = filter.transient_samples;
  const std::size_t n = experiment.size();
  if (2 * lost + 2 * static_cast<std::size_t>(factor) > n) {
    throw InputError(where, "\"decimate\": " + std::to_string(factor) + " needs an anti-alias filter that loses " +
                                std::to_string(lost) + " samples at each end, but only " + std::to_string(n) +
                                " samples are left; decimate less or use longer data");
  }
  auto filtered = [&filter](const std::vector<double>& x) { return filter_zero_phase(filter, x); };
  const double noise_gain = white_noise_gain(filtered, 2 * lost + 8);
  std::vector<std::size_t> kept;
  for (std::size_t i = lost; i + lost < n; i += static_cast<std::size_t>(factor)) kept.push_back(i);
  auto pick = [&kept](const std::vector<double>& v) {
    std::vector<double> out;
    out.reserve(kept.size());
    for (std::size_t i : kept) out.push_back(v[i]);
    return out;
  };
  for (Signal& s : experiment.signals) {
    if (s.hold == InputHold::zero_order) {
      s.values = pick(s.values);
    } else {
      s.values = pick(filtered(s.values));
      s.noise_std *= noise_gain;
    }
  }
  const std::size_t dropped_end = n - 1 - kept.back();
  experiment.time = pick(experiment.time);
  experiment.sample_period *= factor;
  ProcessingStep step;
  step.description = "decimated by " + std::to_string(factor) + " to " + message_number(rate / factor) + " Hz (" +
                     std::to_string(experiment.size()) + " samples): anti-alias Butterworth order " +
                     std::to_string(decimation_filter_order) + " zero-phase, -3 dB at " + message_number(cutoff) + " Hz (" +
                     message_number(decimation_cutoff_fraction) + " of the new Nyquist " + message_number(rate / (2.0 * factor)) +
                     " Hz), noise std x " + message_number(noise_gain) + "; zero_order signals picked unfiltered";
  step.dropped_start = lost;
  step.dropped_end = dropped_end;
  experiment.processing.push_back(std::move(step));
}

}  // namespace

std::string derivative_unit(const std::string& si_unit, int order) {
  if (si_unit.empty() || order == 0) return si_unit;
  std::string base = si_unit;
  int power = order;
  const std::size_t slash = si_unit.rfind("/s");
  if (slash != std::string::npos && slash + 2 == si_unit.size()) {
    base = si_unit.substr(0, slash);
    power += 1;
  } else if (slash != std::string::npos && si_unit.compare(slash, 3, "/s^") == 0) {
    base = si_unit.substr(0, slash);
    power += std::stoi(si_unit.substr(slash + 3));
  }
  return base + "/s" + (power == 1 ? std::string() : "^" + std::to_string(power));
}

void apply_signal_processing(Experiment& experiment, const SignalProcessing& processing,
                             const std::function<SourceLocation(std::size_t)>& locate_row) {
  if (processing.resample) {
    resample_uniform(experiment, processing.resample_tolerance, processing.resample_where, locate_row);
  }
  if (!processing.derive.empty()) derive_all(experiment, processing.derive);
  decimate(experiment, processing.decimate, processing.decimate_where);
}

}  // namespace hydroid
