#pragma once
// The checks every synthetic diagnosis case shares (tests/diagnosis, tests/diagnosis_long): run the
// diagnosis on both cores and print its summary plus one table row; and the assertions of issue 8
// for a single hidden effect.
//   - the hidden effect is ranked first and is significant;
//   - the extended model closes at least half the gap between the baseline validation NRMSE and the
//     noise floor (sigma / range, mean over the signals);
//   - the hidden effect's parameters are recovered within `tolerance` (relative).

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "tests/testing/synthetic_case.h"

namespace hydroid::diagnosis::testing {

/// "| case | hidden | found | fit before | fit after | dBIC | wall |"
inline void print_row(const Case& c, const DiagnosisResult& r) {
  const ModelEvaluation& base = r.rounds.front().current;
  std::string hidden, found;
  for (Effect e : c.hidden) hidden += (hidden.empty() ? "" : "+") + std::string(effect_name(e));
  for (Effect e : r.accepted) found += (found.empty() ? "" : "+") + std::string(effect_name(e));
  const double dbic = r.rounds.front().candidates.empty() ? 0.0 : r.rounds.front().candidates.front().delta_bic;
  std::cout << fmt::format("| {:<28} | {:<36} | {:<36} | {:6.1f} % | {:6.1f} % | {:+10.0f} | {:5.0f} s |\n", c.name,
                           hidden.empty() ? "(none)" : hidden, found.empty() ? "(none)" : found,
                           base.mean_fit_percent(), r.final_model.mean_fit_percent(), dbic, r.wall_seconds);
}

inline DiagnosisResult run_case(const Case& c, int max_accepted) {
  DiagnoseOptions o;
  o.threads = 2;
  o.max_accepted = max_accepted;
  o.progress = &std::cout;
  DiagnosisResult r = diagnose(c.setup, o);
  std::cout << format_summary(r);
  print_row(c, r);
  return r;
}

/// One round with only `candidates` tried and `settings` configured (issue 14's verdict, restart
/// and configuration cases), its summary printed.
inline DiagnosisResult run_candidates(const Case& c, const std::vector<Effect>& candidates,
                                      const CandidateSettings& settings = {}) {
  DiagnoseOptions o;
  o.max_accepted = 1;
  o.candidates = candidates;
  o.candidate_settings = settings;
  o.progress = &std::cout;
  DiagnosisResult r = diagnose(c.setup, o);
  std::cout << format_summary(r);
  return r;
}

/// The checks of expect_found without the parameter values (for effects whose parameters are only
/// identifiable in combination: the caller asserts the combination).
inline void expect_found_effect(const Case& c, const DiagnosisResult& r) {
  ASSERT_FALSE(r.rounds.empty());
  ASSERT_FALSE(r.rounds.front().candidates.empty());
  const CandidateResult& top = r.rounds.front().candidates.front();
  EXPECT_EQ(effect_name(top.effect), std::string(effect_name(c.hidden.front())));
  EXPECT_TRUE(top.significant) << top.reason;
  ASSERT_FALSE(r.accepted.empty());
  const ModelEvaluation& base = r.rounds.front().current;
  const double gap = base.mean_nrmse() - base.mean_noise_nrmse();
  const double closed = base.mean_nrmse() - r.final_model.mean_nrmse();
  EXPECT_GT(closed, 0.5 * gap) << "NRMSE " << base.mean_nrmse() << " -> " << r.final_model.mean_nrmse() << ", floor "
                               << base.mean_noise_nrmse();
}

inline void expect_found(const Case& c, const DiagnosisResult& r, double tolerance) {
  expect_found_effect(c, r);
  if (::testing::Test::HasFatalFailure()) return;
  for (const auto& [name, truth] : c.truth) {
    const double v = r.final_model.value(name);
    EXPECT_NEAR(v, truth, tolerance * std::abs(truth)) << name;
  }
}

}  // namespace hydroid::diagnosis::testing
