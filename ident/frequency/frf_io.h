#pragma once
// FRF files: CSV with one line per frequency,
//
//   # hydroid frf: <free text, e.g. output over input, window, segment, averages>
//   f_Hz,mag_dB,phase_deg,re,im,coherence,rel_sigma
//   1.0,-3.2,-12.5,0.65,-0.14,0.998,0.0031
//
// phase_deg is unwrapped along frequency; rel_sigma is the 1σ normalised random error of |H|
// (= 1σ phase error in rad, Bendat & Piersol eq. 9.90). Lines starting with '#' are comments.
//
// Reading accepts what analysers export: the frequency column named f_Hz, f, freq or frequency;
// the response either as re/im (also real/imag) or as mag_dB/phase_deg (re/im win if both are
// present); coherence and rel_sigma optional. Header names are case-insensitive.

#include <string>

#include "ident/frequency/frf.h"

namespace hydroid::frequency {

/// The CSV text of `frf`; `comment` (may be empty, may not contain a newline) goes in a '#' line.
std::string format_frf_csv(const Frf& frf, const std::string& comment);

/// Writes format_frf_csv atomically (hydroid::write_file_atomically). Throws InputError if the
/// file exists and !force, or cannot be written.
void write_frf_csv(const std::string& path, const Frf& frf, const std::string& comment, bool force);

/// Reads an FRF CSV. Throws InputError naming file, line and column for a missing column, a
/// malformed number, a wrong number of fields, non-increasing or non-positive frequencies, or a
/// coherence outside [0, 1].
Frf read_frf_csv(const std::string& path);

/// As read_frf_csv, from text; `name` is used in messages.
Frf parse_frf_csv(const std::string& text, const std::string& name);

}  // namespace hydroid::frequency
