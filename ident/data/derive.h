#pragma once
// Applies a "resample" / "derive" / "decimate" block (ident/data/derive_spec.h) to a loaded
// experiment, in that order: resample onto a uniform grid, make the derived signals in list order
// (an entry may use earlier ones), trim every signal to the range where all are valid, decimate.
//
// Derived signals (docs/data.md "Derived signals"):
//   gain         r = U * (factor * x + offset): x in SI, factor and offset in the result's unit U
//                ("unit", default SI), U its SI factor. noise: |U factor| sigma_x.
//   sum          r = x1 + x2 + ...;  difference  r = x1 - x2; operands of one SI unit.
//                noise: sqrt(sum sigma_i^2) (independent sensors), 0 (not stated) unless all state it.
//   derivative   order k of x after a zero-phase filter; unit x / s^k ("m/s^2"); delay zero.
//                butterworth: forward-backward low-pass (ident/data/signal_filters.h), then k
//                  five-point central differences; drops transient + 2 k samples per end.
//                savitzky_golay: one least-squares FIR; drops (window - 1) / 2 per end.
//                noise: sigma_x sqrt(sum h_j^2), h the operator's impulse response (white noise).
// Samples lost at the ends are dropped (the experiment gets shorter), never extrapolated.
//
// Decimate N: every non-held signal through a zero-phase Butterworth (order 8 per pass, -3 dB at
// 0.8 of the new Nyquist frequency fs / (2 N)); zero_order signals are picked unfiltered (a held
// command has no noise to remove, and smoothing would invent values the valve never saw). The
// filter's edge transient is dropped, then every N-th sample kept; noise_std scales by sqrt(sum h^2).

#include <cstddef>
#include <functional>

#include "ident/data/derive_spec.h"
#include "ident/data/experiment.h"

namespace hydroid {

/// Order of one pass and the cut-off (fraction of the new Nyquist frequency) of the decimation filter.
constexpr int decimation_filter_order = 8;
constexpr double decimation_cutoff_fraction = 0.8;

/// Applies `processing` to `experiment` (see above). `locate_row(i)` is the file location of
/// sample i of the experiment as loaded (for resampling errors). Throws InputError located at the
/// block's keys for unknown operands, unit mismatches, non-uniform data, a cut-off at or above
/// Nyquist, or more samples lost than the file has.
void apply_signal_processing(Experiment& experiment, const SignalProcessing& processing,
                             const std::function<SourceLocation(std::size_t)>& locate_row);

/// "m" with order 2 -> "m/s^2"; "m/s" with order 1 -> "m/s^2"; "" stays "".
std::string derivative_unit(const std::string& si_unit, int order);

}  // namespace hydroid
