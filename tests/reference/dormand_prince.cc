#include "tests/reference/dormand_prince.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>

namespace hydroid::reference {
namespace {

// Dormand & Prince (1980), "A family of embedded Runge-Kutta formulae", J. Comp. Appl. Math. 6(1).
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
// 5th-order weights (also row 7 of a: first same as last).
constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
// b - b* (b* the embedded 4th-order weights 5179/57600, 0, 7571/16695, 393/640, -92097/339200,
// 187/2100, 1/40).
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
                 e7 = -1.0 / 40;

}  // namespace

DormandPrince::DormandPrince(RightHandSide rhs, std::vector<double> scales, AdaptiveOptions options)
    : rhs_(std::move(rhs)), scales_(std::move(scales)), options_(options), h_(options.initial_step) {
  for (double s : scales_)
    if (!(s > 0.0)) throw std::invalid_argument("DormandPrince: every state scale must be > 0");
  k_.assign(7, std::vector<double>(scales_.size()));
  stage_.resize(scales_.size());
  y5_.resize(scales_.size());
}

void DormandPrince::integrate(double t0, double t1, std::vector<double>& y, const StepObserver& observer) {
  const std::size_t n = scales_.size();
  if (y.size() != n) throw std::invalid_argument("DormandPrince: state size differs from the scales");
  if (!(t1 > t0)) return;
  double t = t0;
  rhs_(t, y.data(), k_[0].data());  // a new interval may start with a new held input: no FSAL across calls
  ++stats_.evaluations;
  bool rejected_last = false;
  long steps = 0;
  while (t < t1) {
    if (++steps > options_.max_steps)
      throw std::runtime_error("DormandPrince: more than max_steps steps at t = " + std::to_string(t));
    h_ = std::min(h_, options_.max_step);
    // Shorten the last step to land on t1; avoid leaving a sliver below 1e-3 of a step.
    const bool last = t + h_ >= t1 - 1e-3 * h_;
    const double h = last ? t1 - t : h_;
    auto stage = [&](double c, std::initializer_list<std::pair<int, double>> a, int into) {
      for (std::size_t i = 0; i < n; ++i) {
        double s = 0.0;
        for (const auto& [j, w] : a) s += w * k_[static_cast<std::size_t>(j)][i];
        stage_[i] = y[i] + h * s;
      }
      rhs_(t + c * h, stage_.data(), k_[static_cast<std::size_t>(into)].data());
      ++stats_.evaluations;
    };
    stage(c2, {{0, a21}}, 1);
    stage(c3, {{0, a31}, {1, a32}}, 2);
    stage(c4, {{0, a41}, {1, a42}, {2, a43}}, 3);
    stage(c5, {{0, a51}, {1, a52}, {2, a53}, {3, a54}}, 4);
    stage(1.0, {{0, a61}, {1, a62}, {2, a63}, {3, a64}, {4, a65}}, 5);
    for (std::size_t i = 0; i < n; ++i)
      y5_[i] = y[i] + h * (b1 * k_[0][i] + b3 * k_[2][i] + b4 * k_[3][i] + b5 * k_[4][i] + b6 * k_[5][i]);
    rhs_(t + h, y5_.data(), k_[6].data());
    ++stats_.evaluations;
    double sum = 0.0;
    bool finite = true;
    for (std::size_t i = 0; i < n; ++i) {
      const double e = h * (e1 * k_[0][i] + e3 * k_[2][i] + e4 * k_[3][i] + e5 * k_[4][i] + e6 * k_[5][i] +
                            e7 * k_[6][i]);
      const double tol = options_.rel_tolerance * (scales_[i] + std::max(std::abs(y[i]), std::abs(y5_[i])));
      const double r = e / tol;
      if (!std::isfinite(r)) finite = false;
      sum += r * r;
    }
    const double err = finite ? std::sqrt(sum / static_cast<double>(n)) : 1e300;
    if (err <= 1.0) {
      t = last ? t1 : t + h;
      y.swap(y5_);
      k_[0].swap(k_[6]);  // FSAL
      ++stats_.accepted;
      stats_.smallest_step = stats_.accepted == 1 ? h : std::min(stats_.smallest_step, h);
      stats_.largest_step = std::max(stats_.largest_step, h);
      if (observer) observer(t, y.data());
      // PI step control (Gustafsson 1991): steadier steps than err^(-1/5) alone where stability, not
      // accuracy, bounds the step (fewer rejections along a stiff node).
      const double e = std::max(err, 1e-10);
      double factor = options_.safety * std::pow(e, -0.7 / 5.0) * std::pow(previous_error_, 0.4 / 5.0);
      factor = std::min(options_.grow, std::max(options_.shrink, factor));
      previous_error_ = std::max(err, 1e-4);
      if (rejected_last) factor = std::min(factor, 1.0);
      // A shortened last step says nothing about the step the dynamics allow: keep h_.
      if (!last || h >= h_) h_ = h * factor;
      rejected_last = false;
    } else {
      ++stats_.rejected;
      const double factor = finite ? std::max(options_.shrink, options_.safety * std::pow(err, -0.2)) : options_.shrink;
      h_ = h * factor;
      rejected_last = true;
      if (h_ < options_.min_step)
        throw std::runtime_error("DormandPrince: step below min_step at t = " + std::to_string(t));
    }
  }
}

}  // namespace hydroid::reference
