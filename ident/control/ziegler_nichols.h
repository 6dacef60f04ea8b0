#pragma once
// Ziegler–Nichols ultimate-gain tuning by simulation (report §"CONTROLLER TUNING": "The smallest gain
// for which the boom angle continues to oscillate is called the critical gain. 0.5 times of critical
// gain is optimal gain"; steps -50 deg -> -115 deg and back).
//
// Method:
//   1. A closed-loop step response y(t) is simulated for a trial P gain K (sign fixed by the plant:
//      negative for the boom, where u > 0 turns the arm in).
//   2. measure_oscillation() looks at the tail of the response (the last `tail_fraction` of the time
//      after the step): it removes the tail's mean and counts sign changes; the oscillation is
//      SUSTAINED if there are at least `min_crossings` of them and the half peak-to-peak amplitude in
//      the last third of the tail is at least `amplitude_threshold` and at least `min_ratio` times
//      the amplitude in the first third (not decaying).
//   3. find_critical_gain(): from `initial_gain`, the gain magnitude is doubled until the response
//      oscillates (or halved until it does not), then bisected until the bracket is narrower than
//      relative_tolerance; the critical gain is the upper end (the smallest gain found to oscillate),
//      the period the mean spacing of alternate crossings there, and the recommended P gain
//      0.5 K_crit (Ziegler–Nichols 1942 for a P controller).
//
// Assumption: oscillation is monotone in |K| (stable below K_crit, oscillating above). With friction
// and saturation the loop is nonlinear; K_crit is then the gain of the first visible limit cycle for
// that step size, as in the report's procedure, not the linear stability limit.
// Numerical outcomes are returned (ZieglerNicholsResult::found/message), never thrown.

#include <functional>
#include <string>
#include <vector>

namespace hydroid {

struct OscillationOptions {
  double tail_fraction = 0.5;         ///< part of the post-step time analysed (0, 1]
  int min_crossings = 4;              ///< sign changes of y - mean(y) in the tail for "oscillating"
  double amplitude_threshold = 0.0;   ///< [unit of y] smallest half peak-to-peak counted (> 0 required)
  double min_ratio = 0.8;             ///< late / early amplitude for "not decaying"

  std::string Validate() const;  ///< "" or the problem
};

struct OscillationMeasure {
  bool sustained = false;
  int crossings = 0;           ///< sign changes of y - mean in the tail
  double amplitude = 0.0;      ///< half peak-to-peak in the last third of the tail
  double early_amplitude = 0.0;///< half peak-to-peak in the first third of the tail
  double period = 0.0;         ///< [s] 2 x mean spacing of crossings (0 if < 2 crossings)
};

/// Measures the oscillation of y(t) after t_step (t strictly increasing, same size as y).
OscillationMeasure measure_oscillation(const std::vector<double>& t, const std::vector<double>& y, double t_step,
                                       const OscillationOptions& options);

struct ZieglerNicholsOptions {
  double initial_gain = 1.0;          ///< first trial gain magnitude (> 0)
  double gain_sign = 1.0;             ///< +1 or -1: sign of every trial gain
  double max_gain = 1e6;              ///< give up above this magnitude
  double min_gain = 1e-6;             ///< give up below this magnitude (oscillates at every gain)
  double relative_tolerance = 0.01;   ///< bracket width / upper end at which bisection stops
  int max_simulations = 80;
  OscillationOptions oscillation;

  std::string Validate() const;
};

struct GainTrial {
  double gain = 0.0;
  bool simulated = false;  ///< false: the simulation failed (diverged); counted as oscillating
  OscillationMeasure measure;
};

struct ZieglerNicholsResult {
  bool found = false;
  std::string message;             ///< empty when found; else why not
  double critical_gain = 0.0;      ///< signed
  double recommended_gain = 0.0;   ///< 0.5 critical_gain
  double period = 0.0;             ///< [s] oscillation period at critical_gain
  double stable_gain = 0.0;        ///< signed lower end of the final bracket
  std::vector<GainTrial> trials;   ///< every simulation, in order
};

/// Simulates the closed-loop step response for `gain`, writing sample times and the controlled
/// output; returns false if the simulation failed (it then counts as unstable/oscillating).
using StepResponse = std::function<bool(double gain, std::vector<double>* t, std::vector<double>* y)>;

/// The search of the header comment. `t_step` is the time of the reference step.
ZieglerNicholsResult find_critical_gain(const StepResponse& simulate, double t_step,
                                        const ZieglerNicholsOptions& options);

}  // namespace hydroid
