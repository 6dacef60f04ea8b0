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
#include <limits>
#include <string>
#include <vector>

namespace hydroid {
struct Experiment;
}

namespace hydroid::frequency {

enum class Window { hann, rectangular };

/// "hann" / "rect" for messages and files.
const char* window_name(Window w);

/// Automatic segment length (FrfOptions::segment_length == 0, Welch mode), powers of two:
///   variance    the longest segment that still gives `minimum_averages` segments and, when a band
///               is given, enough effective averages n_d for the normalised random error
///               eps = sqrt(1 - γ²)/(|γ| sqrt(2 n_d)) (Bendat & Piersol eq. 9.90) to stay below
///               `target_random_error` at the band's median coherence γ² (from a pilot estimate with
///               the minimum_averages segment): n_d >= (1 - γ²)/(2 γ² eps²). Low coherence, more
///               averages, shorter segments.
///   resolution  when the band has a lower edge f_low > 0: at least `lines_per_decade` lines in
///               [f_low, 10 f_low], i.e. df <= 9 f_low / lines_per_decade. It wins over the variance
///               rule (lines that do not exist cannot be fitted) as long as the record still holds
///               2 segments; otherwise the longest 2-segment length is taken and the rule says so.
/// The trade is reported: the resolution bias of a resonance of half-power bandwidth B_r is about
/// -(1/3)(B_e/B_r)^2 at its peak (Bendat & Piersol eq. 8.141), B_e = 1.5 df for Hann (1 df rect),
/// so `bias_bandwidth` = B_e/sqrt(0.03) is the narrowest B_r = 2 zeta f_n biased by less than 1 %;
/// the variance is `random_error`, eps at the median coherence with the chosen n_d.
struct SegmentChoice {
  bool automatic = false;       ///< false: the length was given (or periodic mode)
  std::string rule;             ///< which rule set the length, in words
  std::size_t variance_length = 0;    ///< what the variance rule alone gives (0 = not applied)
  std::size_t resolution_length = 0;  ///< what the resolution rule asks for (0 = not applied)
  double pilot_coherence = -1.0;      ///< pilot's median γ² over the band, the rule's input (-1 = none)
  double median_coherence = -1.0;     ///< the estimate's median γ² over the band (-1 = not measured)
  double wanted_averages = 0.0;       ///< n_d the variance rule asks for
  double resolution = 0.0;            ///< df [Hz] of the chosen length
  double bias_bandwidth = 0.0;        ///< narrowest half-power bandwidth biased < 1 % [Hz]
  double random_error = -1.0;         ///< eps at the median coherence with the chosen n_d (-1 = unknown)

  /// One line for summaries and file comments.
  std::string describe(std::size_t segments, double overlap, double effective_averages) const;
};

struct FrfOptions {
  /// Samples per segment. 0 = automatic (SegmentChoice). Ignored in periodic mode.
  std::size_t segment_length = 0;
  /// Fraction of a segment shared with the next, in [0, 0.95]. Ignored in periodic mode.
  double overlap = 0.5;
  /// Taper applied to each segment (Welch mode). Periodic mode always uses rectangular.
  Window window = Window::hann;
  /// Remove a least-squares straight line from each segment (Welch mode); periodic mode removes
  /// the mean of each period only.
  bool detrend = true;
  /// Automatic segment length: at least this many segments (Welch mode).
  std::size_t minimum_averages = 8;
  /// Automatic segment length: the band the FRF is for [Hz] (0, inf = none: no coherence or
  /// resolution rule).
  double band_lower = 0.0;
  double band_upper = std::numeric_limits<double>::infinity();
  /// Automatic segment length: eps wanted at the band's median coherence (0.1: 10 % of |H|, 5.7°).
  double target_random_error = 0.1;
  /// Automatic segment length: lines wanted in the band's first decade [f_low, 10 f_low].
  double lines_per_decade = 5.0;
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
  double overlap = 0.0;            ///< Welch overlap used
  SegmentChoice choice;            ///< how the segment length was chosen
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
