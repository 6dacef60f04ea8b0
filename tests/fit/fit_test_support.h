#pragma once
// Shared helpers of the fit tests: in-memory experiments, seeded noise and quantisation, printing a
// fit-quality table (plain output + RecordProperty).

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "ident/data/experiment.h"
#include "ident/fit/fit_engine.h"
#include "ident/quality/fit_quality.h"

namespace hydroid::fit::testing {

inline Experiment make_experiment(const std::string& label, const std::vector<double>& time) {
  Experiment e;
  e.path = label;
  e.sha256 = std::string(64, '0');
  e.time = time;
  e.uniform_sampling = true;
  e.sample_period = time.size() > 1 ? time[1] - time[0] : 0.0;
  return e;
}

inline void add_signal(Experiment& e, const std::string& name, std::vector<double> values) {
  Signal s;
  s.name = name;
  s.source_column = name;
  s.values = std::move(values);
  e.signals.push_back(std::move(s));
}

inline std::vector<double> uniform_time(double duration, double dt) {
  std::vector<double> t;
  for (int k = 0; k * dt <= duration + 1e-12; ++k) t.push_back(k * dt);
  return t;
}

/// Seeded sensor: value + offset + N(0, sigma), then quantised to `step` (0 = none).
class Sensor {
 public:
  Sensor(unsigned seed, double sigma, double step = 0.0, double offset = 0.0)
      : rng_(seed), noise_(0.0, sigma > 0.0 ? sigma : 1.0), sigma_(sigma), step_(step), offset_(offset) {}
  double operator()(double value) {
    double y = value + offset_ + (sigma_ > 0.0 ? noise_(rng_) : 0.0);
    if (step_ > 0.0) y = step_ * std::round(y / step_);
    return y;
  }

 private:
  std::mt19937 rng_;
  std::normal_distribution<double> noise_;
  double sigma_, step_, offset_;
};

inline void print_quality(const FitJob& job, const FitResult& r, const std::string& name) {
  std::cout << format_fit_summary(job, r) << std::flush;
  for (const auto& q : r.estimation_quality)
    ::testing::Test::RecordProperty(name + ".estimation." + q.signal + ".fit_percent", std::to_string(q.fit_percent));
  for (const auto& q : r.validation_quality)
    ::testing::Test::RecordProperty(name + ".validation." + q.signal + ".fit_percent", std::to_string(q.fit_percent));
}

/// Expects |estimate - truth| <= k sigma (sigma from the covariance) and <= rel·|truth|.
inline void expect_recovered(const FitJob& job, const FitResult& r, const std::string& name, double truth, double k,
                             double relative) {
  const int i = job.index(name);
  ASSERT_GE(i, 0) << name;
  std::size_t a = 0;
  for (int j = 0; j < i; ++j) a += job.parameters[static_cast<std::size_t>(j)].free ? 1 : 0;
  ASSERT_TRUE(job.parameters[static_cast<std::size_t>(i)].free) << name;
  ASSERT_LT(a, r.standard_error.size());
  ASSERT_TRUE(r.standard_error[a].has_value()) << name << ": no standard error";
  const double estimate = r.estimate[static_cast<std::size_t>(i)];
  const double sigma = *r.standard_error[a];
  EXPECT_LE(std::abs(estimate - truth), k * sigma)
      << name << ": estimate " << estimate << ", truth " << truth << ", sigma " << sigma;
  EXPECT_LE(std::abs(estimate - truth), relative * std::abs(truth))
      << name << ": estimate " << estimate << ", truth " << truth << " (allowed " << 100 * relative << " %)";
}

}  // namespace hydroid::fit::testing
