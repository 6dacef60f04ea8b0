// The "Frequency response" section: one Bode plot (magnitude, phase, coherence) per measured
// response with the fitted model's.
#include "ident/report/report_sections.h"

#include <cmath>
#include <complex>
#include <sstream>

#include "ident/report/html_text.h"

namespace hydroid::report_detail {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Phase in degrees, unwrapped along frequency (jumps > 180° removed).
std::vector<double> unwrapped_phase_deg(const std::vector<std::complex<double>>& h) {
  std::vector<double> phase(h.size(), std::nan(""));
  double previous = std::nan("");
  double offset = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (!(std::isfinite(h[i].real()) && std::isfinite(h[i].imag())) || std::abs(h[i]) == 0.0) continue;
    double p = std::arg(h[i]) * 180.0 / kPi + offset;
    if (std::isfinite(previous)) {
      while (p - previous > 180.0) { p -= 360.0; offset -= 360.0; }
      while (p - previous < -180.0) { p += 360.0; offset += 360.0; }
    }
    phase[i] = p;
    previous = p;
  }
  return phase;
}

double magnitude_db(std::complex<double> h) {
  const double a = std::abs(h);
  return a > 0.0 && std::isfinite(a) ? 20.0 * std::log10(a) : std::nan("");
}

}  // namespace

std::string PageSections::frequency() {
  if (data_.frequency_responses.empty()) return "";
  std::ostringstream html;
  for (const FrfComparison& frf : data_.frequency_responses) html << bode_plot(frf);
  return html.str();
}

std::string PageSections::bode_plot(const FrfComparison& frf) {
  const std::string what = frf.experiment.empty() ? frf.name : frf.experiment + ": " + frf.name;
  const std::size_t n = frf.frequency.size();
  const bool has_model = frf.model.size() == n && n > 0;
  const bool has_coherence = frf.coherence.size() == n && n > 0;
  if (frf.measured.size() != n || n == 0) {
    warn("frequency response '" + what + "': frequency and measured differ in length or are empty; not plotted");
    return "<p class=\"noplot\">" + html_escape(what) + ": frequency and measured response differ in length.</p>\n";
  }
  std::vector<double> phase_measured = unwrapped_phase_deg(frf.measured);
  std::vector<double> phase_model = has_model ? unwrapped_phase_deg(frf.model) : std::vector<double>(n, std::nan(""));
  // Shift the model's unwrapped phase by whole turns to start near the measured phase.
  for (std::size_t i = 0; i < n && has_model; ++i) {
    if (std::isfinite(phase_measured[i]) && std::isfinite(phase_model[i])) {
      const double turns = std::round((phase_measured[i] - phase_model[i]) / 360.0);
      for (double& p : phase_model) p += 360.0 * turns;
      break;
    }
  }
  Plot plot;
  plot.stem = plots_.next_stem("bode");
  plot.height = options_.image_width * 3 / 4;
  plot.width = options_.image_width;
  std::ostringstream dat;
  dat << "# " << what << ": f [Hz], |H_meas| [dB], phase_meas [deg], coherence [-], |H_model| [dB], "
         "phase_model [deg]; H in "
      << frf.unit << "\n";
  Range f_range;
  for (std::size_t i = 0; i < n; ++i) {
    const double f = frf.frequency[i];
    if (!(f > 0.0)) continue;  // log axis
    f_range.add(f);
    dat << data_number(f) << ' ' << data_number(magnitude_db(frf.measured[i])) << ' '
        << data_number(phase_measured[i]) << ' ' << data_number(has_coherence ? frf.coherence[i] : std::nan(""))
        << ' ' << data_number(has_model ? magnitude_db(frf.model[i]) : std::nan("")) << ' '
        << data_number(phase_model[i]) << '\n';
  }
  if (!f_range.valid) {
    return "<p class=\"noplot\">" + html_escape(what) + ": no positive frequencies to plot.</p>\n";
  }
  plot.data = dat.str();
  const std::string file = "\"data/" + plot.stem + ".dat\"";
  const std::string unit = frf.unit.empty() ? "" : " re 1 " + frf.unit;
  std::ostringstream gp;
  gp << "set multiplot\nset logscale x\nset format x \"\"\n"
     << "set lmargin at screen 0.10\nset rmargin at screen 0.97\n"
     << "set xrange [" << data_number(f_range.lo) << ":" << data_number(f_range.hi) << "]\n"
     << "set label 1 " << gp_string(what) << " at screen 0.10, screen 0.975 left font \",11\"\n"
     << "set key at screen 0.97, screen 0.995 right top horizontal\n"
     << "set tmargin at screen 0.93\nset bmargin at screen 0.62\n"
     << "set ylabel " << gp_string("magnitude [dB" + unit + "]") << "\n"
     << "plot " << file << " using 1:2 with linespoints lw 1.2 pt 7 ps 0.35 lc rgb \"#1f4e9c\" title \"measured\""
     << (has_model ? ", " + file + " using 1:5 with lines lw 2 lc rgb \"#d62728\" title \"model\"" : std::string())
     << "\nunset label 1\nunset key\n"
     << "set tmargin at screen 0.60\nset bmargin at screen 0.33\n"
     << "set ylabel \"phase [deg]\"\n"
     << "plot " << file << " using 1:3 with linespoints lw 1.2 pt 7 ps 0.35 lc rgb \"#1f4e9c\" notitle"
     << (has_model ? ", " + file + " using 1:6 with lines lw 2 lc rgb \"#d62728\" notitle" : std::string()) << "\n"
     << "set tmargin at screen 0.31\nset bmargin at screen 0.08\n"
     << "set format x \"%g\"\nset xlabel \"frequency f [Hz]\"\n"
     << "set ylabel \"coherence [-]\"\nset yrange [0:1.05]\n";
  if (has_coherence) {
    gp << "plot " << file << " using 1:4 with linespoints lw 1.2 pt 7 ps 0.35 lc rgb \"#2ca02c\" notitle\n";
  } else {
    gp << "set label 2 \"no coherence estimate\" at graph 0.5, graph 0.5 center\n"
       << "plot 2 notitle\n";
  }
  gp << "unset multiplot\n";
  plot.commands = gp.str();
  plot.alt = "Bode plot of " + what;
  plot.caption = "<b>" + html_escape(what) + "</b>: measured frequency response (blue) with coherence (green)" +
                 std::string(has_model ? ", fitted model (red)." : ".") +
                 " Where the coherence is low the measured response is unreliable.";
  return plots_.add(std::move(plot));
}

}  // namespace hydroid::report_detail
