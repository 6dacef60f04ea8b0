#include "ident/frequency/frf_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "ident/core/input_error.h"
#include "ident/io/input_file.h"
#include "ident/io/output_file.h"

namespace hydroid::frequency {
namespace {

std::string lower_trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  std::string out = s.substr(b, e - b);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return out;
}

struct Field {
  std::string text;
  int column;  ///< 1-based character column where the field starts
};

std::vector<Field> split(const std::string& line) {
  std::vector<Field> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string::npos ? line.size() : comma;
    fields.push_back({line.substr(start, end - start), int(start) + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::string format_number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.12g", v);
  return buffer;
}

}  // namespace

std::string format_frf_csv(const Frf& frf, const std::string& comment) {
  std::ostringstream out;
  if (!comment.empty()) out << "# " << comment << "\n";
  // Optional columns are written only when known, so a written file always reads back.
  const bool coherence = frf.coherence.size() == frf.size();
  const bool sigma = frf.relative_sigma.size() == frf.size();
  out << "f_Hz,mag_dB,phase_deg,re,im" << (coherence ? ",coherence" : "") << (sigma ? ",rel_sigma" : "") << "\n";
  const std::vector<double> phase = unwrapped_phase_deg(frf.response);
  for (std::size_t k = 0; k < frf.size(); ++k) {
    const std::complex<double> h = frf.response[k];
    out << format_number(frf.frequency[k]) << ',' << format_number(20.0 * std::log10(std::abs(h))) << ','
        << format_number(phase[k]) << ',' << format_number(h.real()) << ',' << format_number(h.imag());
    if (coherence) out << ',' << format_number(frf.coherence[k]);
    if (sigma) out << ',' << format_number(frf.relative_sigma[k]);
    out << "\n";
  }
  return out.str();
}

void write_frf_csv(const std::string& path, const Frf& frf, const std::string& comment, bool force) {
  write_file_atomically(path, format_frf_csv(frf, comment), force);
}

Frf read_frf_csv(const std::string& path) {
  return parse_frf_csv(read_input_file(path, "FRF file", InputFileKind::data), path);
}

Frf parse_frf_csv(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  std::map<std::string, std::size_t> columns;  // canonical name -> field index
  std::size_t field_count = 0;
  bool have_header = false;
  Frf frf;
  std::vector<double> magnitude_db, phase_deg;
  bool use_re_im = false, use_mag_phase = false, has_coherence = false, has_sigma = false;

  auto column_of = [&](const std::vector<std::string>& aliases) -> long {
    for (const auto& a : aliases) {
      auto it = columns.find(a);
      if (it != columns.end()) return long(it->second);
    }
    return -1;
  };
  long c_f = -1, c_re = -1, c_im = -1, c_mag = -1, c_phase = -1, c_coh = -1, c_sigma = -1;

  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string trimmed = lower_trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const std::vector<Field> fields = split(line);
    if (!have_header) {
      for (std::size_t i = 0; i < fields.size(); ++i) {
        const std::string key = lower_trim(fields[i].text);
        if (key.empty()) throw InputError({name, line_number, fields[i].column}, "empty column name in the FRF header");
        if (!columns.emplace(key, i).second)
          throw InputError({name, line_number, fields[i].column}, "duplicate column '" + key + "' in the FRF header");
      }
      field_count = fields.size();
      c_f = column_of({"f_hz", "f", "freq", "frequency", "frequency_hz"});
      c_re = column_of({"re", "real"});
      c_im = column_of({"im", "imag"});
      c_mag = column_of({"mag_db", "magnitude_db"});
      c_phase = column_of({"phase_deg", "phase"});
      c_coh = column_of({"coherence", "coh", "gamma2"});
      c_sigma = column_of({"rel_sigma"});
      if (c_f < 0)
        throw InputError({name, line_number, 1},
                         "FRF header has no frequency column (expected one of f_Hz, f, freq, frequency)");
      use_re_im = c_re >= 0 && c_im >= 0;
      use_mag_phase = !use_re_im && c_mag >= 0 && c_phase >= 0;
      if (!use_re_im && !use_mag_phase)
        throw InputError({name, line_number, 1},
                         "FRF header needs the response as columns re and im, or mag_dB and phase_deg");
      has_coherence = c_coh >= 0;
      has_sigma = c_sigma >= 0;
      have_header = true;
      continue;
    }
    if (fields.size() != field_count) {
      std::ostringstream m;
      m << "expected " << field_count << " comma-separated fields as in the header, found " << fields.size();
      throw InputError({name, line_number, fields.back().column}, m.str());
    }
    auto number = [&](long index, const char* what) {
      const Field& f = fields[std::size_t(index)];
      const std::string t = lower_trim(f.text);
      char* end = nullptr;
      const double v = std::strtod(t.c_str(), &end);
      if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v))
        throw InputError({name, line_number, f.column},
                         std::string("expected a finite number for ") + what + ", found '" + f.text + "'");
      return v;
    };
    const double f = number(c_f, "the frequency [Hz]");
    if (!(f > 0.0)) throw InputError({name, line_number, fields[std::size_t(c_f)].column}, "frequency must be > 0 Hz");
    if (!frf.frequency.empty() && !(f > frf.frequency.back()))
      throw InputError({name, line_number, fields[std::size_t(c_f)].column},
                       "frequencies must be strictly increasing (previous " + format_number(frf.frequency.back()) + ")");
    frf.frequency.push_back(f);
    if (use_re_im) {
      frf.response.emplace_back(number(c_re, "the real part"), number(c_im, "the imaginary part"));
    } else {
      const double mag = std::pow(10.0, number(c_mag, "the magnitude [dB]") / 20.0);
      const double ph = number(c_phase, "the phase [deg]") * 3.14159265358979323846 / 180.0;
      frf.response.push_back(std::polar(mag, ph));
    }
    if (has_coherence) {
      const double g2 = number(c_coh, "the coherence");
      if (!(g2 >= 0.0 && g2 <= 1.0))
        throw InputError({name, line_number, fields[std::size_t(c_coh)].column}, "coherence must be in [0, 1]");
      frf.coherence.push_back(g2);
    }
    if (has_sigma) {
      const double s = number(c_sigma, "rel_sigma");
      if (!(s >= 0.0)) throw InputError({name, line_number, fields[std::size_t(c_sigma)].column}, "rel_sigma must be >= 0");
      frf.relative_sigma.push_back(s);
    }
  }
  if (!have_header) throw InputError({name, line_number, 0}, "FRF file has no header line");
  if (frf.frequency.empty()) throw InputError({name, line_number, 0}, "FRF file has a header but no data lines");
  return frf;
}

}  // namespace hydroid::frequency
