#pragma once
// Reducing long records to what a plot can show without hiding anything a reader must see.
//
// A 1e6-sample record drawn into a 900-pixel-wide plot loses nothing if, for each of ~2000 buckets of
// consecutive samples, the bucket's minimum and maximum are kept in their time order (a "min/max
// envelope"): drawn as a line, every spike stays as a vertical stroke of its full height. Plain
// subsampling (every k-th sample) would drop a single-sample spike with probability (k-1)/k.

#include <cstddef>
#include <vector>

namespace hydroid {

struct DecimatedSeries {
  std::vector<double> t;
  std::vector<double> y;
};

/// Min/max envelope of (t, y) in `buckets` buckets of consecutive samples: at most 2·buckets points,
/// each an original sample, in increasing index order. Records of at most 2·buckets samples are
/// returned unchanged. Non-finite y values are ignored for the envelope; a bucket with none finite
/// yields one NaN point so a line plot shows a gap. Requires t.size() == y.size() and buckets > 0.
DecimatedSeries decimate_min_max(const std::vector<double>& t, const std::vector<double>& y,
                                 std::size_t buckets);

/// At most `max_points` of the scatter (x, y), taking every k-th point with k = ceil(n / max_points),
/// plus the points holding the smallest and largest finite y, so extremes of a scatter stay visible.
/// Returns the kept indices, increasing.
std::vector<std::size_t> thin_scatter(const std::vector<double>& y, std::size_t max_points);

}  // namespace hydroid
