#pragma once
// Shared test support: evaluate a scalar-generic function with double and with ceres::Jet, check
// that values and derivatives are finite and that the Jet derivative agrees with a central finite
// difference. Every component test uses it (STYLE §13).
//
//   auto flow = [&](const auto* in, auto* out) { out[0] = orifice_flow(in[0], in[1], params); };
//   hydroid::testing::expect_derivatives_match<2>(flow, {1e5, 0.3}, {1e5, 1.0}, 1, "orifice");
//
// `scale[i]` is the typical magnitude of input i: the finite-difference step is 1e-6·scale[i], and
// the comparison is relative to the largest |derivative·scale| over all inputs of that output, so
// physically tiny and huge inputs (1e-12 m^5/(N s) leakage, 1e9 Pa bulk modulus) mix safely.

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace hydroid::testing {

template <int N, typename F>
void expect_derivatives_match(const F& f, const std::array<double, N>& x, const std::array<double, N>& scale,
                              int outputs, const std::string& what, double relative_tolerance = 1e-5) {
  using Jet = ceres::Jet<double, N>;
  std::array<Jet, N> xj;
  for (int i = 0; i < N; ++i) xj[i] = Jet(x[i], i);
  std::vector<Jet> yj(outputs);
  f(xj.data(), yj.data());

  std::vector<double> y(outputs);
  f(x.data(), y.data());

  for (int k = 0; k < outputs; ++k) {
    ASSERT_TRUE(std::isfinite(y[k])) << what << ": output " << k << " not finite";
    EXPECT_NEAR(yj[k].a, y[k], 1e-12 * (1.0 + std::abs(y[k]))) << what << ": Jet value differs from double";
    double reference = 0.0;
    std::array<double, N> fd{};
    for (int i = 0; i < N; ++i) {
      ASSERT_TRUE(std::isfinite(yj[k].v[i])) << what << ": derivative d" << k << "/d" << i << " not finite";
      std::array<double, N> xp = x, xm = x;
      const double h = 1e-6 * scale[i];
      xp[i] += h;
      xm[i] -= h;
      std::vector<double> yp(outputs), ym(outputs);
      f(xp.data(), yp.data());
      f(xm.data(), ym.data());
      fd[i] = (yp[k] - ym[k]) / (2.0 * h);
      reference = std::max(reference, std::abs(yj[k].v[i] * scale[i]));
    }
    reference = std::max(reference, 1e-300);
    for (int i = 0; i < N; ++i) {
      EXPECT_NEAR(yj[k].v[i] * scale[i], fd[i] * scale[i], relative_tolerance * reference)
          << what << ": d output " << k << " / d input " << i << " at x[" << i << "] = " << x[i];
    }
  }
}

}  // namespace hydroid::testing
