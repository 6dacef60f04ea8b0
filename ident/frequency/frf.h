#pragma once
// Frequency-response functions (FRFs) estimated from uniformly sampled time data, as used by the
// paper's frequency-domain identification (Plummer 2008, Sec. 4 and Appendix: x/u, ÿa/yc, yc/u
// measured with pink-noise excitation).
//
// Estimator: Welch-averaged H1 = P_uy / P_uu (conj(U)·Y averaged over windowed, linearly detrended,
// overlapping segments), ordinary coherence γ² = |P_uy|² / (P_uu P_yy), and the normalised random
// error of Bendat & Piersol (Random Data, 4th ed., eq. 9.90 and Table 9.6):
//     eps = sqrt(1 - γ²) / (|γ| sqrt(2 n_d))
// which is the 1σ relative error of |H| and the 1σ error of the phase in radians. n_d is the
// *effective* number of independent averages: overlapping segments are correlated, and Welch's
// variance formula is used to reduce the count (for Hann at 50 % overlap n_d ≈ n / 1.06).
// H1 is unbiased for noise on the output and biased low by 1/(1 + N_u/S_u) for noise on the input;
// estimate_frf_with_reference() avoids that (H = P_ry / P_rx with an uncorrupted reference r).
//
// Periodic mode (period_samples > 0): the record is cut into whole periods (the first
// `skip_periods` are discarded as transient), each transformed with a rectangular window and
// no detrending, and the spectra averaged synchronously. With a periodic input (multisine,
// periodic pink noise) and the period a whole number of samples this is free of leakage.

#include <complex>
#include <cstddef>
#include <string>
#include <vector>

namespace hydroid {
struct Experiment;
}

namespace hydroid::frequency {

enum class Window { hann, rectangular };

/// "hann" / "rect" for messages and files.
const char* window_name(Window w);

struct FrfOptions {
  /// Samples per segment. 0 = automatic: the largest power of two that still gives at least
  /// `minimum_averages` segments at the chosen overlap. Ignored in periodic mode.
  std::size_t segment_length = 0;
  /// Fraction of a segment shared with the next, in [0, 0.95]. Ignored in periodic mode.
  double overlap = 0.5;
  /// Taper applied to each segment (Welch mode). Periodic mode always uses rectangular.
  Window window = Window::hann;
  /// Remove a least-squares straight line from each segment (Welch mode); periodic mode removes
  /// the mean of each period only.
  bool detrend = true;
  /// Automatic segment length aims at this many averages (Welch mode).
  std::size_t minimum_averages = 8;
  /// > 0: periodic mode with this period in samples.
  std::size_t period_samples = 0;
  /// Periodic mode: leading periods dropped (transient of the system).
  std::size_t skip_periods = 1;

  /// Empty string if valid, else what is wrong (names the option).
  std::string Validate() const;
};

/// A measured or estimated FRF on frequencies f > 0.
struct Frf {
  std::vector<double> frequency;               ///< f [Hz], strictly increasing, > 0
  std::vector<std::complex<double>> response;  ///< H(j 2 pi f) [output unit / input unit]
  std::vector<double> coherence;               ///< γ² in [0, 1] per line; empty if unknown
  /// 1σ normalised random error eps per line (relative error of |H|, phase error in rad); empty if
  /// unknown (fits then derive a relative weight from the coherence alone).
  std::vector<double> relative_sigma;
  double averages = 0.0;  ///< effective number of averages n_d; 0 if unknown

  std::size_t size() const { return frequency.size(); }
};

/// An estimate with how it was made. ok == false: `reason` says why; the data fields are empty.
struct FrfEstimate {
  bool ok = false;
  std::string reason;
  Frf frf;
  std::size_t segment_length = 0;  ///< samples per segment (or period)
  std::size_t segments = 0;        ///< segments (or periods) averaged
  double sample_period = 0.0;      ///< [s]
  Window window = Window::hann;
  bool periodic = false;
};

/// H1 estimate of y/u from samples taken every `sample_period` seconds. Lines k = 1 .. L/2
/// (DC excluded). A numerical problem (record too short, zero input power) is a returned status.
FrfEstimate estimate_frf(const std::vector<double>& u, const std::vector<double>& y, double sample_period,
                         const FrfOptions& options = {});

/// H = P_ry / P_rx: the FRF y/x when x is itself a noisy measurement and r (e.g. the command
/// signal) is not. `coherence` is reported as the γ² that gives the combined error
/// eps² = eps_rx² + eps_ry² (an upper bound that ignores their correlation).
FrfEstimate estimate_frf_with_reference(const std::vector<double>& r, const std::vector<double>& x,
                                        const std::vector<double>& y, double sample_period,
                                        const FrfOptions& options = {});

/// estimate_frf on the named signals of an experiment. Throws InputError (from the experiment)
/// if a signal is missing or the sampling is not uniform.
FrfEstimate estimate_frf(const Experiment& experiment, const std::string& input, const std::string& output,
                         const FrfOptions& options = {});

/// Phase in degrees, unwrapped along frequency (starts in (-180, 180]).
std::vector<double> unwrapped_phase_deg(const std::vector<std::complex<double>>& response);

}  // namespace hydroid::frequency
