// The bundled fleet example (fits/examples/fleet): make_fleet.sh generates 3 rigs x 8 days of short
// actuator records with known parameters (rig B's leakage grows by 2e-12 m^3/(s Pa) a day, rig C's
// viscous friction by 200 N s/m a day, rig A stays put); hydroid batch fits them on 2 threads. The
// summary must name exactly those two drifts, each slope must be the generating one within 3 of
// its standard errors, and the steady rigs' slopes must be within 4 of theirs (the drift threshold).
// The summary page is loaded in headless Chromium, where installed, to check it renders every plot.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "tests/batch/batch_test_files.h"
#include "tests/support/command_line.h"

namespace hydroid {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using batch_test::read;

class Fleet : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("hydroid_fleet_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const fs::path example = fs::path(HYDROID_SOURCE_DIR) / "fits" / "examples" / "fleet";
    for (const char* f : {"fleet.fit.json", "fleet.batch.json"}) fs::copy_file(example / f, dir_ / f);
    const std::string make = "sh " + (example / "make_fleet.sh").string() + " " + HYDROID_BINARY + " " +
                             dir_.string() + " > " + (dir_ / "make.log").string() + " 2>&1";
    ASSERT_EQ(std::system(make.c_str()), 0) << read(dir_ / "make.log");
    run_ = test_support::run_hydroid("batch " + (dir_ / "fleet.batch.json").string() + " --jobs 2");
    summary_ = nlohmann::json::parse(read(dir_ / "results" / "summary.json"));
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static const nlohmann::json& trend(const std::string& parameter, const std::string& rig) {
    for (const auto& t : summary_["trends"])
      if (t["parameter"] == parameter && t["rig"] == rig) return t;
    ADD_FAILURE() << "no trend of " << parameter << " on rig " << rig;
    static const nlohmann::json none;
    return none;
  }

  static fs::path dir_;
  static test_support::CommandRun run_;
  static nlohmann::json summary_;
};
fs::path Fleet::dir_;
test_support::CommandRun Fleet::run_;
nlohmann::json Fleet::summary_;

// One test: each of its parts needs the 24 generated records and their batch, made once.
TEST_F(Fleet, DriftsAreNamedWithTheirSlopesAndPlotted) {
  {
    SCOPED_TRACE("every item fitted");
    EXPECT_EQ(run_.code, 0) << run_.output;
    EXPECT_EQ(summary_["items"], 24);
    EXPECT_EQ(summary_["done"], 24);
    EXPECT_EQ(summary_["failed"], 0);
  }
  {
    SCOPED_TRACE("the summary names the drifting parameter and rig");
    const nlohmann::json expected = nlohmann::json::parse(
        R"([{"parameter": "cylinder.leakage_coefficient", "rig": "B"},
            {"parameter": "friction.viscous_coefficient", "rig": "C"}])");
    EXPECT_EQ(summary_["drifting"], expected) << summary_["trends"].dump(1);
    EXPECT_THAT(run_.output, HasSubstr("drifting: cylinder.leakage_coefficient on rig B (+"));
    EXPECT_THAT(run_.output, HasSubstr("drifting: friction.viscous_coefficient on rig C (+"));
  }
  {
    SCOPED_TRACE("slopes are the generating ones within their standard errors");
    struct Case {
      const char* parameter;
      const char* rig;
      double slope;  // per day, as make_fleet.sh generates
    };
    for (const Case& c : {Case{"cylinder.leakage_coefficient", "B", 2.0e-12},
                          Case{"friction.viscous_coefficient", "C", 200.0}}) {
      const nlohmann::json& t = trend(c.parameter, c.rig);
      const double b = t["slope"], s = t["slope_standard_error"];
      EXPECT_EQ(t["x"], "days since 2026-12-01");
      EXPECT_GT(b, 0.0) << c.parameter;
      EXPECT_GT(b, 10.0 * s) << c.parameter << " " << c.rig;
      EXPECT_LT(std::abs(b - c.slope), 3.0 * s) << c.parameter << " " << c.rig << ": " << b << " +- " << s;
    }
    for (const char* rig : {"A", "B", "C"}) {
      for (const char* p : {"cylinder.leakage_coefficient", "friction.viscous_coefficient", "friction.coulomb_force"}) {
        const bool drifts = (std::string(p) == "cylinder.leakage_coefficient" && std::string(rig) == "B") ||
                            (std::string(p) == "friction.viscous_coefficient" && std::string(rig) == "C");
        if (drifts) continue;
        const nlohmann::json& t = trend(p, rig);
        EXPECT_LT(std::abs(t["slope"].get<double>()), 4.0 * t["slope_standard_error"].get<double>()) << p << " " << rig;
      }
    }
  }
  {
    SCOPED_TRACE("the summary page shows the trends with error bars");
    const fs::path page = dir_ / "results" / "summary" / "index.html";
    const std::string html = read(page);
    EXPECT_THAT(html, HasSubstr("Batch summary"));
    EXPECT_THAT(html, HasSubstr("data-parameter=\"cylinder.leakage_coefficient\" data-rig=\"B\""));
    EXPECT_THAT(html, HasSubstr("<span class=\"flag\">drifting</span>"));
    // One plot per summary parameter, each drawn from error-bar data (value, standard error columns).
    const std::string script = read(dir_ / "results" / "summary" / "data" / "trend_001.gp");
    EXPECT_THAT(script, HasSubstr("using 1:2:3 with yerrorbars"));
    if (::access("/usr/bin/gnuplot", X_OK) == 0) {
      for (const char* img : {"trend_001.png", "trend_002.png", "trend_003.png"})
        EXPECT_GT(fs::file_size(dir_ / "results" / "summary" / "img" / img), 1000u) << img;
    }
    if (::access("/usr/bin/chromium", X_OK) != 0) GTEST_SKIP() << "no /usr/bin/chromium: page not rendered";
    const fs::path profile = dir_ / "chromium-profile";
    const std::string command =
        "timeout 90 /usr/bin/chromium --headless --no-sandbox --disable-gpu --no-first-run "
        "--disable-background-networking --disable-component-update --disable-sync --user-data-dir=" +
        profile.string() + " --allow-file-access-from-files --virtual-time-budget=5000 --dump-dom 'file://" +
        page.string() + "' > " + (dir_ / "dom.html").string() + " 2> " + (dir_ / "chromium.log").string();
    ASSERT_EQ(std::system(command.c_str()), 0) << read(dir_ / "chromium.log");
    const std::string dom = read(dir_ / "dom.html");
    const std::regex image("<img src=\"img/trend_00[1-3]\\.png\"");
    EXPECT_EQ(std::distance(std::sregex_iterator(dom.begin(), dom.end(), image), std::sregex_iterator()), 3) << dom;
    EXPECT_THAT(dom, HasSubstr("Drifting: cylinder.leakage_coefficient on rig B"));
  }
}

}  // namespace
}  // namespace hydroid
