// The report directory a person opens: written for a synthetic fit and a synthetic diagnosis, then
// loaded in headless Chromium (offline) to check that it renders without console errors, that every
// image is there and not blank, and that the parameter table shows the fitted values.
#include "ident/report/html_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <regex>
#include <sstream>

#include "ident/core/input_error.h"
#include "ident/params/parameter_set.h"
#include "ident/report/report_builder.h"

namespace hydroid {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kPi = 3.14159265358979323846;

Parameter parameter(const std::string& name, double value, const std::string& unit, bool free,
                    std::optional<double> standard_error, std::optional<double> lower, std::optional<double> upper) {
  Parameter p;
  p.name = name;
  p.value = value;
  p.unit = unit;
  p.free = free;
  p.standard_error = standard_error;
  p.lower = lower;
  p.upper = upper;
  return p;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

fs::path fresh_directory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hydroid_report_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// First-order actuator y' = (K u - y) / tau, explicit Euler at step dt (the "simulator").
std::vector<double> first_order(const std::vector<double>& u, double gain, double tau, double dt) {
  std::vector<double> y(u.size(), 0.0);
  for (std::size_t i = 1; i < u.size(); ++i) y[i] = y[i - 1] + dt * (gain * u[i - 1] - y[i - 1]) / tau;
  return y;
}

// Truth K = 0.1 m, tau = 0.05 s; "fitted" values close to it, as a fit engine would return them.
constexpr double kGainTrue = 0.1, kTauTrue = 0.05;
constexpr double kGainFit = 0.10031, kTauFit = 0.049712;

ReportData synthetic_fit() {
  ReportData report;
  report.title = "Synthetic actuator fit";
  report.kind = ReportKind::kFit;
  report.summary = "First-order actuator y' = (K u - y)/tau fitted to a step-sine experiment; validated on a "
                   "long chirp with a sensor glitch.";
  std::mt19937 rng(11);
  std::normal_distribution<double> position_noise(0.0, 2e-4), pressure_noise(0.0, 0.3e5);

  struct Run {
    std::string name;
    ExperimentRole role;
    double dt, duration;
  };
  for (const Run& run : {Run{"steps.csv", ExperimentRole::kEstimation, 1e-3, 6.0},
                         Run{"chirp.csv", ExperimentRole::kValidation, 1e-4, 20.0}}) {
    const std::size_t n = static_cast<std::size_t>(run.duration / run.dt) + 1;
    std::vector<double> t(n), u(n);
    for (std::size_t i = 0; i < n; ++i) {
      t[i] = run.dt * static_cast<double>(i);
      u[i] = run.role == ExperimentRole::kEstimation
                 ? (std::fmod(t[i], 2.0) < 1.0 ? 0.5 : -0.3) + 0.2 * std::sin(2 * kPi * 3.0 * t[i])
                 : 0.6 * std::sin(2 * kPi * (0.2 + 0.25 * t[i]) * t[i]);
    }
    // Truth made with a finer step than the simulation, so the two differ by discretisation too.
    std::vector<double> u_fine(4 * n);
    for (std::size_t i = 0; i < u_fine.size(); ++i) u_fine[i] = u[i / 4];
    const std::vector<double> y_fine = first_order(u_fine, kGainTrue, kTauTrue, run.dt / 4);
    TimeSeriesComparison y{run.name, run.role, "y", "m", t, std::vector<double>(n), first_order(u, kGainFit, kTauFit, run.dt)};
    TimeSeriesComparison p{run.name, run.role, "pA", "Pa", t, std::vector<double>(n), std::vector<double>(n)};
    for (std::size_t i = 0; i < n; ++i) {
      y.measured[i] = y_fine[4 * i] + position_noise(rng);
      // Chamber pressure following the velocity (a made-up damping load), 60 bar mean.
      const double v = i > 0 ? (y.simulated[i] - y.simulated[i - 1]) / run.dt : 0.0;
      p.simulated[i] = 60e5 + 1.5e6 * v;
      p.measured[i] = 60e5 + 1.5e6 * (i > 0 ? (y_fine[4 * i] - y_fine[4 * i - 4]) / run.dt : 0.0) + pressure_noise(rng);
    }
    if (run.role == ExperimentRole::kValidation) y.measured[n / 3] += 0.02;  // one-sample glitch: +20 mm
    add_comparison(report, y, {{"u", u}});
    add_comparison(report, p, {});
  }

  report.parameters = {
      parameter("K", kGainFit, "m", true, 0.00021, 0.0, 1.0),
      parameter("tau", kTauFit, "s", true, 0.00034, 1e-4, 1.0),
      parameter("leakage", 1e-13, "m^3/(s*Pa)", true, 2e-13, 1e-13, 1e-10),
      parameter("bulk_modulus", 1.4e9, "Pa", false, std::nullopt, std::nullopt, std::nullopt),
  };
  report.correlation_names = {"K", "tau", "leakage"};
  report.correlation_matrix = {{1.0, 0.42, -0.97}, {0.42, 1.0, -0.3}, {-0.97, -0.3, 1.0}};

  FrfComparison frf;
  frf.name = "y/u";
  frf.experiment = "sweep.csv";
  frf.input = "u";
  frf.output = "y";
  frf.unit = "m/1";
  std::normal_distribution<double> frf_noise(0.0, 0.03);
  for (int i = 0; i < 120; ++i) {
    const double f = 0.2 * std::pow(10.0, 2.7 * i / 119.0);  // 0.2 .. 100 Hz
    const std::complex<double> s(0.0, 2 * kPi * f);
    const std::complex<double> truth = kGainTrue / (1.0 + s * kTauTrue) * std::exp(-s * 0.002);
    frf.frequency.push_back(f);
    frf.measured.push_back(truth * std::complex<double>(1.0 + frf_noise(rng), frf_noise(rng)));
    frf.coherence.push_back(std::clamp(0.99 - 0.4 * std::pow(f / 100.0, 2.0) - std::fabs(frf_noise(rng)), 0.0, 1.0));
    frf.model.push_back(kGainFit / (1.0 + s * kTauFit) * std::exp(-s * 0.002));
  }
  report.frequency_responses.push_back(frf);

  report.provenance.datasets = {{"datasets/synthetic/steps.csv", std::string(64, 'a')},
                                {"datasets/synthetic/chirp.csv", std::string(64, 'b')}};
  report.provenance.configuration = nlohmann::json::parse(
      R"({"model": "actuator", "free": ["K", "tau", "leakage"], "solver": {"max_iterations": 100}, "note": "<b>&"})");
  report.provenance.command_line = "hydroid fit config.json --report out";
  report.provenance.created = "2026-12-12T22:00:00Z";
  return report;
}

ReportData synthetic_diagnosis() {
  ReportData report;
  report.title = "Synthetic diagnosis: unmodelled Coulomb friction";
  report.kind = ReportKind::kDiagnosis;
  std::mt19937 rng(12);
  std::normal_distribution<double> force_noise(0.0, 40.0);
  const double coulomb = 400.0;  // N, the effect the model lacks
  const std::size_t n = 20000;
  const double dt = 1e-3;
  Diagnostic friction;
  friction.name = "friction step at v = 0";
  friction.score = 31.4;
  friction.score_name = "step / noise";
  friction.finding = "The force residual jumps by about 800 N where the velocity changes sign: Coulomb friction "
                     "of about 400 N is missing from the model.";
  friction.x_label = "velocity v";
  friction.x_unit = "m/s";
  friction.y_label = "residual of F";
  friction.y_unit = "N";
  BeforeAfterComparison ba;
  ba.experiment = "validation.csv";
  ba.signal = "F";
  ba.unit = "N";
  ba.before_label = "current model";
  ba.after_label = "with coulomb_friction";
  for (std::size_t i = 0; i < n; ++i) {
    const double t = dt * static_cast<double>(i);
    const double v = 0.08 * std::sin(2 * kPi * 0.5 * t);
    const double load = 2000.0 + 5000.0 * std::sin(2 * kPi * 0.5 * t + 0.7);
    const double friction_force = coulomb * std::tanh(v / 1e-3);
    friction.x.push_back(v);
    friction.y.push_back(friction_force + force_noise(rng));
    ba.t.push_back(t);
    ba.measured.push_back(load + friction_force + force_noise(rng));
    ba.before.push_back(load);
    ba.after.push_back(load + 0.97 * friction_force);
  }
  // Binned mean of the residual over 24 velocity bins.
  const int bins = 24;
  std::vector<double> sum(bins, 0.0);
  std::vector<int> count(bins, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int b = std::clamp(static_cast<int>((friction.x[i] + 0.08) / 0.16 * bins), 0, bins - 1);
    sum[static_cast<std::size_t>(b)] += friction.y[i];
    ++count[static_cast<std::size_t>(b)];
  }
  for (int b = 0; b < bins; ++b) {
    if (count[static_cast<std::size_t>(b)] == 0) continue;
    friction.binned_x.push_back(-0.08 + (b + 0.5) * 0.16 / bins);
    friction.binned_y.push_back(sum[static_cast<std::size_t>(b)] / count[static_cast<std::size_t>(b)]);
  }
  Diagnostic delay;
  delay.name = "delay between u and y";
  delay.score = 1.2;
  delay.score_name = "peak / band";
  delay.finding = "No significant delay.";
  delay.x_label = "lag";
  delay.x_unit = "s";
  delay.y_label = "cross-correlation";
  delay.y_unit = "1";
  delay.connect = true;
  for (int k = -20; k <= 20; ++k) {
    delay.x.push_back(k * 1e-3);
    delay.y.push_back(0.01 * std::sin(k));
  }
  report.diagnostics = {delay, friction};  // ranked by score in the page
  report.candidates = {
      {"transport_delay", "T_d = 0.4 ms", 81.3, 81.6, -3.1, "ΔAIC", false},
      {"coulomb_friction", "F_c = 398 N", 81.3, 96.2, -5210.0, "ΔAIC", true},
      {"leakage", "C_L = 2e-13 m^3/(s Pa)", 81.3, 81.2, 1.8, "ΔAIC", false},
  };
  report.before_after.push_back(ba);
  report.provenance.datasets = {{"validation.csv", std::string(64, 'c')}};
  report.provenance.configuration = nlohmann::json{{"diagnose", {{"effects", {"coulomb_friction", "transport_delay", "leakage"}}}}};
  return report;
}

// ---------------------------------------------------------------------------------------------
// Headless Chromium

const char* kChromium = "/usr/bin/chromium";

bool chromium_available() { return ::access(kChromium, X_OK) == 0; }

struct BrowserRun {
  int status = -1;
  std::string output;  ///< --dump-dom: the DOM after load
  std::string log;     ///< stderr with --enable-logging=stderr
};

// Runs Chromium once on `page` with a fresh profile; `mode` is "--dump-dom" or "--screenshot=...".
BrowserRun run_chromium(const fs::path& page, const std::string& mode, const fs::path& work) {
  static int run = 0;
  const fs::path profile = work / ("profile_" + std::to_string(++run));
  fs::create_directories(profile);
  const fs::path out = work / ("out_" + std::to_string(run) + ".txt");
  const fs::path err = work / ("err_" + std::to_string(run) + ".txt");
  const std::string command =
      std::string("timeout 90 ") + kChromium +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking"
      " --disable-component-update --disable-sync --user-data-dir=" + profile.string() +
      " --enable-logging=stderr --v=0 --allow-file-access-from-files --hide-scrollbars"
      " --window-size=1100,1400 --virtual-time-budget=5000 " + mode + " 'file://" + page.string() + "' > " +
      out.string() + " 2> " + err.string();
  BrowserRun result;
  result.status = std::system(command.c_str());
  result.output = read_text(out);
  result.log = read_text(err);
  return result;
}

// Console messages Chromium logged for the page ("...:CONSOLE(12)] "message", source: ...").
std::vector<std::string> console_lines(const std::string& log) {
  std::vector<std::string> lines;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    if (line.find("CONSOLE") != std::string::npos) lines.push_back(line);
  }
  return lines;
}

// The report page plus a script that checks every image by drawing it to a canvas. The report
// itself has no scripts; the check runs from a copy beside it so relative paths resolve the same.
fs::path write_check_page(const fs::path& report_dir) {
  std::string html = read_text(report_dir / "index.html");
  const std::string script = R"JS(<script>
window.addEventListener('load', function () {
  var result = {images: [], warningVisible: false};
  var w = document.getElementById('warnings');
  result.warningVisible = !!w && w.offsetHeight > 0;
  for (var i = 0; i < document.images.length; i++) {
    var im = document.images[i];
    var r = {src: im.getAttribute('src'), width: im.naturalWidth, height: im.naturalHeight, nonBackground: -1};
    try {
      var c = document.createElement('canvas');
      c.width = im.naturalWidth; c.height = im.naturalHeight;
      var g = c.getContext('2d');
      g.drawImage(im, 0, 0);
      var d = g.getImageData(0, 0, c.width, c.height).data;
      var n = 0;
      for (var p = 0; p < d.length; p += 4) {
        if (Math.abs(d[p] - d[0]) + Math.abs(d[p + 1] - d[1]) + Math.abs(d[p + 2] - d[2]) > 48) n++;
      }
      r.nonBackground = n;
    } catch (e) { r.error = String(e); }
    result.images.push(r);
  }
  var out = document.createElement('pre');
  out.id = 'image-check';
  out.textContent = JSON.stringify(result);
  document.body.appendChild(out);
});
</script>
)JS";
  const std::size_t at = html.rfind("</body>");
  html.insert(at == std::string::npos ? html.size() : at, script);
  const fs::path check = report_dir / "check.html";
  std::ofstream(check) << html;
  return check;
}

nlohmann::json image_check(const std::string& dom) {
  const std::size_t begin = dom.find("<pre id=\"image-check\">");
  if (begin == std::string::npos) return nullptr;
  const std::size_t start = begin + std::string("<pre id=\"image-check\">").size();
  std::string text = dom.substr(start, dom.find("</pre>", start) - start);
  // The DOM serialiser escapes &, < and > in text.
  for (const auto& [entity, c] : std::vector<std::pair<std::string, std::string>>{{"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}}) {
    for (std::size_t at = text.find(entity); at != std::string::npos; at = text.find(entity, at + 1)) text.replace(at, entity.size(), c);
  }
  return nlohmann::json::parse(text);
}

// name -> displayed value text and data-value of each parameter row in the DOM.
std::map<std::string, std::pair<std::string, double>> parameter_rows(const std::string& dom) {
  std::map<std::string, std::pair<std::string, double>> rows;
  const std::regex row(R"RE(<tr class="param (?:free|fixed)" data-name="([^"]*)"><td>[^<]*</td><td class="num value" data-value="([^"]*)">([^<]*)</td>)RE");
  for (auto it = std::sregex_iterator(dom.begin(), dom.end(), row); it != std::sregex_iterator(); ++it) {
    rows[(*it)[1]] = {(*it)[3], std::stod((*it)[2])};
  }
  return rows;
}

// Every src and href in the page is relative and local (the directory can be moved, no network).
void expect_relative_local_links(const std::string& html) {
  const std::regex link(R"RE((?:src|href)="([^"]*)")RE");
  int links = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator(); ++it) {
    const std::string target = (*it)[1];
    ++links;
    EXPECT_TRUE(target.rfind("#", 0) == 0 || target.rfind("img/", 0) == 0 || target.rfind("data/", 0) == 0)
        << "link not relative to the report: " << target;
  }
  EXPECT_GT(links, 0);
  EXPECT_THAT(html, Not(HasSubstr("http://")));
  EXPECT_THAT(html, Not(HasSubstr("https://")));
  EXPECT_THAT(html, Not(HasSubstr("<script")));
  EXPECT_THAT(html, Not(HasSubstr("<link")));
}

// Loads the report (taking a screenshot when `screenshot` is not empty, else dumping its DOM) and
// its check copy; asserts no console errors and no blank or missing image. Returns the check copy's
// dumped DOM (the report's DOM plus the check result).
std::string check_in_browser(const fs::path& report_dir, std::size_t expected_images, const fs::path& work,
                             const fs::path& screenshot = {}) {
  const BrowserRun page = run_chromium(report_dir / "index.html",
                                       screenshot.empty() ? "--dump-dom" : "--screenshot=" + screenshot.string(), work);
  EXPECT_EQ(page.status, 0) << page.log;
  if (screenshot.empty()) {
    EXPECT_THAT(page.output, HasSubstr("</html>"));
  }
  for (const std::string& line : console_lines(page.log)) ADD_FAILURE() << "console: " << line;
  const BrowserRun check = run_chromium(write_check_page(report_dir), "--dump-dom", work);
  EXPECT_EQ(check.status, 0) << check.log;
  for (const std::string& line : console_lines(check.log)) ADD_FAILURE() << "console: " << line;
  const nlohmann::json result = image_check(check.output);
  EXPECT_FALSE(result.is_null()) << "check script did not run; DOM tail: "
                                 << check.output.substr(check.output.size() > 400 ? check.output.size() - 400 : 0);
  if (result.is_null()) return check.output;
  EXPECT_EQ(result["images"].size(), expected_images);
  for (const nlohmann::json& image : result["images"]) {
    const std::string src = image["src"];
    EXPECT_GT(image["width"].get<int>(), 0) << src << " did not load";
    EXPECT_FALSE(image.contains("error")) << src << ": " << image.value("error", "");
    // A plot with axes, labels and curves differs from its background in well over 1 % of pixels.
    const int pixels = image["width"].get<int>() * image["height"].get<int>();
    EXPECT_GT(image["nonBackground"].get<int>(), pixels / 100) << src << " looks blank";
  }
  fs::remove(report_dir / "check.html");
  return check.output;
}

// ---------------------------------------------------------------------------------------------

class HtmlReport : public ::testing::Test {
 protected:
  void SetUp() override { work_ = fresh_directory(::testing::UnitTest::GetInstance()->current_test_info()->name()); }
  // Set HYDROID_KEEP_TEST_OUTPUT=1 to keep the reports (and the screenshot) for a look.
  void TearDown() override {
    if (std::getenv("HYDROID_KEEP_TEST_OUTPUT") != nullptr) {
      std::cout << "report test output kept in " << work_ << "\n";
    } else {
      std::error_code ignored;
      fs::remove_all(work_, ignored);
      fs::remove(work_.parent_path(), ignored);  // only succeeds once empty
    }
  }
  fs::path work_;
};

TEST_F(HtmlReport, FitReportRendersOfflineWithEveryPlotAndTheFittedValues) {
  const ReportData data = synthetic_fit();
  const fs::path dir = work_ / "fit_report";
  std::ostringstream warnings;
  ReportOptions options;
  options.gnuplot = "/usr/bin/gnuplot";
  options.warnings = &warnings;
  if (::access(options.gnuplot.c_str(), X_OK) != 0) GTEST_SKIP() << "gnuplot not installed at /usr/bin/gnuplot";
  const ReportResult result = write_report(data, dir.string(), options);
  EXPECT_TRUE(result.plots_drawn) << (result.warnings.empty() ? "" : result.warnings.front());
  EXPECT_TRUE(result.warnings.empty()) << warnings.str();
  // 4 time series + 6 correlation plots (2 residual autocorrelations with u, 2 without) + heat map + Bode.
  EXPECT_EQ(result.images, 4u + 6u + 1u + 1u);
  EXPECT_EQ(result.index_html, (dir / "index.html").string());
  for (const fs::directory_entry& e : fs::directory_iterator(work_)) {
    EXPECT_THAT(e.path().filename().string(), Not(HasSubstr(".tmp-"))) << "temporary directory left behind";
  }

  const std::string html = read_text(dir / "index.html");
  expect_relative_local_links(html);
  EXPECT_THAT(html, HasSubstr("<td class=\"hash\">" + std::string(64, 'a') + "</td>"));
  EXPECT_THAT(html, HasSubstr("&quot;max_iterations&quot;: 100"));          // pretty JSON, escaped
  EXPECT_THAT(html, HasSubstr("&lt;b&gt;&amp;"));                             // user text never becomes markup
  EXPECT_THAT(html, HasSubstr("at bound"));                                  // leakage sits on its lower bound
  EXPECT_THAT(html, HasSubstr("Long record: drawn as the min/max envelope of 200001 samples"));
  // The 20 mm glitch in the validation record survives decimation into the plotted data (display mm).
  const std::string validation_y = read_text(dir / "data" / "ts_003.dat");
  EXPECT_THAT(validation_y, HasSubstr("chirp.csv: y (validation) [mm]"));
  bool glitch = false;
  {
    const TimeSeriesComparison& chirp_y = data.time_series[2];
    const std::size_t at = chirp_y.t.size() / 3;
    std::istringstream in(validation_y.substr(0, validation_y.find("# simulated")));
    for (std::string line; std::getline(in, line);) {
      double t = 0, v = 0;
      if (line.empty() || line[0] == '#' || std::sscanf(line.c_str(), "%lf %lf", &t, &v) != 2) continue;
      glitch = glitch || (t == chirp_y.t[at] && std::fabs(v - chirp_y.measured[at] / 1e-3) < 1e-9);
    }
  }
  EXPECT_TRUE(glitch) << "spike missing from the decimated validation data";
  EXPECT_TRUE(fs::exists(dir / "data" / "plots.gp"));

  if (!chromium_available()) GTEST_SKIP() << "chromium not installed at " << kChromium << "; browser checks skipped";
  // The screenshot (for the README; kept with HYDROID_KEEP_TEST_OUTPUT) is taken on the report itself.
  const fs::path shot = work_ / "fit_report.png";
  const std::string dom = check_in_browser(dir, result.images, work_, shot);
  EXPECT_GT(fs::exists(shot) ? fs::file_size(shot) : 0u, 20000u);
  const auto rows = parameter_rows(dom);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows.at("K").second, kGainFit);  // data-value round-trips exactly
  EXPECT_EQ(rows.at("K").first, "0.10031");  // shown with 6 significant digits
  EXPECT_EQ(rows.at("tau").second, kTauFit);
  EXPECT_EQ(rows.at("tau").first, "0.049712");
  EXPECT_EQ(rows.at("bulk_modulus").first, "1.4e+09");
  EXPECT_NEAR(std::stod(rows.at("leakage").first), 1e-13, 1e-19);

}

TEST_F(HtmlReport, DiagnosisReportShowsRankedCandidatesAndDiagnosticPlots) {
  const ReportData data = synthetic_diagnosis();
  const fs::path dir = work_ / "diagnosis_report";
  ReportOptions options;
  options.gnuplot = "/usr/bin/gnuplot";
  if (::access(options.gnuplot.c_str(), X_OK) != 0) GTEST_SKIP() << "gnuplot not installed at /usr/bin/gnuplot";
  const ReportResult result = write_report(data, dir.string(), options);
  EXPECT_TRUE(result.plots_drawn);
  EXPECT_EQ(result.images, 3u);  // two diagnostics + before/after
  const std::string html = read_text(dir / "index.html");
  expect_relative_local_links(html);
  // Ranked by gain: coulomb_friction (+14.9) first, then transport_delay (+0.3), leakage (-0.1) last.
  const std::size_t coulomb = html.find("data-effect=\"coulomb_friction\"");
  const std::size_t delay = html.find("data-effect=\"transport_delay\"");
  const std::size_t leakage = html.find("data-effect=\"leakage\"");
  ASSERT_NE(coulomb, std::string::npos);
  EXPECT_LT(coulomb, delay);
  EXPECT_LT(delay, leakage);
  EXPECT_THAT(html, HasSubstr("<td class=\"num gain\">+14.90</td>"));
  EXPECT_THAT(html, HasSubstr("<td class=\"num gain\">-0.10</td>"));
  // Diagnostics ranked by score: the friction step (31.4) before the delay check (1.2).
  EXPECT_LT(html.find("id=\"fig-diag_001\""), html.find("id=\"fig-diag_002\""));
  EXPECT_LT(html.find("<td>friction step at v = 0</td>"), html.find("<td>delay between u and y</td>"));
  // The scatter is plotted in display units (mm/s) with the binned mean as a second block.
  const std::string scatter = read_text(dir / "data" / "diag_001.dat");
  EXPECT_THAT(scatter, HasSubstr("x [mm/s], y [N]"));
  EXPECT_THAT(scatter, HasSubstr("# binned mean"));
  // Before/after metrics: the friction term raises the validation fit.
  EXPECT_THAT(html, HasSubstr("<td>with coulomb_friction</td>"));

  if (!chromium_available()) GTEST_SKIP() << "chromium not installed at " << kChromium << "; browser checks skipped";
  const std::string dom = check_in_browser(dir, result.images, work_);
  EXPECT_THAT(dom, HasSubstr("Candidate effects"));
}

TEST_F(HtmlReport, WithoutGnuplotTheReportHasTablesAndAVisibleWarning) {
  const ReportData data = synthetic_fit();
  const fs::path dir = work_ / "no_gnuplot";
  std::ostringstream warnings;
  ReportOptions options;
  options.gnuplot = (work_ / "no-such-gnuplot").string();
  options.warnings = &warnings;
  const ReportResult result = write_report(data, dir.string(), options);
  EXPECT_FALSE(result.plots_drawn);
  EXPECT_EQ(result.images, 0u);
  ASSERT_EQ(result.warnings.size(), 1u);
  EXPECT_THAT(result.warnings[0], HasSubstr("gnuplot not found"));
  EXPECT_THAT(warnings.str(), HasSubstr("hydroid: warning: report " + dir.string() + ": plots not drawn"));
  const std::string html = read_text(dir / "index.html");
  EXPECT_THAT(html, HasSubstr("<div class=\"warning\" id=\"warnings\">"));
  EXPECT_THAT(html, HasSubstr("gnuplot not found"));
  EXPECT_THAT(html, Not(HasSubstr("<img")));
  EXPECT_THAT(html, HasSubstr("data-value=\"0.10031\""));  // tables are all there
  EXPECT_THAT(html, HasSubstr("<table class=\"correlation\">"));
  EXPECT_THAT(html, HasSubstr("<a href=\"data/ts_001.dat\">"));  // data to draw later
  EXPECT_TRUE(fs::exists(dir / "data" / "ts_001.dat"));
  EXPECT_TRUE(fs::exists(dir / "data" / "ts_001.gp"));
  EXPECT_TRUE(fs::is_empty(dir / "img"));
  expect_relative_local_links(html);

  if (!chromium_available()) GTEST_SKIP() << "chromium not installed at " << kChromium << "; browser checks skipped";
  const BrowserRun check = run_chromium(write_check_page(dir), "--dump-dom", work_);
  for (const std::string& line : console_lines(check.log)) ADD_FAILURE() << "console: " << line;
  const nlohmann::json r = image_check(check.output);
  ASSERT_FALSE(r.is_null());
  EXPECT_TRUE(r["warningVisible"].get<bool>());
  EXPECT_TRUE(r["images"].empty());
}

TEST_F(HtmlReport, ExistingDirectoryIsRefusedWithoutForceAndReplacedWithIt) {
  ReportData data;
  data.title = "tiny";
  data.parameters = {parameter("K", 1.5, "m", true, 0.1, std::nullopt, std::nullopt)};
  const fs::path dir = work_ / "existing";
  fs::create_directories(dir);
  std::ofstream(dir / "keep.txt") << "old";
  ReportOptions options;
  options.warnings = nullptr;
  try {
    write_report(data, dir.string(), options);
    ADD_FAILURE() << "existing directory overwritten without force";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(dir.string()));
    EXPECT_THAT(e.what(), HasSubstr("use --force"));
  }
  EXPECT_TRUE(fs::exists(dir / "keep.txt"));
  options.force = true;
  write_report(data, (dir.string() + "/"), options);  // trailing slash names the same directory
  EXPECT_FALSE(fs::exists(dir / "keep.txt"));
  EXPECT_THAT(read_text(dir / "index.html"), HasSubstr("data-value=\"1.5\""));
  for (const fs::directory_entry& e : fs::directory_iterator(work_)) {
    EXPECT_EQ(e.path().filename(), "existing") << "left behind: " << e.path();
  }
  EXPECT_THROW(write_report(data, (work_ / "missing" / "report").string(), options), InputError);
  EXPECT_THROW(check_report_directory(dir.string(), false), InputError);
  EXPECT_NO_THROW(check_report_directory(dir.string(), true));
  EXPECT_NO_THROW(check_report_directory((work_ / "new").string(), false));
  options.plot_buckets = 0;
  EXPECT_THROW(write_report(data, (work_ / "x").string(), options), InputError);
}

// Degenerate numbers a real fit can produce must still give a complete report: every plot that has
// something to show is drawn (gnuplot aborts a script on e.g. an all-undefined data set, so those are
// not handed to it), and what cannot be shown is said in the page.
TEST_F(HtmlReport, DegenerateDataStillGivesACompleteReport) {
  if (::access("/usr/bin/gnuplot", X_OK) != 0) GTEST_SKIP() << "gnuplot not installed at /usr/bin/gnuplot";
  const double nan = std::nan("");
  ReportData data;
  data.title = "degenerate";
  std::vector<double> t{0.0, 0.1, 0.2, 0.3};
  data.time_series.push_back({"flat.csv", ExperimentRole::kEstimation, "pA", "Pa", t, {1e5, 1e5, 1e5, 1e5}, {1e5, 1e5, 1e5, 1e5}});
  data.time_series.push_back({"gaps.csv", ExperimentRole::kValidation, "y", "m", t, {nan, 0.1, nan, 0.2}, {0.0, nan, 0.1, 0.2}});
  data.time_series.push_back({"empty.csv", ExperimentRole::kValidation, "y", "m", t, {nan, nan, nan, nan}, {nan, nan, nan, nan}});
  data.time_series.push_back({"short.csv", ExperimentRole::kValidation, "y", "m", t, {0.1}, {0.1}});
  add_residual_correlations(data, "flat.csv", "pA", {0.0, 0.0, 0.0, 0.0}, {{"u", {1.0, 1.0, 1.0, 1.0}}}, 0.1);
  data.parameters = {parameter("a", 0.0, "1", true, std::nullopt, 0.0, 0.0)};
  data.correlation_names = {"a", "b"};
  data.correlation_matrix = {{1.0, nan}, {nan, 1.0}};
  FrfComparison frf;
  frf.name = "zero";
  frf.frequency = {0.0, 1.0, 2.0};
  frf.measured = {0.0, 0.0, {1.0, 1.0}};
  frf.coherence = {nan, 0.5, 0.9};
  data.frequency_responses.push_back(frf);
  Diagnostic d;
  d.name = "one point";
  d.x = {0.0};
  d.y = {1.0};
  data.diagnostics.push_back(d);
  std::ostringstream warnings;
  ReportOptions options;
  options.gnuplot = "/usr/bin/gnuplot";
  options.warnings = &warnings;
  const fs::path dir = work_ / "degenerate";
  const ReportResult result = write_report(data, dir.string(), options);
  // Drawn: flat, gaps, 2 correlations, heat map, Bode, diagnostic; not: empty (nothing finite), short.
  EXPECT_EQ(result.images, 7u) << warnings.str();
  EXPECT_TRUE(result.plots_drawn) << warnings.str();
  ASSERT_EQ(result.warnings.size(), 1u) << warnings.str();
  EXPECT_THAT(result.warnings[0], HasSubstr("short.csv: y (validation)': t, measured and simulated differ in length"));
  const std::string html = read_text(dir / "index.html");
  EXPECT_THAT(html, HasSubstr("empty.csv: y (validation): no finite samples to plot."));
  EXPECT_THAT(html, HasSubstr("<td class=\"num\">&ndash;</td>"));  // NaN correlation shown as a dash
  for (const fs::directory_entry& e : fs::directory_iterator(dir / "img")) EXPECT_GT(fs::file_size(e.path()), 1000u);
}

// A relative report path (as typed on the command line): gnuplot runs inside the report directory,
// its messages go to data/gnuplot.log, not to the terminal.
TEST_F(HtmlReport, RelativeReportDirectoryAndGnuplotFoundInPath) {
  if (::access("/usr/bin/gnuplot", X_OK) != 0) GTEST_SKIP() << "gnuplot not installed at /usr/bin/gnuplot";
  ReportData data;
  data.time_series.push_back({"flat.csv", ExperimentRole::kEstimation, "pA", "Pa", {0.0, 1.0}, {1e5, 1e5}, {1e5, 1e5}});
  const fs::path previous = fs::current_path();
  fs::current_path(work_);
  ReportOptions options;
  options.gnuplot = "gnuplot";  // looked up in PATH
  options.warnings = nullptr;
  ReportResult result;
  EXPECT_NO_THROW(result = write_report(data, "relative", options));
  fs::current_path(previous);
  EXPECT_TRUE(result.plots_drawn);
  EXPECT_EQ(result.images, 1u);
  EXPECT_TRUE(fs::exists(work_ / "relative" / "img" / "ts_001.png"));
  // flat data: gnuplot warns about the empty y range, into the log
  EXPECT_THAT(read_text(work_ / "relative" / "data" / "gnuplot.log"), HasSubstr("empty y range"));
}

// ---------------------------------------------------------------------------------------------
// Reports written by the command line on real runs: a bundled fit and a diagnosis.

int run_hydroid(const std::string& arguments, const fs::path& log) {
  const std::string command = std::string(HYDROID_BINARY) + " " + arguments + " > " + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::size_t images_in(const fs::path& dir) {
  std::size_t n = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir / "img")) n += e.path().extension() == ".png";
  return n;
}

TEST_F(HtmlReport, BundledFitReportFromTheCommandLine) {
  if (::access("/usr/bin/gnuplot", X_OK) != 0) GTEST_SKIP() << "gnuplot not installed at /usr/bin/gnuplot";
  const fs::path dir = work_ / "bundled_fit";
  const fs::path params = work_ / "friction.params.json";
  ASSERT_EQ(run_hydroid("fit " + std::string(HYDROID_SOURCE_DIR) + "/fits/friction_example.json -o " + params.string() +
                            " --report " + dir.string(),
                        work_ / "fit.log"),
            0)
      << read_text(work_ / "fit.log");
  const std::string html = read_text(dir / "index.html");
  expect_relative_local_links(html);
  EXPECT_THAT(html, HasSubstr("friction_estimation.csv"));
  EXPECT_THAT(html, HasSubstr("friction_validation.csv"));
  const ParameterSet set = read_parameter_set(params.string());
  if (!chromium_available()) GTEST_SKIP() << "chromium not installed at " << kChromium << "; browser checks skipped";
  const auto rows = parameter_rows(check_in_browser(dir, images_in(dir), work_));
  ASSERT_EQ(rows.count("friction.coulomb_force"), 1u);
  // The table shows the value the parameter file holds (data-value round-trips exactly).
  EXPECT_EQ(rows.at("friction.coulomb_force").second, set.value("friction.coulomb_force"));
  EXPECT_EQ(rows.at("friction.static_force").second, set.value("friction.static_force"));
}

TEST_F(HtmlReport, DiagnosisReportFromTheCommandLine) {
  if (::access("/usr/bin/gnuplot", X_OK) != 0) GTEST_SKIP() << "gnuplot not installed at /usr/bin/gnuplot";
  // Actuator data with Coulomb friction (2 kN) hidden, an estimation and a validation run, made by
  // hydroid generate; the baseline has no friction. Three candidates keep the test short (the
  // diagnosis itself is tested in tests/diagnosis).
  auto spec = [&](const std::string& name, const std::string& input, int seed) {
    const fs::path path = work_ / (name + ".spec.json");
    std::ofstream(path) << R"({"name": ")" << name << R"(", "system": "actuator",
  "parameters": {"friction.coulomb_force": 2000.0}, "effects": {"coulomb_friction": true},
  "duration": 1.5, "sample_rate": 400, "seed": )" << seed << R"(, "inputs": {"u": )" << input << R"(},
  "sensors": {"y": {"noise": 1e-5}, "pA": {"noise": 2e4}, "pB": {"noise": 2e4}}})";
    EXPECT_EQ(run_hydroid("generate " + path.string() + " -o " + work_.string(), work_ / (name + ".log")), 0)
        << read_text(work_ / (name + ".log"));
  };
  spec("estimation", R"({"type": "multisine", "amplitude": 0.05, "f_min": 0.5, "f_max": 8})", 11);
  spec("validation", R"({"type": "sine", "amplitude": 0.05, "frequency": 1.3})", 12);
  const fs::path config = work_ / "diagnose.json";
  std::ofstream(config) << R"({"model": "system", "options": {"system": "actuator", "effects": []},
  "experiments": ["estimation.csv"], "validation": ["validation.csv"],
  "free": {"valve.flow_coefficient": {}, "cylinder.bulk_modulus": {}},
  "signals": {"y": {}, "pA": {}, "pB": {}}})";
  const fs::path dir = work_ / "diagnosis";
  ASSERT_EQ(run_hydroid("diagnose " + config.string() + " --max-effects 1 --quiet --candidates coulomb_friction "
                            "--candidates viscous_friction --candidates transport_delay --json " +
                            (work_ / "diagnosis.json").string() + " --report " + dir.string(),
                        work_ / "diagnose.log"),
            0)
      << read_text(work_ / "diagnose.log");
  EXPECT_THAT(read_text(work_ / "diagnose.log"), HasSubstr("missing: coulomb_friction"));
  // The extended model (default output beside the configuration) holds the found friction: 2 kN
  // within 5 % (measured 2008 +- 12 N).
  const ParameterSet extended = read_parameter_set((work_ / "diagnose.extended.params.json").string());
  EXPECT_TRUE(extended.effect("coulomb_friction"));
  EXPECT_NEAR(extended.value("friction.coulomb_force"), 2000.0, 100.0);
  const std::string html = read_text(dir / "index.html");
  expect_relative_local_links(html);
  // Coulomb friction ranks first among the candidates.
  const std::size_t coulomb = html.find("data-effect=\"coulomb_friction\"");
  ASSERT_NE(coulomb, std::string::npos);
  EXPECT_LT(coulomb, html.find("data-effect=\"viscous_friction\""));
  EXPECT_LT(coulomb, html.find("data-effect=\"transport_delay\""));
  if (!chromium_available()) GTEST_SKIP() << "chromium not installed at " << kChromium << "; browser checks skipped";
  const std::string dom = check_in_browser(dir, images_in(dir), work_);
  EXPECT_THAT(dom, HasSubstr("Candidate effects"));
  EXPECT_GT(images_in(dir), 2u);  // diagnostics and the before/after comparison
}

TEST(HtmlEscape, EscapesMarkupCharacters) {
  EXPECT_EQ(html_escape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
}

}  // namespace
}  // namespace hydroid
