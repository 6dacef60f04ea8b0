#pragma once
// Input signals for generated experiments (valve commands u, supply pressure pS, references
// theta_ref, forces F, ...). Every signal is a pure function of time (and, for noise, of a seed):
// evaluated on any grid it gives the same values at the same times. SI units throughout.
//
// Types (the "type" of an input in a generate spec; docs-draft/simulation.md has the JSON):
//   constant    value
//   step        initial -> final at `time`
//   stair       levels[i] on [start + i dwell, start + (i+1) dwell); levels[0] before, last level after
//   sine        offset + amplitude sin(2 pi frequency t + phase)
//   chirp       offset + amplitude sin(phi(tau)), tau = t - start in [0, duration], sweeping f_start ->
//               f_end; linear: phi = 2 pi (f0 tau + (f1 - f0) tau^2 / (2 T)); logarithmic (f1/f0 = k):
//               phi = 2 pi f0 T (k^(tau/T) - 1) / ln k. offset outside the sweep.
//   multisine   equal-amplitude harmonics k / period inside [f_min, f_max] with Schroeder phases
//               phi_k = -pi k (k - 1) / K (low crest factor), scaled so the peak over the grid is
//               `amplitude`.
//   pink_noise  band-limited pink noise: harmonics of 1 / period inside [f_min, f_max] with amplitude
//               ~ 1/sqrt(f) (power ~ 1/f) and phases uniform from the seeded stream; periodic in
//               `period`, exactly band-limited, scaled to an RMS of `amplitude` (analytically:
//               rms^2 = sum a_k^2 / 2, independent of the grid).
//   reference   a closed-loop reference (e.g. theta_ref): levels like stair, each change a smooth
//               raised-cosine transition of `ramp` seconds (continuous slope, no step into a
//               controller).
//   sum         the sum of `terms`.
// Every type takes `offset` (added; for constant/step/stair/reference it shifts the levels). Every type takes `limits` [lo, hi]: clamp after evaluation (e.g. u in [-1, 1]).

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hydroid {

enum class SignalType { constant, step, stair, sine, chirp, multisine, pink_noise, reference, sum };

/// "constant", "step", ... ; and back (nullopt if unknown).
const char* signal_type_name(SignalType type);
std::optional<SignalType> signal_type_from_name(const std::string& name);
/// "constant, step, stair, ..." for messages.
std::string signal_type_names();

struct SignalSpec {
  SignalType type = SignalType::constant;
  double value = 0.0;       ///< constant
  double initial = 0.0;     ///< step: before `time`
  double final_value = 0.0; ///< step: from `time` on ("final" in JSON)
  double time = 0.0;        ///< step time [s]
  std::vector<double> levels;  ///< stair, reference
  double dwell = 0.0;       ///< stair, reference: time per level [s], > 0
  double ramp = 0.0;        ///< reference: transition time [s], 0 <= ramp <= dwell
  double start = 0.0;       ///< stair, reference, chirp: start time [s]
  double amplitude = 0.0;   ///< sine, chirp, multisine (peak), pink_noise (rms)
  double frequency = 0.0;   ///< sine [Hz]
  double phase = 0.0;       ///< sine [rad]
  double f_start = 0.0;     ///< chirp [Hz], > 0
  double f_end = 0.0;       ///< chirp [Hz], > 0
  bool logarithmic = false; ///< chirp: "sweep": "linear" (default) | "logarithmic"
  double duration = 0.0;    ///< chirp sweep time [s]; 0 = to the end of the experiment
  double f_min = 0.0;       ///< multisine, pink_noise [Hz]
  double f_max = 0.0;       ///< multisine, pink_noise [Hz]
  double period = 0.0;      ///< multisine, pink_noise [s]; 0 = the experiment's duration
  double offset = 0.0;      ///< added to every type
  std::optional<std::pair<double, double>> limits;  ///< clamp [lo, hi]
  std::vector<SignalSpec> terms;  ///< sum

  /// "" when usable for an experiment of `duration` seconds, else the problem (e.g. "chirp:
  /// f_end must be > 0"). Harmonic counts are limited to 100000.
  std::string Validate(double experiment_duration) const;
};

/// Values at `time` (any increasing grid) for an experiment lasting `experiment_duration`
/// seconds. `seed` feeds pink_noise (terms of a sum use stream_seed(seed, "term<i>")).
std::vector<double> generate_signal(const SignalSpec& spec, const std::vector<double>& time,
                                    double experiment_duration, std::uint64_t seed);

}  // namespace hydroid
