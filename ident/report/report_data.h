#pragma once
// What a fit or diagnosis report shows, as plain data. Nothing here depends on the fit engine: a
// command fills a ReportData from its results and calls write_report() (ident/report/html_report.h).
// Every value is SI; the report converts to display units (bar, mm, l/min, deg) only when drawing,
// through the one unit table (ident/data/units.h).
//
// Sections appear in the page when their vectors are non-empty, whatever the `kind`; `kind` only sets
// the page's heading and the order of the sections.

#include <complex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ident/params/parameter_set.h"

namespace hydroid {

enum class ReportKind { kFit, kDiagnosis, kFrequency, kBatch };
enum class ExperimentRole { kEstimation, kValidation };

/// "fit", "diagnosis", "frequency", "batch".
const char* to_string(ReportKind kind);
/// "estimation", "validation".
const char* to_string(ExperimentRole role);

/// Measured against simulated output for one signal of one experiment; residual = measured - simulated.
struct TimeSeriesComparison {
  std::string experiment;             ///< experiment name or data file, as the user knows it
  ExperimentRole role = ExperimentRole::kEstimation;
  std::string signal;                 ///< signal name (data contract: pA, y, ...)
  std::string unit;                   ///< SI unit of measured and simulated ("Pa", "m", "1")
  std::vector<double> t;              ///< time [s], increasing
  std::vector<double> measured;       ///< same length as t
  std::vector<double> simulated;      ///< same length as t
};

/// A normalised correlation function at integer lags with its confidence band.
struct CorrelationPlot {
  std::string experiment;
  std::string signal;                 ///< residual of this signal
  std::string input;                  ///< empty = autocorrelation of the residual; else the input's name
  std::vector<int> lags;              ///< in samples
  std::vector<double> values;         ///< normalised correlation at each lag, in [-1, 1]
  std::size_t samples = 0;            ///< N used; the band is ±band_z/sqrt(N)
  double band_z = 2.576;              ///< 2.576 = two-sided 99 % for a white, independent residual
  double sample_period = 0.0;         ///< [s], > 0 to label lags also in seconds; 0 = unknown
};

/// Band half-width of a CorrelationPlot: band_z / sqrt(samples) (0 when samples == 0).
double correlation_band(const CorrelationPlot& plot);

/// Measured frequency response (with coherence) against the fitted model's response.
struct FrfComparison {
  std::string name;                   ///< e.g. "y/u (table position per valve command)"
  std::string experiment;
  std::string input;                  ///< input signal name
  std::string output;                 ///< output signal name
  std::string unit;                   ///< SI unit of output/input, e.g. "m/1"; shown as is
  std::vector<double> frequency;      ///< f [Hz], > 0, increasing
  std::vector<std::complex<double>> measured;  ///< H(f) estimate
  std::vector<double> coherence;      ///< gamma^2 in [0, 1]; may be empty
  std::vector<std::complex<double>> model;     ///< fitted model's H(f); may be empty
};

/// One diagnostic's evidence: a scatter of residual against a variable plus its binned mean.
struct Diagnostic {
  std::string name;                   ///< e.g. "friction step at v = 0"
  double score = 0.0;                 ///< the diagnostic's statistic (larger = stronger evidence)
  std::string score_name;             ///< what score is, e.g. "step / noise"
  std::string finding;                ///< one or two sentences for the engineer
  std::string x_label;                ///< axis label without unit, e.g. "velocity v"
  std::string x_unit;                 ///< SI unit of x
  std::string y_label;                ///< e.g. "residual of pA"
  std::string y_unit;                 ///< SI unit of y
  std::vector<double> x, y;           ///< scatter points (any length; thinned for plotting)
  std::vector<double> binned_x, binned_y;  ///< binned mean curve (may be empty)
  bool connect = false;               ///< draw x/y as a line through the points (e.g. a correlation
                                      ///< function of lag) instead of a scatter
};

/// A candidate model extension found by a diagnosis, with its effect on validation data.
struct Candidate {
  std::string effect;                 ///< e.g. "coulomb_friction"
  std::string parameters;             ///< what it adds, e.g. "F_c = 412 N"
  double validation_before = 0.0;     ///< validation fit metric of the current model
  double validation_after = 0.0;      ///< same metric with the effect added and refitted
  double statistic = 0.0;             ///< e.g. ΔAIC or likelihood-ratio statistic
  std::string statistic_name;         ///< e.g. "ΔAIC"
  bool recommended = false;           ///< the diagnosis recommends adding it
};

/// Validation data simulated by the model before and after adding the recommended effects.
struct BeforeAfterComparison {
  std::string experiment;
  std::string signal;
  std::string unit;                   ///< SI
  std::vector<double> t;
  std::vector<double> measured;
  std::vector<double> before;         ///< simulated by the current model
  std::vector<double> after;          ///< simulated with the candidate(s) added
  std::string before_label = "before";
  std::string after_label = "after";
};

/// One fitted parameter of one group (a rig) over a series of batch items, with the straight line
/// fitted through it (ident/batch/parameter_trend.h).
struct TrendSeries {
  std::string parameter;              ///< e.g. "cylinder.leakage_coefficient"
  std::string group;                  ///< e.g. the rig "B"
  std::string unit;                   ///< SI unit of value and standard_error
  std::string x_label;                ///< e.g. "days since 2026-12-01"
  std::string x_unit;                 ///< one step of x, e.g. "day": the slope is per x_unit
  std::vector<double> x;
  std::vector<double> value;          ///< same length as x
  std::vector<double> standard_error; ///< same length as x; NaN = not available
  double intercept = 0.0;             ///< value = intercept + slope x
  double slope = 0.0;                 ///< [unit per x]
  double slope_standard_error = 0.0;  ///< NaN = not available
  bool drifting = false;              ///< |slope| beyond the batch's drift_sigma slope standard errors
};

/// Rows of text with a header (a batch's items: status, verdict, error). row_class, when given,
/// becomes each row's HTML class ("failed", "skipped").
struct TextTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row_class;
};

struct Provenance {
  std::vector<DatasetReference> datasets;  ///< data files and their sha256
  nlohmann::json configuration;            ///< configuration that produced the result (null if none)
  std::string hydroid_version;             ///< empty = this build's HYDROID_VERSION
  std::string created;                     ///< ISO 8601 UTC; empty = now
  std::string command_line;                ///< as typed, may be empty
};

struct ReportData {
  std::string title;
  ReportKind kind = ReportKind::kFit;
  std::string summary;                     ///< optional text under the title: one line = a paragraph;
                                           ///< several lines = fixed-width text shown as typed

  std::vector<TimeSeriesComparison> time_series;
  std::vector<CorrelationPlot> correlations;

  std::vector<Parameter> parameters;
  std::vector<std::string> correlation_names;       ///< parameter names of the matrix rows/columns
  std::vector<std::vector<double>> correlation_matrix;  ///< square, size == correlation_names.size()

  std::vector<FrfComparison> frequency_responses;

  std::vector<Diagnostic> diagnostics;
  std::vector<Candidate> candidates;
  std::string candidate_metric = "validation fit [%]";  ///< what validation_before/after measure
  std::vector<BeforeAfterComparison> before_after;

  std::vector<TrendSeries> trends;         ///< batch: per parameter and rig, in page order
  TextTable items;                         ///< batch: one row per item

  Provenance provenance;
};

}  // namespace hydroid
