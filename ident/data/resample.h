#pragma once
// Puts a slightly jittered time base on a uniform grid (the "resample" key, docs/data.md
// "Resampling jittered clocks"). Real acquisition clocks jitter; a fit needs one fixed step.
//
// The grid starts at the first sample and steps by the median step to the last sample it reaches.
// A linear-hold signal is interpolated linearly between its neighbouring samples; a zero_order
// signal (a command held by a controller) takes the value held at the grid time, the last sample
// at or before it. noise_std is kept: interpolation between two samples of white noise only lowers
// the standard deviation (by at most 1/sqrt(2)), so the stated value stays an upper bound.

#include <cstddef>
#include <functional>

#include "ident/core/input_error.h"
#include "ident/data/experiment.h"

namespace hydroid {

/// Resamples `experiment` in place. Every step must lie within `tolerance` (relative) of the median
/// step; otherwise InputError at the row of the largest deviation (`locate_row(i)` gives the file
/// location of sample i) naming the deviation, its time and the tolerance set at `where`.
void resample_uniform(Experiment& experiment, double tolerance, const SourceLocation& where,
                      const std::function<SourceLocation(std::size_t)>& locate_row);

/// Median of the time steps [s] (the grid step of resample_uniform).
double median_step(const std::vector<double>& time);

}  // namespace hydroid
