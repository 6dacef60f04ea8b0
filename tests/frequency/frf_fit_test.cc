// Recovery of the appendix parameters from FRFs estimated on time-domain data: pink-noise command
// to the LINEAR actuator of the appendix (state-space model from the component equations,
// actuator_simulation.h; parameters in the range of Table 2), sensor noise on every measured
// channel, Welch FRFs, then (a) valve, (b) mechanical, (c) hydraulic fits with (d) refinement.
// Prints a table of true, estimated and relative error and records each error as a property.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <string>

#include "ident/frequency/frf.h"
#include "ident/frequency/frf_io.h"
#include "ident/frequency/frf_fit.h"
#include "tests/frequency/actuator_simulation.h"

namespace hydroid {
namespace {

using frequency::FitOptions;
using frequency::Frf;

constexpr double kSamplePeriod = 1.0 / 4096.0;
constexpr int kOversample = 8;

struct Measured {
  Frf valve;      ///< x/u
  Frf mechanics;  ///< ÿa/yc (with u as reference)
  Frf actuator;   ///< yc/u
};

/// 64 s of pink noise (0.5-400 Hz, rms 0.1 of full command) into the linear actuator.
/// Sensor noise (white, 1σ): spool position 1e-3 (0.1 % of full stroke), LVDT 5 µm,
/// piston accelerometer 0.02 m/s^2. Segments of 8192 samples (0.5 Hz lines), 63 averages.
const Measured& measured() {
  static const Measured m = [] {
    const auto truth = testing::table2_truth();
    const std::size_t n = std::size_t(1) << 18;
    const std::vector<double> u_half =
        testing::pink_noise(2 * kOversample * n, kSamplePeriod / (2 * kOversample), 0.5, 400.0, 0.1, 2008);
    auto rec = testing::simulate_actuator(truth, u_half, kSamplePeriod, kOversample);
    testing::add_noise(rec.x, 1e-3, 1);
    testing::add_noise(rec.yc, 5e-6, 2);
    testing::add_noise(rec.accel, 0.02, 3);
    frequency::FrfOptions o;
    o.segment_length = 8192;
    Measured out;
    auto check = [](const frequency::FrfEstimate& e) {
      if (!e.ok) throw std::runtime_error(e.reason);
      return e.frf;
    };
    out.valve = check(frequency::estimate_frf(rec.u, rec.x, kSamplePeriod, o));
    out.actuator = check(frequency::estimate_frf(rec.u, rec.yc, kSamplePeriod, o));
    // yc is itself measured with noise; H1 with yc as input would be biased low where the LVDT
    // noise matters, so ÿa/yc is formed with the command u as reference (P_u,ÿa / P_u,yc).
    out.mechanics = check(frequency::estimate_frf_with_reference(rec.u, rec.yc, rec.accel, kSamplePeriod, o));
    return out;
  }();
  return m;
}

FitOptions band() {
  FitOptions o;
  o.minimum_frequency = 1.0;    // the paper's plots span 1-100+ Hz
  o.maximum_frequency = 200.0;
  o.minimum_coherence = 0.5;
  return o;
}

struct Row {
  std::string name;
  double truth, estimate, tolerance;
};

void report(const std::vector<Row>& rows, const std::string& title) {
  std::printf("\n%s\n  %-22s %14s %14s %10s %10s\n", title.c_str(), "parameter", "true", "estimated", "rel.err",
              "tolerance");
  for (const auto& r : rows) {
    const double rel = (r.estimate - r.truth) / r.truth;
    std::printf("  %-22s %14.6g %14.6g %9.3f%% %9.1f%%\n", r.name.c_str(), r.truth, r.estimate, 100.0 * rel,
                100.0 * r.tolerance);
    ::testing::Test::RecordProperty(r.name + "_rel_err_ppm", int(std::lround(1e6 * rel)));
    EXPECT_LT(std::abs(rel), r.tolerance) << r.name << ": true " << r.truth << ", estimated " << r.estimate;
  }
}

TEST(FrfFit, ValveRecovered) {
  const auto truth = testing::table2_truth();
  const auto fit = frequency::fit_valve(measured().valve, band());
  ASSERT_TRUE(fit.ok) << fit.reason;
  // Tolerances: the x/u lines have coherence > 0.99 up to 200 Hz, sigma ~ 0.2 % per line over ~400
  // lines, so the statistical error of each refined parameter is ~0.02 %; 0.5 % covers the Hann
  // window's leakage bias (smooth V(s): < 0.1 %) with margin. The scan answer (equation error,
  // before refinement) is held to 2-3 %.
  report({{"valve_wnv_scan", truth.valve.natural_frequency, fit.scan.natural_frequency, 0.02},
          {"valve_zeta_scan", truth.valve.damping_ratio, fit.scan.damping_ratio, 0.03},
          {"valve_delay_scan", truth.valve.delay, fit.scan.delay, 0.03},
          {"valve_wnv", truth.valve.natural_frequency, fit.refined.natural_frequency, 0.005},
          {"valve_zeta", truth.valve.damping_ratio, fit.refined.damping_ratio, 0.005},
          {"valve_delay", truth.valve.delay, fit.refined.delay, 0.005}},
         "valve V(s), eq. (17)");
  EXPECT_LE(fit.refined_cost, fit.scan_cost * (1.0 + 1e-12));
  std::printf("  model vs measured: rms %.4f dB (max %.4f), rms %.4f deg (max %.4f) over %zu lines\n",
              fit.refined_error.rms_magnitude_db, fit.refined_error.max_magnitude_db, fit.refined_error.rms_phase_deg,
              fit.refined_error.max_phase_deg, fit.refined_error.lines);
  EXPECT_LT(fit.refined_error.rms_magnitude_db, 0.1);
  EXPECT_LT(fit.refined_error.rms_phase_deg, 0.5);
  // The refined values' own 1σ (ceres::Covariance of the chi-square) explains their errors.
  std::printf("  refined 1-sigma: wnv %.3g%%, zeta %.3g%%, D %.3g%%\n",
              100 * fit.refined_sigma.natural_frequency / truth.valve.natural_frequency,
              100 * fit.refined_sigma.damping_ratio / truth.valve.damping_ratio,
              100 * fit.refined_sigma.delay / truth.valve.delay);
  ASSERT_GT(fit.refined_sigma.natural_frequency, 0.0);
  EXPECT_LT(std::abs(fit.refined.natural_frequency - truth.valve.natural_frequency), 5.0 * fit.refined_sigma.natural_frequency);
  EXPECT_LT(std::abs(fit.refined.damping_ratio - truth.valve.damping_ratio), 5.0 * fit.refined_sigma.damping_ratio);
  EXPECT_LT(std::abs(fit.refined.delay - truth.valve.delay), 5.0 * fit.refined_sigma.delay);
}

TEST(FrfFit, MechanicalRecovered) {
  const auto m = testing::table2_truth().mechanics;
  const auto k = linear::mechanical_coefficients(m);
  const auto fit = frequency::fit_mechanical(measured().mechanics, m.table_mass, band());
  ASSERT_TRUE(fit.ok) << fit.reason;
  // Tolerances: the weighted LS's own 1σ is 0.06 % (a), 0.22 % (b), 0.025 % (c), asserted below
  // to explain the errors; the table allows ~10σ for the stiffnesses (1 %) and the damping (3 %),
  // whose resonance peaks also carry the Hann window's leakage bias (0.5 Hz lines against a
  // 94 Hz anti-resonance of ~9 Hz half-power width). Cm_linear follows from b/c and Km via (A12),
  // which the truth satisfies: 5 %. The refinement fits Cm freely, and Cm is weakly identifiable
  // (paper, after A12: "the dynamic behavior is not very sensitive to Cm"): only its order of
  // magnitude is asserted (100 %).
  report({{"a", k.a, fit.coefficients.a, 0.01},
          {"b", k.b, fit.coefficients.b, 0.03},
          {"c", k.c, fit.coefficients.c, 0.01},
          {"Km_linear", m.mount_stiffness, fit.linear.mount_stiffness, 0.01},
          {"Kp_linear", m.pushrod_stiffness, fit.linear.pushrod_stiffness, 0.01},
          {"Cp_linear", m.pushrod_damping, fit.linear.pushrod_damping, 0.03},
          {"Cm_linear", m.mount_damping, fit.linear.mount_damping, 0.05},
          {"Km", m.mount_stiffness, fit.refined.mount_stiffness, 0.01},
          {"Kp", m.pushrod_stiffness, fit.refined.pushrod_stiffness, 0.01},
          {"Cp", m.pushrod_damping, fit.refined.pushrod_damping, 0.03},
          // Cm weakly identifiable (paper, after A12): only the order of magnitude is asserted.
          {"Cm", m.mount_damping, fit.refined.mount_damping, 1.0}},
         "mechanics, eqs. (A11)-(A15)");
  EXPECT_LE(fit.refined_cost, fit.linear_cost * (1.0 + 1e-12));
  std::printf("  model vs measured: rms %.4f dB (max %.4f), rms %.4f deg (max %.4f) over %zu lines\n",
              fit.refined_error.rms_magnitude_db, fit.refined_error.max_magnitude_db, fit.refined_error.rms_phase_deg,
              fit.refined_error.max_phase_deg, fit.refined_error.lines);
  std::printf("  LS 1-sigma: a %.3g%%, b %.3g%%, c %.3g%%\n", 100 * fit.coefficient_sigma.a / k.a,
              100 * fit.coefficient_sigma.b / k.b, 100 * fit.coefficient_sigma.c / k.c);
  // The weighted LS's own 1σ must explain the errors (|error| < 5σ), i.e. the coherence weighting
  // is a calibrated noise model and not just a heuristic.
  EXPECT_LT(std::abs(fit.coefficients.a - k.a), 5.0 * fit.coefficient_sigma.a);
  EXPECT_LT(std::abs(fit.coefficients.b - k.b), 5.0 * fit.coefficient_sigma.b);
  EXPECT_LT(std::abs(fit.coefficients.c - k.c), 5.0 * fit.coefficient_sigma.c);
  // Weak identifiability of Cm, quantified: its relative 1σ from the refinement's covariance is
  // the largest of the four: > 10x that of the stiffnesses and > 2x that of Cp (observed with
  // this noise: Cm 0.68 %, Cp 0.25 %, Km 0.05 %, Kp 0.03 %).
  const auto& sd = fit.refined_sigma;
  std::printf("  refined 1-sigma: Km %.3g%%, Cm %.3g%%, Kp %.3g%%, Cp %.3g%%\n", 100 * sd.mount_stiffness / m.mount_stiffness,
              100 * sd.mount_damping / m.mount_damping, 100 * sd.pushrod_stiffness / m.pushrod_stiffness,
              100 * sd.pushrod_damping / m.pushrod_damping);
  ASSERT_GT(sd.mount_damping, 0.0);
  const double cm_rel = sd.mount_damping / fit.refined.mount_damping;
  EXPECT_GT(cm_rel, 10.0 * sd.mount_stiffness / fit.refined.mount_stiffness);
  EXPECT_GT(cm_rel, 10.0 * sd.pushrod_stiffness / fit.refined.pushrod_stiffness);
  EXPECT_GT(cm_rel, 2.0 * sd.pushrod_damping / fit.refined.pushrod_damping);
  RecordProperty("Cm_relative_sigma_ppm", int(std::lround(1e6 * cm_rel)));
  EXPECT_LT(std::abs(fit.refined.mount_stiffness - m.mount_stiffness), 5.0 * sd.mount_stiffness);
  EXPECT_LT(std::abs(fit.refined.pushrod_stiffness - m.pushrod_stiffness), 5.0 * sd.pushrod_stiffness);
  EXPECT_LT(std::abs(fit.refined.mount_damping - m.mount_damping), 5.0 * sd.mount_damping);
}

TEST(FrfFit, HydraulicRecovered) {
  const auto t = testing::table2_truth();
  const auto& h = t.hydraulics;
  // The chain of the paper: V(s) and the mechanics come from their own fits, not from the truth.
  const auto valve = frequency::fit_valve(measured().valve, band());
  const auto mech = frequency::fit_mechanical(measured().mechanics, t.mechanics.table_mass, band());
  ASSERT_TRUE(valve.ok && mech.ok) << valve.reason << mech.reason;
  const auto fit = frequency::fit_hydraulic(measured().actuator, valve.refined, mech.refined, h, band());
  ASSERT_TRUE(fit.ok) << fit.reason;
  // Tolerances: LS 1σ is 0.03 % (g), 0.06 % (d, e); V(s) and F(s) come from fits with errors of
  // 0.01-0.3 %. 0.5 % for g/Kv and 1 % for d, e and what follows from them (Kh, B, Ch) is ~10σ.
  // Cb = 2 sqrt(dP) (A^2/Ch - Cl) amplifies the Ch error by 1/(1 - Cl Ch/A^2) = 1.25: 2 %.
  const auto k = linear::actuator_coefficients(h);
  report({{"g", k.g, fit.coefficients.g, 0.005},
          {"d", k.d, fit.coefficients.d, 0.01},
          {"e", k.e, fit.coefficients.e, 0.01},
          {"Kv_linear", h.flow_coefficient, fit.linear.flow_coefficient, 0.005},
          {"Kh_linear", 1.0 / k.d, fit.linear.stiffness, 0.01},
          {"Ch_linear", 1.0 / k.e, fit.linear.damping, 0.01},
          {"B_linear", h.bulk_modulus, fit.linear.bulk_modulus, 0.01},
          {"Cb_linear", h.bleed, fit.linear.bleed, 0.02},
          {"Kv", h.flow_coefficient, fit.refined.flow_coefficient, 0.005},
          {"Kh", 1.0 / k.d, fit.refined.stiffness, 0.01},
          {"Ch", 1.0 / k.e, fit.refined.damping, 0.01},
          {"B", h.bulk_modulus, fit.refined.bulk_modulus, 0.01},
          {"Cb", h.bleed, fit.refined.bleed, 0.02}},
         "hydraulics, eqs. (A23)-(A38)");
  EXPECT_LE(fit.refined_cost, fit.linear_cost * (1.0 + 1e-12));
  std::printf("  model vs measured: rms %.4f dB (max %.4f), rms %.4f deg (max %.4f) over %zu lines\n",
              fit.refined_error.rms_magnitude_db, fit.refined_error.max_magnitude_db, fit.refined_error.rms_phase_deg,
              fit.refined_error.max_phase_deg, fit.refined_error.lines);
  std::printf("  LS 1-sigma: g %.3g%%, d %.3g%%, e %.3g%%\n", 100 * fit.coefficient_sigma.g / k.g,
              100 * fit.coefficient_sigma.d / k.d, 100 * fit.coefficient_sigma.e / k.e);
  // V(s) and F(s) are themselves estimates, so their errors add to the LS's own σ: 8σ.
  EXPECT_LT(std::abs(fit.coefficients.g - k.g), 8.0 * fit.coefficient_sigma.g);
  EXPECT_LT(std::abs(fit.coefficients.d - k.d), 8.0 * fit.coefficient_sigma.d);
  EXPECT_LT(std::abs(fit.coefficients.e - k.e), 8.0 * fit.coefficient_sigma.e);
  const auto& sd = fit.refined_sigma;
  std::printf("  refined 1-sigma: Kv %.3g%%, B %.3g%%, Cb %.3g%%\n", 100 * sd.flow_coefficient / h.flow_coefficient,
              100 * sd.bulk_modulus / h.bulk_modulus, 100 * sd.bleed / h.bleed);
  ASSERT_GT(sd.bulk_modulus, 0.0);
  EXPECT_LT(std::abs(fit.refined.flow_coefficient - h.flow_coefficient), 8.0 * sd.flow_coefficient);
  EXPECT_LT(std::abs(fit.refined.bulk_modulus - h.bulk_modulus), 8.0 * sd.bulk_modulus);
  EXPECT_LT(std::abs(fit.refined.bleed - h.bleed), 8.0 * sd.bleed);
}

TEST(FrfFit, AnalyserStyleFrfFromCsvWithCoherenceOnly) {
  // Measured FRFs often come from an analyser: magnitude/phase and coherence, no error column and
  // no number of averages. The weights then follow from the coherence alone (relative scale only);
  // the valve parameters must come out as before (within the same 0.5 %).
  const auto truth = testing::table2_truth();
  frequency::Frf f = measured().valve;
  f.relative_sigma.clear();
  f.averages = 0.0;
  const std::string text = frequency::format_frf_csv(f, "analyser");
  const frequency::Frf back = frequency::parse_frf_csv(text, "analyser.csv");
  EXPECT_TRUE(back.relative_sigma.empty());
  const auto fit = frequency::fit_valve(back, band());
  ASSERT_TRUE(fit.ok) << fit.reason;
  EXPECT_NEAR(fit.refined.natural_frequency / truth.valve.natural_frequency, 1.0, 0.005);
  EXPECT_NEAR(fit.refined.damping_ratio / truth.valve.damping_ratio, 1.0, 0.005);
  EXPECT_NEAR(fit.refined.delay / truth.valve.delay, 1.0, 0.005);
}

TEST(FrfFit, MaxDelayBoundsTheRefinementNotOnlyTheScan) {
  // An exact spool response with a 3 ms delay, eq. (17) written out here: V = e^{-jwD} / (1 - r^2 +
  // j 2 zeta r), r = w / wnv, on 1 Hz lines 1-100 Hz (phase of the delay at most 1.9 rad).
  constexpr double kPi = 3.14159265358979323846;
  const double natural_frequency = 2.0 * kPi * 60.0, damping = 0.7, delay = 0.003;
  Frf exact;
  for (int hz = 1; hz <= 100; ++hz) {
    const double w = 2.0 * kPi * hz, r = w / natural_frequency;
    exact.frequency.push_back(hz);
    exact.response.push_back(std::polar(1.0, -w * delay) / std::complex<double>(1.0 - r * r, 2.0 * damping * r));
    exact.coherence.push_back(0.999);
  }
  FitOptions o;
  o.minimum_frequency = 1.0;
  o.maximum_frequency = 100.0;
  o.max_delay = 0.02;
  const auto free = frequency::fit_valve(exact, o);
  ASSERT_TRUE(free.ok) << free.reason;
  // Noise-free data: what is left is the solver's convergence (parameter tolerance 1e-12).
  EXPECT_NEAR(free.refined.delay, delay, 1e-6 * delay);
  EXPECT_NEAR(free.refined.natural_frequency, natural_frequency, 1e-6 * natural_frequency);

  // A bound below the truth: the scan searches [0, 2 ms] and the refinement must stay there too.
  o.max_delay = 0.002;
  const auto bounded = frequency::fit_valve(exact, o);
  ASSERT_TRUE(bounded.ok) << bounded.reason;
  EXPECT_LE(bounded.scan.delay, o.max_delay);
  EXPECT_LE(bounded.refined.delay, o.max_delay);
  EXPECT_NEAR(bounded.refined.delay, o.max_delay, 1e-9);  // pressed against the bound the data push it to
}

TEST(FrfFit, NumericalProblemsAreStatuses) {
  FitOptions o = band();
  o.minimum_frequency = 1000.0;
  o.maximum_frequency = 2000.0;  // input band ends at 400 Hz: no coherent lines up here
  o.minimum_coherence = 0.99;
  const auto v = frequency::fit_valve(measured().valve, o);
  EXPECT_FALSE(v.ok);
  EXPECT_THAT(v.reason, ::testing::HasSubstr("FRF lines in the band"));
  const auto m = frequency::fit_mechanical(measured().mechanics, -1.0, band());
  EXPECT_FALSE(m.ok);
  EXPECT_THAT(m.reason, ::testing::HasSubstr("table mass"));
  FitOptions bad;
  bad.maximum_frequency = -1.0;
  EXPECT_THAT(bad.Validate(), ::testing::HasSubstr("frequency band"));
  auto known = testing::table2_truth().hydraulics;
  known.supply_pressure = 0.0;
  const auto h = frequency::fit_hydraulic(measured().actuator, testing::table2_truth().valve,
                                          testing::table2_truth().mechanics, known, band());
  EXPECT_FALSE(h.ok);
  EXPECT_THAT(h.reason, ::testing::HasSubstr("Ps > Pr"));
  // Fitting yc/u with the wrong sign convention of the extracted (A32) is what the corrected rows
  // prevent: with F(s) negated (equivalent to "+ (d + e/s) F yc") the LS gives non-physical
  // coefficients or a much worse fit.
  auto wrong_mech = testing::table2_truth().mechanics;
  const auto good = frequency::fit_hydraulic(measured().actuator, testing::table2_truth().valve, wrong_mech,
                                             testing::table2_truth().hydraulics, band());
  wrong_mech.table_mass = -wrong_mech.table_mass;  // F -> approximately -F below the resonances
  const auto flipped = frequency::fit_hydraulic(measured().actuator, testing::table2_truth().valve, wrong_mech,
                                                testing::table2_truth().hydraulics, band());
  ASSERT_TRUE(good.ok) << good.reason;
  EXPECT_TRUE(!flipped.ok || flipped.linear_cost > 10.0 * good.linear_cost);
}

}  // namespace
}  // namespace hydroid
