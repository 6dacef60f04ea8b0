#include "ident/data/signal_filters.h"

#include <Eigen/Dense>
#include <algorithm>
#include <complex>
#include <stdexcept>
#include <string>

// liquid.h declares std::complex types when included from C++; <complex> must come first.
#include <liquid/liquid.h>

namespace hydroid {
namespace {

constexpr double pi = 3.14159265358979323846;
/// Edge transients are dropped once they decayed to this fraction of their start (ln(1e4) = 9.2 tau).
constexpr double transient_decay = 1e-4;

/// One causal pass, transposed direct form II, each section started in the steady state of x[0]
/// (unit DC gain: output = input = x[0], z1 = (1 - b0) x0, z2 = (b2 - a2) x0).
void filter_pass(const std::vector<SecondOrderSection>& sections, std::vector<double>& x) {
  if (x.empty()) return;
  for (const SecondOrderSection& s : sections) {
    const double x0 = x.front();
    double z1 = (1.0 - s.b0) * x0;
    double z2 = (s.b2 - s.a2) * x0;
    for (double& value : x) {
      const double in = value;
      const double out = s.b0 * in + z1;
      z1 = s.b1 * in - s.a1 * out + z2;
      z2 = s.b2 * in - s.a2 * out;
      value = out;
    }
  }
}

std::vector<double> five_point_derivative(const std::vector<double>& x, double step) {
  const std::size_t n = x.size();
  std::vector<double> out(n, 0.0);
  auto at = [&](std::ptrdiff_t i) {
    return x[static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(i, 0, static_cast<std::ptrdiff_t>(n) - 1))];
  };
  for (std::size_t k = 0; k < n; ++k) {
    const auto i = static_cast<std::ptrdiff_t>(k);
    out[k] = (at(i - 2) - 8.0 * at(i - 1) + 8.0 * at(i + 1) - at(i + 2)) / (12.0 * step);
  }
  return out;
}

}  // namespace

ZeroPhaseButterworth design_zero_phase_butterworth(int order, double cutoff, double sample_rate) {
  if (order < 1 || order > 8) {
    throw std::invalid_argument("Butterworth order must be 1..8, found " + std::to_string(order));
  }
  if (!(sample_rate > 0.0)) throw std::invalid_argument("the sample rate must be > 0");
  const double nyquist = sample_rate / 2.0;
  if (!(cutoff > 0.0) || !(cutoff < nyquist)) {
    throw std::invalid_argument("Butterworth cut-off must be > 0 and below the Nyquist frequency " +
                                std::to_string(nyquist) + " Hz, found " + std::to_string(cutoff) + " Hz");
  }
  // Single-pass cut-off that puts the forward-backward pair's -3 dB point at `cutoff`.
  const double warped = std::tan(pi * cutoff / sample_rate) / std::pow(std::sqrt(2.0) - 1.0, 1.0 / (2.0 * order));
  const double single = std::atan(warped) / pi;  // normalised to fs
  if (!(single < 0.49)) {
    throw std::invalid_argument("Butterworth cut-off " + std::to_string(cutoff) + " Hz is too close to the Nyquist "
                                "frequency " + std::to_string(nyquist) + " Hz (each pass would need " +
                                std::to_string(single * sample_rate) + " Hz); lower it");
  }

  // liquid-dsp gives the analog prototype poles (butter_azpkf, unit cut-off). Its digital design
  // (liquid_iirdes, bilinear_zpkf) runs in float, and a digital pole within 0.01 of z = 1 stored in
  // float moves |H| by up to 1e-4 near the cut-off; so the bilinear map z = (1 + w p) / (1 - w p),
  // w = tan(pi f1 / fs) (pre-warped), and the sections are computed here in double.
  std::vector<std::complex<float>> zeros(static_cast<std::size_t>(order)), poles(static_cast<std::size_t>(order));
  std::complex<float> gain;
  if (butter_azpkf(static_cast<unsigned>(order), zeros.data(), poles.data(), &gain) != LIQUID_OK) {
    throw std::invalid_argument("liquid-dsp refused the Butterworth prototype of order " + std::to_string(order));
  }

  ZeroPhaseButterworth filter;
  filter.order = order;
  filter.cutoff = cutoff;
  filter.sample_rate = sample_rate;
  filter.single_pass_cutoff = single * sample_rate;
  const double w = std::tan(pi * single);
  double slowest = 0.0;
  for (const std::complex<float>& pole : poles) {
    const std::complex<double> p(pole.real(), pole.imag());
    if (p.imag() < -1e-6) continue;  // the conjugate of a pole taken with its partner
    const std::complex<double> z = (1.0 + w * p) / (1.0 - w * p);
    SecondOrderSection s;
    if (p.imag() > 1e-6) {
      // (1 - z q)(1 - conj(z) q), q = z^-1; numerator g (1 + q)^2 with unit DC gain.
      s.a1 = -2.0 * z.real();
      s.a2 = std::norm(z);
      const double g = (1.0 + s.a1 + s.a2) / 4.0;
      s.b0 = g;
      s.b1 = 2.0 * g;
      s.b2 = g;
    } else {
      s.a1 = -z.real();
      const double g = (1.0 + s.a1) / 2.0;
      s.b0 = g;
      s.b1 = g;
    }
    slowest = std::max(slowest, std::abs(z));
    filter.sections.push_back(s);
  }
  const double tau = -1.0 / std::log(slowest);  // samples
  filter.transient_samples = static_cast<std::size_t>(std::ceil(-std::log(transient_decay) * tau));
  return filter;
}

double zero_phase_magnitude(const ZeroPhaseButterworth& filter, double frequency) {
  const std::complex<double> z1 = std::polar(1.0, -2.0 * pi * frequency / filter.sample_rate);  // z^-1
  std::complex<double> h = 1.0;
  for (const SecondOrderSection& s : filter.sections) {
    h *= (s.b0 + s.b1 * z1 + s.b2 * z1 * z1) / (1.0 + s.a1 * z1 + s.a2 * z1 * z1);
  }
  return std::norm(h);  // |H|^2: forward and backward pass
}

std::vector<double> filter_zero_phase(const ZeroPhaseButterworth& filter, const std::vector<double>& x) {
  if (x.size() < 2) return x;
  // Odd reflection about each edge sample (2 x0 - x[k]) continues value and slope, so the start-up
  // transient mostly decays inside the padding; the caller still drops transient_samples per end.
  const std::size_t pad = std::min(filter.transient_samples, x.size() - 1);
  std::vector<double> y;
  y.reserve(x.size() + 2 * pad);
  for (std::size_t k = pad; k >= 1; --k) y.push_back(2.0 * x.front() - x[k]);
  y.insert(y.end(), x.begin(), x.end());
  for (std::size_t k = 1; k <= pad; ++k) y.push_back(2.0 * x.back() - x[x.size() - 1 - k]);
  filter_pass(filter.sections, y);
  std::reverse(y.begin(), y.end());
  filter_pass(filter.sections, y);
  std::reverse(y.begin(), y.end());
  return std::vector<double>(y.begin() + static_cast<std::ptrdiff_t>(pad), y.end() - static_cast<std::ptrdiff_t>(pad));
}

std::vector<double> central_difference_derivative(const std::vector<double>& x, double step, int order) {
  if (order < 1) throw std::invalid_argument("derivative order must be >= 1, found " + std::to_string(order));
  std::vector<double> y = x;
  for (int k = 0; k < order; ++k) y = five_point_derivative(y, step);
  return y;
}

std::vector<double> savitzky_golay_weights(int window, int polynomial_order, int derivative, double step) {
  if (window < 3 || window % 2 == 0) {
    throw std::invalid_argument("Savitzky-Golay window must be odd and >= 3, found " + std::to_string(window));
  }
  if (polynomial_order < 0 || polynomial_order >= window) {
    throw std::invalid_argument("Savitzky-Golay polynomial order must be 0.." + std::to_string(window - 1) +
                                " (below the window " + std::to_string(window) + "), found " +
                                std::to_string(polynomial_order));
  }
  if (derivative < 0 || derivative > polynomial_order) {
    throw std::invalid_argument("Savitzky-Golay derivative order must be 0.." + std::to_string(polynomial_order) +
                                " (at most the polynomial order), found " + std::to_string(derivative));
  }
  // Least squares in u = j / m in [-1, 1] (well conditioned): x(u) ~ sum_q c_q u^q; the derivative
  // at the centre is d! c_d / (m h)^d.
  const int m = (window - 1) / 2;
  Eigen::MatrixXd design(window, polynomial_order + 1);
  for (int i = 0; i < window; ++i) {
    const double u = static_cast<double>(i - m) / m;
    for (int q = 0; q <= polynomial_order; ++q) design(i, q) = std::pow(u, q);
  }
  const Eigen::MatrixXd fit = design.colPivHouseholderQr().solve(Eigen::MatrixXd::Identity(window, window));
  double scale = 1.0;
  for (int q = 2; q <= derivative; ++q) scale *= q;
  scale /= std::pow(m * step, derivative);
  std::vector<double> weights(static_cast<std::size_t>(window));
  for (int i = 0; i < window; ++i) weights[static_cast<std::size_t>(i)] = scale * fit(derivative, i);
  return weights;
}

std::vector<double> apply_centred_fir(const std::vector<double>& weights, const std::vector<double>& x) {
  const auto n = static_cast<std::ptrdiff_t>(x.size());
  const auto m = static_cast<std::ptrdiff_t>(weights.size() / 2);
  std::vector<double> y(x.size(), 0.0);
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    double sum = 0.0;
    for (std::ptrdiff_t j = -m; j <= m; ++j) {
      sum += weights[static_cast<std::size_t>(j + m)] * x[static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(i + j, 0, n - 1))];
    }
    y[static_cast<std::size_t>(i)] = sum;
  }
  return y;
}

}  // namespace hydroid
