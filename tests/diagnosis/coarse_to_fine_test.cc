// The coarse-to-fine candidate refits of long records (diagnose.cc, DiagnoseOptions::coarse_share)
// on a record short enough for the default label: with coarse_minimum lowered to 0.5 s the 3 s
// boom record's candidates are fitted on its leading 0.75 s first, then probed and polished on the
// whole record. The path must end where the whole-record refit ends (same minimum: estimates within
// 1e-3 relative, far below their 1-3 % standard errors) and not make a control significant.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

#include "tests/diagnosis/case_checks.h"

namespace hydroid::diagnosis {
namespace {

using testing::boom_case;
using testing::draw;
using ::testing::HasSubstr;
using ::testing::Not;

const std::vector<Effect> kCandidates{Effect::coulomb_friction, Effect::viscous_friction, Effect::internal_leakage};

DiagnosisResult run(const testing::Case& c, bool coarse, const std::vector<Effect>& candidates = kCandidates,
                    bool stop_polish_on_bound = true) {
  DiagnoseOptions o;
  o.threads = 2;
  o.max_accepted = 1;
  o.candidates = candidates;
  o.stop_polish_on_bound = stop_polish_on_bound;
  o.progress = &std::cout;
  if (coarse) {
    o.coarse_minimum = 0.5;  // coarse stage max(0.5, 0.25 x 3 s) = 0.75 s, and 3 s >= 2 x 0.75 s
  } else {
    o.coarse_share = 0.0;
  }
  DiagnosisResult r = diagnose(c.setup, o);
  std::cout << format_summary(r);
  return r;
}

const CandidateResult& candidate(const DiagnosisResult& r, Effect e) {
  for (const CandidateResult& c : r.rounds.front().candidates)
    if (c.effect == e) return c;
  throw std::runtime_error("candidate not tried");
}

TEST(DiagnoseCoarseToFine, EndsAtTheWholeRecordMinimumAndNamesItsStages) {
  const auto c = boom_case("boom coulomb", {Effect::coulomb_friction},
                           {{"friction.coulomb_force", draw(111, 4000.0, 8000.0)}}, 3.0, 250.0, 111);
  const DiagnosisResult coarse = run(c, true);
  testing::expect_found(c, coarse, 0.15);
  const DiagnosisResult whole = run(c, false);
  ASSERT_FALSE(whole.accepted.empty());

  const CandidateResult& found = candidate(coarse, Effect::coulomb_friction);
  EXPECT_THAT(found.fit_stage, HasSubstr("coarse stage on the leading 0.75 s"));
  // From the coarse estimate the whole-record polish converges (within the 5-iteration probe or
  // after it), never stopped as not significant.
  EXPECT_THAT(found.fit_stage, Not(HasSubstr("not significant")));
  const CandidateResult& reference = candidate(whole, Effect::coulomb_friction);
  EXPECT_TRUE(reference.fit_stage.empty()) << reference.fit_stage;
  for (const std::string& name : found.model.free)
    EXPECT_NEAR(found.model.value(name), reference.model.value(name), 1e-3 * std::abs(reference.model.value(name)))
        << name;
  EXPECT_NEAR(found.delta_bic, reference.delta_bic, 1e-3 * std::abs(reference.delta_bic));
}

TEST(DiagnoseCoarseToFine, ControlStaysSilent) {
  const auto c = boom_case("boom control", {}, {}, 3.0, 250.0, 121);
  const DiagnosisResult r = run(c, true);
  EXPECT_TRUE(r.accepted.empty()) << r.verdict;
  EXPECT_EQ(r.verdict_kind, Verdict::no_significant_discrepancy) << r.verdict;
  for (Effect e : kCandidates) EXPECT_THAT(candidate(r, e).fit_stage, HasSubstr("coarse stage on the leading 0.75 s"));
  // The Coulomb candidate without Coulomb friction: its probe on the whole record is not
  // significant, so it is not polished on.
  EXPECT_THAT(candidate(r, Effect::coulomb_friction).fit_stage, HasSubstr("not significant"));
}

// A candidate still on a search bound after its coarse fit and the 5-iteration probe is not
// polished on (DiagnoseOptions::stop_polish_on_bound): the Stribeck candidate on data with Coulomb
// friction puts its Stribeck velocity on the upper bound. Polished to convergence instead, it ends
// on the same bound and is reported compensating all the same, so the rule changes no verdict.
TEST(DiagnoseCoarseToFine, ACandidateStillOnItsBoundAfterTheProbeIsNotPolishedOn) {
  const auto c = boom_case("boom coulomb", {Effect::coulomb_friction},
                           {{"friction.coulomb_force", draw(111, 4000.0, 8000.0)}}, 3.0, 250.0, 111);
  const std::vector<Effect> candidates{Effect::coulomb_friction, Effect::stribeck_friction};
  const DiagnosisResult stopped = run(c, true, candidates, true);
  const DiagnosisResult polished = run(c, true, candidates, false);
  testing::expect_found(c, stopped, 0.15);
  ASSERT_EQ(stopped.accepted, polished.accepted);

  const CandidateResult& s = candidate(stopped, Effect::stribeck_friction);
  const CandidateResult& p = candidate(polished, Effect::stribeck_friction);
  EXPECT_THAT(s.fit_stage, HasSubstr("polish stopped after 5 it"));
  EXPECT_THAT(s.fit_stage, HasSubstr("friction.stribeck_velocity on a search bound after the coarse stage and the probe"));
  EXPECT_THAT(p.fit_stage, HasSubstr("polished to convergence"));
  EXPECT_TRUE(s.compensating) << s.reason;
  EXPECT_TRUE(p.compensating) << p.reason;
  EXPECT_THAT(s.reason, HasSubstr("friction.stribeck_velocity"));
  EXPECT_THAT(p.reason, HasSubstr("friction.stribeck_velocity"));
  // The stopped polish's dBIC is an upper bound of the converged one.
  EXPECT_GE(s.delta_bic, p.delta_bic);
}

}  // namespace
}  // namespace hydroid::diagnosis
