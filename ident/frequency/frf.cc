#include "ident/frequency/frf.h"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hydroid::frequency {
namespace {

constexpr double kPi = 3.14159265358979323846;
/// Lines whose input power is below this fraction of the largest are treated as not excited
/// (e.g. the empty lines of a sparse multisine) and left out: H there is round-off over round-off.
constexpr double kUnexcitedPowerFraction = 1e-14;
/// Shortest segment accepted (8 lines): anything shorter cannot resolve a response.
constexpr std::size_t kMinimumSegment = 16;
/// Effective noise bandwidth of the Hann window in lines (1.5 df; rectangular: 1 df).
constexpr double kHannNoiseBandwidth = 1.5;

std::vector<double> make_window(Window w, std::size_t n) {
  std::vector<double> v(n, 1.0);
  if (w == Window::hann) {
    // Periodic Hann (DFT-even): exactly 50 % overlap-add constant, the usual choice for Welch.
    for (std::size_t i = 0; i < n; ++i) v[i] = 0.5 - 0.5 * std::cos(2.0 * kPi * double(i) / double(n));
  }
  return v;
}

/// Welch's factor: variance of an average of n segments with step `step` relative to n
/// independent ones, 1 + 2 sum_k (1 - k/n) rho(k step)^2, rho the normalised window overlap.
double effective_averages(const std::vector<double>& window, std::size_t step, std::size_t n) {
  if (n <= 1) return double(n);
  double energy = 0.0;
  for (double w : window) energy += w * w;
  double factor = 1.0;
  for (std::size_t k = 1; k < n && k * step < window.size(); ++k) {
    double overlap = 0.0;
    for (std::size_t i = 0; i + k * step < window.size(); ++i) overlap += window[i] * window[i + k * step];
    const double rho = overlap / energy;
    factor += 2.0 * (1.0 - double(k) / double(n)) * rho * rho;
  }
  return double(n) / factor;
}

void remove_trend(std::vector<double>& x, bool linear) {
  const double n = double(x.size());
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= n;
  double slope = 0.0;
  if (linear && x.size() > 1) {
    const double centre = 0.5 * (n - 1.0);
    double sxy = 0.0, sxx = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double t = double(i) - centre;
      sxy += t * (x[i] - mean);
      sxx += t * t;
    }
    slope = sxy / sxx;
    for (std::size_t i = 0; i < x.size(); ++i) x[i] -= mean + slope * (double(i) - centre);
  } else {
    for (double& v : x) v -= mean;
  }
}

/// Averaged spectra of several channels: cross[i][j][k] = sum over segments of conj(X_i) X_j.
struct Spectra {
  bool ok = false;
  std::string reason;
  std::size_t segment_length = 0;
  std::size_t segments = 0;
  double effective_averages = 0.0;
  Window window = Window::hann;
  bool periodic = false;
  double overlap = 0.0;
  SegmentChoice choice;
  std::vector<std::vector<std::vector<std::complex<double>>>> cross;
};

std::size_t count_segments(std::size_t n, std::size_t length, std::size_t step) {
  return n < length ? 0 : (n - length) / step + 1;
}

double relative_error(double coherence, double averages) {
  // Bendat & Piersol eq. (9.90): eps[|H|] = sqrt(1 - γ²) / (|γ| sqrt(2 n_d)).
  const double g2 = std::clamp(coherence, 1e-300, 1.0);
  return std::sqrt(1.0 - g2) / (std::sqrt(g2) * std::sqrt(2.0 * averages));
}

/// Averages conj(X_i) X_j over the segments [first + k step, first + k step + length).
void accumulate_spectra(const std::vector<const std::vector<double>*>& channels, std::size_t length, std::size_t step,
                        std::size_t first, bool detrend, Spectra* out) {
  Spectra& s = *out;
  const std::size_t n = channels.front()->size();
  const std::size_t available = n - first;
  const std::size_t segments = count_segments(available, length, step);
  const std::vector<double> window = make_window(s.window, length);
  const std::size_t lines = length / 2 + 1;
  const std::size_t m = channels.size();
  s.cross.assign(m, std::vector<std::vector<std::complex<double>>>(m, std::vector<std::complex<double>>(lines)));

  Eigen::FFT<double> fft;
  std::vector<double> buffer(length);
  std::vector<std::vector<std::complex<double>>> spectra(m);
  for (std::size_t seg = 0; seg < segments; ++seg) {
    const std::size_t start = first + seg * step;
    for (std::size_t c = 0; c < m; ++c) {
      std::copy(channels[c]->begin() + long(start), channels[c]->begin() + long(start + length), buffer.begin());
      remove_trend(buffer, !s.periodic && detrend);
      for (std::size_t i = 0; i < length; ++i) buffer[i] *= window[i];
      fft.fwd(spectra[c], buffer);
    }
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = 0; j < m; ++j)
        for (std::size_t k = 0; k < lines; ++k) s.cross[i][j][k] += std::conj(spectra[i][k]) * spectra[j][k];
  }
  s.segment_length = length;
  s.segments = segments;
  s.effective_averages = s.periodic ? double(segments) : effective_averages(window, step, segments);
  s.ok = true;
}

std::size_t step_of(std::size_t length, double overlap) {
  return std::max<std::size_t>(1, std::size_t(std::llround(double(length) * (1.0 - overlap))));
}

/// Median γ² of the first and last channel over the lines in [lower, upper] Hz (-1 if none).
double median_coherence(const Spectra& s, double sample_period, double lower, double upper) {
  const std::size_t last = s.cross.size() - 1;
  const double df = 1.0 / (double(s.segment_length) * sample_period);
  std::vector<double> g2;
  for (std::size_t k = 1; k < s.segment_length / 2 + 1; ++k) {
    const double f = double(k) * df;
    if (f < lower || f > upper) continue;
    const double pxx = s.cross[0][0][k].real(), pyy = s.cross[last][last][k].real();
    if (pxx > 0.0 && pyy > 0.0) g2.push_back(std::min(1.0, std::norm(s.cross[0][last][k]) / (pxx * pyy)));
  }
  if (g2.empty()) return -1.0;
  std::nth_element(g2.begin(), g2.begin() + long(g2.size() / 2), g2.end());
  return g2[g2.size() / 2];
}

/// SegmentChoice's rules (frf.h). Returns 0 with `reason` set if the record is too short.
std::size_t automatic_segment(const std::vector<const std::vector<double>*>& channels, double sample_period,
                              const FrfOptions& o, SegmentChoice* choice, std::string* reason) {
  const std::size_t n = channels.front()->size();
  auto averages_of = [&](std::size_t l) {
    const std::size_t st = step_of(l, o.overlap);
    return effective_averages(make_window(o.window, l), st, count_segments(n, l, st));
  };
  // Longest power of two with at least `segments` segments and `averages` effective averages.
  auto longest = [&](std::size_t segments, double averages) {
    std::size_t length = 0;
    for (std::size_t l = kMinimumSegment; l <= n; l *= 2)
      if (count_segments(n, l, step_of(l, o.overlap)) >= segments && averages_of(l) >= averages) length = l;
    return length;
  };
  choice->automatic = true;
  const std::size_t pilot = longest(o.minimum_averages, 0.0);
  if (pilot == 0) {
    std::ostringstream m;
    m << "record of " << n << " samples is too short for " << o.minimum_averages << " averages of at least "
      << kMinimumSegment << " samples";
    *reason = m.str();
    return 0;
  }
  std::size_t length = pilot;
  choice->rule = "variance: the longest power of two with >= " + std::to_string(o.minimum_averages) + " segments";
  const bool has_band = o.band_lower > 0.0 || std::isfinite(o.band_upper);
  if (has_band) {
    Spectra p;
    p.window = o.window;
    accumulate_spectra(channels, pilot, step_of(pilot, o.overlap), 0, o.detrend, &p);
    choice->pilot_coherence = median_coherence(p, sample_period, o.band_lower, o.band_upper);
    if (choice->pilot_coherence > 0.0) {
      const double g2 = choice->pilot_coherence, eps = o.target_random_error;
      choice->wanted_averages = (1.0 - g2) / (2.0 * g2 * eps * eps);  // eq. (9.90) solved for n_d
      const std::size_t shorter = longest(o.minimum_averages, choice->wanted_averages);
      if (shorter > 0 && shorter < pilot) {
        length = shorter;
        std::ostringstream m;
        m << "variance: median coherence " << g2 << " over the band wants n_d >= " << choice->wanted_averages
          << " for eps <= " << eps;
        choice->rule = m.str();
      }
    }
  }
  choice->variance_length = length;
  if (o.band_lower > 0.0) {
    // df <= 9 f_low / lines_per_decade, df = 1/(L T).
    const double wanted = o.lines_per_decade / (9.0 * o.band_lower * sample_period);
    std::size_t l = kMinimumSegment;
    while (double(l) < wanted) l *= 2;
    choice->resolution_length = l;
    if (l > length) {
      const std::size_t two = longest(2, 0.0);
      std::ostringstream m;
      m << "resolution: >= " << o.lines_per_decade << " lines in " << o.band_lower << " .. " << 10.0 * o.band_lower
        << " Hz";
      if (l <= two) {
        length = l;
      } else if (two > length) {
        length = two;
        m << " wants " << l << " samples; the record holds 2 segments of " << two << " only";
      }
      m << " (the variance rule alone gives " << choice->variance_length << ")";
      choice->rule = m.str();
    }
  }
  return length;
}

Spectra averaged_spectra(const std::vector<const std::vector<double>*>& channels, double sample_period,
                         const FrfOptions& options) {
  Spectra s;
  const std::string invalid = options.Validate();
  if (!invalid.empty()) {
    s.reason = invalid;
    return s;
  }
  if (!(sample_period > 0.0) || !std::isfinite(sample_period)) {
    s.reason = "sample period must be positive and finite";
    return s;
  }
  const std::size_t n = channels.front()->size();
  for (const auto* c : channels) {
    if (c->size() != n) {
      s.reason = "input and output records differ in length";
      return s;
    }
    for (double v : *c) {
      if (!std::isfinite(v)) {
        s.reason = "record contains a non-finite value";
        return s;
      }
    }
  }

  std::size_t length = 0, step = 0, first = 0;
  SegmentChoice choice;
  if (options.period_samples > 0) {
    s.periodic = true;
    s.window = Window::rectangular;
    length = options.period_samples;
    step = length;
    first = options.skip_periods * length;
    const std::size_t available = n > first ? n - first : 0;
    if (count_segments(available, length, step) < 2) {
      std::ostringstream m;
      m << "periodic mode needs at least 2 whole periods of " << length << " samples after skipping "
        << options.skip_periods << "; the record has " << n << " samples";
      s.reason = m.str();
      return s;
    }
  } else {
    s.window = options.window;
    if (options.segment_length > 0) {
      length = options.segment_length;
    } else {
      length = automatic_segment(channels, sample_period, options, &choice, &s.reason);
      if (length == 0) return s;
    }
    step = step_of(length, options.overlap);
    if (count_segments(n, length, step) < 1) {
      std::ostringstream m;
      m << "segment length " << length << " exceeds the record (" << n << " samples)";
      s.reason = m.str();
      return s;
    }
  }
  accumulate_spectra(channels, length, step, first, options.detrend, &s);
  if (!choice.automatic) choice.rule = s.periodic ? "periodic: one period" : "given";
  choice.resolution = 1.0 / (double(length) * sample_period);
  // Bendat & Piersol eq. (8.141): peak bias -(1/3)(B_e/B_r)^2 = 1 % at B_r = B_e/sqrt(0.03).
  const double noise_bandwidth = (s.window == Window::hann ? kHannNoiseBandwidth : 1.0) * choice.resolution;
  choice.bias_bandwidth = noise_bandwidth / std::sqrt(0.03);
  if (options.band_lower > 0.0 || std::isfinite(options.band_upper))
    choice.median_coherence = median_coherence(s, sample_period, options.band_lower, options.band_upper);
  if (choice.median_coherence > 0.0) choice.random_error = relative_error(choice.median_coherence, s.effective_averages);
  s.choice = choice;
  s.overlap = s.periodic ? 0.0 : options.overlap;
  return s;
}


FrfEstimate from_spectra(const Spectra& s, double sample_period, std::size_t in, std::size_t out,
                         std::size_t reference) {
  FrfEstimate e;
  e.ok = false;
  e.segment_length = s.segment_length;
  e.segments = s.segments;
  e.sample_period = sample_period;
  e.window = s.window;
  e.periodic = s.periodic;
  e.overlap = s.overlap;
  e.choice = s.choice;
  if (!s.ok) {
    e.reason = s.reason;
    return e;
  }
  const std::size_t lines = s.segment_length / 2 + 1;
  const auto& p_ref = s.cross[reference][reference];
  double max_power = 0.0;
  for (std::size_t k = 1; k < lines; ++k) max_power = std::max(max_power, p_ref[k].real());
  if (!(max_power > 0.0)) {
    e.reason = "the input (reference) signal has no power above DC";
    return e;
  }
  const double df = 1.0 / (double(s.segment_length) * sample_period);
  const double nd = s.effective_averages;
  for (std::size_t k = 1; k < lines; ++k) {
    if (!(p_ref[k].real() > kUnexcitedPowerFraction * max_power)) continue;
    std::complex<double> h;
    double g2 = 0.0, eps = 0.0;
    if (reference == in) {
      const std::complex<double> puy = s.cross[in][out][k];
      const double puu = s.cross[in][in][k].real(), pyy = s.cross[out][out][k].real();
      h = puy / puu;
      g2 = pyy > 0.0 ? std::min(1.0, std::norm(puy) / (puu * pyy)) : 0.0;
      eps = relative_error(g2, nd);
    } else {
      const std::complex<double> prx = s.cross[reference][in][k], pry = s.cross[reference][out][k];
      if (std::norm(prx) == 0.0) continue;
      h = pry / prx;
      const double prr = s.cross[reference][reference][k].real();
      const double pxx = s.cross[in][in][k].real(), pyy = s.cross[out][out][k].real();
      const double g2x = pxx > 0.0 ? std::min(1.0, std::norm(prx) / (prr * pxx)) : 0.0;
      const double g2y = pyy > 0.0 ? std::min(1.0, std::norm(pry) / (prr * pyy)) : 0.0;
      const double ex = relative_error(g2x, nd), ey = relative_error(g2y, nd);
      eps = std::sqrt(ex * ex + ey * ey);
      g2 = 1.0 / (1.0 + 2.0 * nd * eps * eps);  // the γ² that gives eps in eq. (9.90)
    }
    e.frf.frequency.push_back(double(k) * df);
    e.frf.response.push_back(h);
    e.frf.coherence.push_back(g2);
    e.frf.relative_sigma.push_back(eps);
  }
  e.frf.averages = nd;
  e.ok = true;
  return e;
}

}  // namespace

const char* window_name(Window w) { return w == Window::hann ? "hann" : "rect"; }

std::string SegmentChoice::describe(std::size_t segments, double overlap, double effective_averages) const {
  std::ostringstream m;
  m.precision(4);
  m << (automatic ? "automatic segment (" + rule + ")" : "segment " + rule) << ": " << segments << " segments at "
    << 100.0 * overlap << " % overlap, n_d " << effective_averages << ", df " << resolution
    << " Hz; bias < 1 % for resonances wider than " << bias_bandwidth << " Hz (half power)";
  if (random_error >= 0.0)
    m << "; random error " << 100.0 * random_error << " % at the band's median coherence " << median_coherence;
  return m.str();
}

std::string FrfOptions::Validate() const {
  if (!(overlap >= 0.0 && overlap <= 0.95)) return "overlap must be in [0, 0.95]";
  if (segment_length != 0 && segment_length < kMinimumSegment) return "segment length must be at least 16 samples";
  if (minimum_averages < 1) return "minimum_averages must be at least 1";
  if (period_samples != 0 && period_samples < kMinimumSegment) return "period must be at least 16 samples";
  if (!(band_lower >= 0.0) || !(band_upper > band_lower)) return "band must satisfy 0 <= lower < upper";
  if (!(target_random_error > 0.0)) return "target random error must be > 0";
  if (!(lines_per_decade > 0.0)) return "lines per decade must be > 0";
  return {};
}

FrfEstimate estimate_frf(const std::vector<double>& u, const std::vector<double>& y, double sample_period,
                         const FrfOptions& options) {
  return from_spectra(averaged_spectra({&u, &y}, sample_period, options), sample_period, 0, 1, 0);
}

FrfEstimate estimate_frf_with_reference(const std::vector<double>& r, const std::vector<double>& x,
                                        const std::vector<double>& y, double sample_period,
                                        const FrfOptions& options) {
  return from_spectra(averaged_spectra({&r, &x, &y}, sample_period, options), sample_period, 1, 2, 0);
}

std::vector<double> unwrapped_phase_deg(const std::vector<std::complex<double>>& response) {
  std::vector<double> phase(response.size());
  double previous = 0.0;
  for (std::size_t k = 0; k < response.size(); ++k) {
    double p = std::arg(response[k]);
    if (k > 0) {
      while (p - previous > kPi) p -= 2.0 * kPi;
      while (p - previous < -kPi) p += 2.0 * kPi;
    }
    previous = p;
    phase[k] = p * 180.0 / kPi;
  }
  return phase;
}

}  // namespace hydroid::frequency
