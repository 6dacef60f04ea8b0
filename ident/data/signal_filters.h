#pragma once
// Zero-phase filters for signals derived from recorded data (ident/data/derive.h) and for
// decimation: a Butterworth low-pass run forward and backward, central-difference derivatives, and
// Savitzky-Golay smoothing/differentiation. All work on uniformly sampled data, full length in and
// out; the first and last `lost_per_end` output samples are not valid (edge transients or a stencil
// reaching past the data) and are dropped by the caller, never extrapolated.
//
// Butterworth (analog prototype poles from liquid-dsp's butter_azpkf; the pre-warped bilinear
// transform in double here, because liquid's digital design runs in float, see the .cc):
//   one pass      |H(f)|^2 = 1 / (1 + (tan(pi f/fs) / tan(pi f1/fs))^(2n))
//   forward-back  |H_zp(f)| = |H(f)|^2, phase exactly zero (delay 0), effective order 2n.
// Squaring would put the pair's -3 dB point below f1, at f1 (sqrt(2) - 1)^(1/(2n)) (prewarped);
// the design corrects for it:
//   tan(pi f1/fs) = tan(pi fc/fs) / (sqrt(2) - 1)^(1/(2n)),
// so the forward-backward pair is at exactly 1/sqrt(2) (-3 dB) at the given cut-off fc.

#include <cmath>
#include <cstddef>
#include <vector>

namespace hydroid {

/// One second-order section y = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2) x; a first-order
/// section has b2 = a2 = 0.
struct SecondOrderSection {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0;
  double a1 = 0.0, a2 = 0.0;
};

struct ZeroPhaseButterworth {
  int order = 0;                ///< n of one pass (1..8); the forward-backward pair has order 2n
  double cutoff = 0.0;          ///< fc [Hz]: the pair's -3 dB point
  double sample_rate = 0.0;     ///< fs [Hz]
  double single_pass_cutoff = 0.0;  ///< f1 [Hz] of each pass (above fc, see the header comment)
  std::vector<SecondOrderSection> sections;  ///< unit DC gain each
  /// Samples dropped at each end: the edge transient, ceil(ln(1e4) * tau) with tau = -1/ln|p|max
  /// the time constant of the slowest pole in samples (decayed to 1e-4 of its start).
  std::size_t transient_samples = 0;
};

/// Designs the zero-phase Butterworth low-pass. Throws std::invalid_argument (the caller locates it)
/// for an order outside 1..8 or a cut-off that is not below the Nyquist frequency after correction.
ZeroPhaseButterworth design_zero_phase_butterworth(int order, double cutoff, double sample_rate);

/// |H_zp(f)| of the designed pair, evaluated from its sections (not the analytic formula).
double zero_phase_magnitude(const ZeroPhaseButterworth& filter, double frequency);

/// Filters forward then backward over the data padded by an odd reflection (value and slope
/// continued) of transient_samples at each end, each pass started in the steady state of its first
/// sample. The first and last transient_samples of the result are still not valid.
std::vector<double> filter_zero_phase(const ZeroPhaseButterworth& filter, const std::vector<double>& x);

/// Derivative of order k (>= 1) by k repeated five-point central differences
///   x'(i) = (x[i-2] - 8 x[i-1] + 8 x[i+1] - x[i+2]) / (12 h),
/// response (8 sin(w h) - sin(2 w h)) / (6 h) = w (1 - (w h)^4 / 30 + ...) per order: relative error
/// about k (w h)^4 / 30 at angular frequency w. Loses 2 k samples at each end.
std::vector<double> central_difference_derivative(const std::vector<double>& x, double step, int order);
constexpr std::size_t central_difference_lost_per_order = 2;

/// Savitzky-Golay weights c_j, j = -m..m (window = 2m + 1), for the `derivative`-th derivative at
/// the window centre of the least-squares polynomial of `polynomial_order` through the window, for
/// sample step `step`: y(i) = sum_j c_j x[i+j]. Exact for polynomials up to polynomial_order.
/// Throws std::invalid_argument for an even or too small window, polynomial_order >= window or
/// derivative > polynomial_order.
std::vector<double> savitzky_golay_weights(int window, int polynomial_order, int derivative, double step);

/// y(i) = sum_j w_j x[i - m + j] for a centred FIR of odd length 2m + 1; the m samples at each end
/// use the edge value for the samples past the data (not valid; dropped by the caller).
std::vector<double> apply_centred_fir(const std::vector<double>& weights, const std::vector<double>& x);

/// sqrt(sum h_k^2) of a linear, time-invariant operator: the factor by which it scales the standard
/// deviation of white noise. Measured by applying `op` to a unit impulse in the middle of
/// 2 half_length + 1 zeros (half_length must exceed the operator's impulse response).
template <typename Operator>
double white_noise_gain(const Operator& op, std::size_t half_length) {
  std::vector<double> impulse(2 * half_length + 1, 0.0);
  impulse[half_length] = 1.0;
  double sum = 0.0;
  for (double h : op(impulse)) sum += h * h;
  return std::sqrt(sum);
}

}  // namespace hydroid
