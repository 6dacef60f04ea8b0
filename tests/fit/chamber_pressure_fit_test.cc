// Bulk modulus, cross-piston leakage Cl and cross-port bleed Cb from closed-chamber pressure data.
//
// Truth path: the pressure law of symmetric_cylinder.h (paper eqs. (1)-(6)) integrated by a separate
// fine-step RK4 (h = 10 us) on the ANALYTIC piston motion yc(t), yc_dot(t) (holds joined by smooth
// steps plus a small sine), ports blocked; the fit integrates with one 1 ms step per sample on the
// sampled, linearly interpolated y and v. Pressure transducers: 20 kPa noise, 1 kPa steps.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fit_test_support.h"
#include "ident/fit/fit_config.h"
#include "ident/fit/fit_engine.h"
#include "models/cylinder/symmetric_cylinder.h"

namespace hydroid::fit {
namespace {

using ::testing::HasSubstr;
using testing::add_signal;
using testing::make_experiment;

struct ChamberTruth {
  double B = 1.2e9, Cl = 1.5e-11, Cb = 4.0e-8, p0 = 1.0e7;
};

/// yc(t) = sum of smooth steps (tanh, 40 ms) of `levels` at `times` + 1e-4 sin(2 pi f t).
struct Motion {
  std::vector<double> times, levels;
  double f;
  double y(double t) const {
    double y = 1e-4 * std::sin(2 * M_PI * f * t);
    for (std::size_t j = 0; j < times.size(); ++j)
      y += (levels[j] - (j ? levels[j - 1] : 0.0)) * 0.5 * (1 + std::tanh((t - times[j]) / 0.04));
    return y;
  }
  double v(double t) const {
    double v = 1e-4 * 2 * M_PI * f * std::cos(2 * M_PI * f * t);
    for (std::size_t j = 0; j < times.size(); ++j) {
      const double c = std::cosh((t - times[j]) / 0.04);
      v += (levels[j] - (j ? levels[j - 1] : 0.0)) * 0.5 / (0.04 * c * c);
    }
    return v;
  }
};

Experiment chamber_experiment(const std::string& label, const ChamberTruth& truth, const Motion& m, unsigned seed) {
  SymmetricCylinderParams<double> p = symmetric_cylinder_defaults<double>();
  p.bulk_modulus = truth.B;
  p.leakage_coefficient = truth.Cl;
  p.bleed_coefficient = truth.Cb;
  const std::vector<double> time = testing::uniform_time(3.0, 1e-3);
  testing::Sensor s1(seed, 2e4, 1e3), s2(seed + 1, 2e4, 1e3);
  double p1 = truth.p0, p2 = truth.p0, t = 0.0;
  const double h = 1e-5;
  auto f = [&](double tt, double a, double b) {
    return cylinder_pressure_derivatives(0.0, 0.0, m.y(tt), m.v(tt), a, b, p);
  };
  std::vector<double> ys, vs, pa, pb;
  for (const double tk : time) {
    while (t < tk - 1e-12) {
      const auto k1 = f(t, p1, p2);
      const auto k2 = f(t + h / 2, p1 + h / 2 * k1[0], p2 + h / 2 * k1[1]);
      const auto k3 = f(t + h / 2, p1 + h / 2 * k2[0], p2 + h / 2 * k2[1]);
      const auto k4 = f(t + h, p1 + h * k3[0], p2 + h * k3[1]);
      p1 += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
      p2 += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
      t += h;
    }
    ys.push_back(m.y(tk));
    vs.push_back(m.v(tk));
    pa.push_back(s1(p1));
    pb.push_back(s2(p2));
  }
  Experiment e = make_experiment(label, time);
  add_signal(e, "y", ys);
  add_signal(e, "v", vs);
  add_signal(e, "pA", pa);
  add_signal(e, "pB", pb);
  return e;
}

const char* kConfig = R"({"model": "chamber_pressure", "options": {"cylinder": "symmetric", "flows": "closed"},
  "experiments": ["hold.csv"], "validation": ["hold2.csv"],
  "free": {"cylinder.bulk_modulus": {"start": 1.4e9}, "cylinder.leakage_coefficient": {"start": 1.0e-11},
           "cylinder.bleed_coefficient": {"start": 6.3e-8}, "cylinder.initial_pA": {"start": 1.0e7}, "cylinder.initial_pB": {"start": 1.0e7}},
  "signals": {"pA": {"sigma": 2e4}, "pB": {"sigma": 2e4}}})";

TEST(ChamberPressureFit, RecoversBulkModulusLeakageAndBleed) {
  const ChamberTruth truth;
  const Motion m1{{0.2, 1.0, 1.8, 2.4}, {2e-4, -1.5e-4, 1e-4, 0.0}, 12.0};
  const Motion m2{{0.3, 1.2, 2.0}, {-2e-4, 1.5e-4, 0.5e-4}, 8.0};
  const FitJob job = prepare_fit(parse_fit_config(kConfig, "chamber.json"), {chamber_experiment("hold.csv", truth, m1, 1)},
                                 {chamber_experiment("hold2.csv", truth, m2, 5)});
  const FitResult r = run_fit(job);
  testing::print_quality(job, r, "chamber_pressure");
  ASSERT_TRUE(r.success) << r.message;
  // 4 sigma, and percentages from what the 3 s hold data resolve (sigma(B) ~ 0.1 %, Cl, Cb a few %).
  testing::expect_recovered(job, r, "cylinder.bulk_modulus", truth.B, 4.0, 0.01);
  testing::expect_recovered(job, r, "cylinder.leakage_coefficient", truth.Cl, 4.0, 0.15);
  testing::expect_recovered(job, r, "cylinder.bleed_coefficient", truth.Cb, 4.0, 0.10);
  std::vector<double> theta = r.estimate;
  theta[job.index("cylinder.bulk_modulus")] = truth.B;
  theta[job.index("cylinder.leakage_coefficient")] = truth.Cl;
  theta[job.index("cylinder.bleed_coefficient")] = truth.Cb;
  theta[job.index("cylinder.initial_pA")] = truth.p0;
  theta[job.index("cylinder.initial_pB")] = truth.p0;
  EXPECT_LE(r.cost, evaluate_cost(job, theta));
  ASSERT_EQ(r.validation_quality.size(), 2u);
  // The validation pressures span ~2 MPa against 20 kPa noise, so ~95 % is the noise limit of fit %:
  // floor 90 %, and the residual RMS within 10 % of the sensor noise (nothing left but noise).
  for (const auto& q : r.validation_quality) {
    EXPECT_GT(q.fit_percent, 90.0) << q.signal;
    EXPECT_LT(q.rmse, 1.1 * 2e4) << q.signal;
  }
}

TEST(ChamberPressureFit, MeasuredFlowsMustBePresent) {
  const ChamberTruth truth;
  const Motion m{{0.2}, {1e-4}, 3.0};
  const std::string text = R"({"model": "chamber_pressure", "options": {"flows": "measured"},
    "experiments": ["hold.csv"], "free": {"cylinder.bulk_modulus": {}}, "signals": {"pA": {"sigma": 2e4}}})";
  try {
    prepare_fit(parse_fit_config(text, "c.json"), {chamber_experiment("hold.csv", truth, m, 1)}, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("lacks signal qA+qB"));
  }
}

}  // namespace
}  // namespace hydroid::fit
