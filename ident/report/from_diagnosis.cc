#include "ident/report/from_diagnosis.h"

#include <utility>

namespace hydroid {

using diagnosis::Finding;
using diagnosis::Round;

ReportData diagnosis_report(const diagnosis::DiagnosisResult& r, const std::string& title) {
  ReportData rep;
  rep.title = title;
  rep.kind = ReportKind::kDiagnosis;
  rep.summary = diagnosis::format_summary(r);
  if (!r.rounds.empty()) {
    const Round& first = r.rounds.front();
    for (std::size_t k = 0; k < first.findings.size() && rep.diagnostics.size() < 8; ++k) {
      const Finding& f = first.findings[k];
      if (f.x.empty()) continue;
      Diagnostic d;
      d.name = f.name;
      d.score = f.score;
      d.score_name = f.score_name;
      d.finding = f.text;
      d.x_label = f.x_label;
      d.x_unit = f.x_unit;
      d.y_label = f.connect ? "error amplitude spectrum of " + f.signal : "error of " + f.signal;
      d.y_unit = f.y_unit;
      d.x = f.x;
      d.y = f.y;
      d.binned_x = f.binned_x;
      d.binned_y = f.binned_y;
      d.connect = f.connect;
      rep.diagnostics.push_back(std::move(d));
    }
  }
  for (const auto& round : r.rounds)
    for (const auto& c : round.candidates) {
      Candidate rc;
      rc.effect = effect_name(c.effect);
      rc.parameters = diagnosis::candidate_line(c);
      rc.validation_before = round.current.mean_fit_percent();
      rc.validation_after = c.model.mean_fit_percent();
      rc.statistic = c.delta_bic;
      rc.statistic_name = "ΔBIC";
      rc.recommended = round.accepted && *round.accepted == c.effect;
      rep.candidates.push_back(rc);
    }
  if (!r.rounds.empty()) {
    const auto& before = r.rounds.front().current.predictions;
    const auto& after = r.final_model.predictions;
    for (std::size_t k = 0; k < before.size() && k < after.size(); ++k) {
      BeforeAfterComparison b;
      b.experiment = before[k].experiment;
      b.signal = before[k].signal;
      b.unit = before[k].unit;
      b.t = before[k].t;
      b.measured = before[k].measured;
      b.before = before[k].predicted;
      b.after = after[k].predicted;
      b.before_label = "baseline";
      b.after_label = r.accepted.empty() ? "baseline (nothing added)" : "extended";
      rep.before_after.push_back(std::move(b));
    }
  }
  return rep;
}

}  // namespace hydroid
