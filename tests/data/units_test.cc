// The unit table: known factors, lookups, and the README / docs tables generated from it.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "ident/data/units.h"

namespace hydroid {
namespace {

double factor(const std::string& name) {
  const UnitScale* unit = find_unit(name);
  EXPECT_NE(unit, nullptr) << name;
  return unit ? unit->factor : 0.0;
}

TEST(Units, FactorsAreTheDefinitions) {
  EXPECT_EQ(factor("Pa"), 1.0);
  EXPECT_EQ(factor("kPa"), 1e3);
  EXPECT_EQ(factor("bar"), 1e5);
  EXPECT_EQ(factor("MPa"), 1e6);
  // psi = lbf / in^2 = 0.45359237 kg * 9.80665 m/s^2 / (0.0254 m)^2 (exact definitions)
  EXPECT_NEAR(factor("psi"), 0.45359237 * 9.80665 / (0.0254 * 0.0254), 1e-12);
  EXPECT_EQ(factor("mm"), 1e-3);
  EXPECT_EQ(factor("mm/s"), 1e-3);
  EXPECT_EQ(factor("g"), 9.80665);
  EXPECT_NEAR(factor("l/min") * 60000.0, 1.0, 1e-15);  // 60 000 l/min = 1 m^3/s
  EXPECT_NEAR(factor("deg") * 180.0, std::acos(-1.0), 1e-15);
  EXPECT_EQ(factor("kN"), 1e3);
  EXPECT_EQ(factor("ms"), 1e-3);
  EXPECT_EQ(factor("%"), 1e-2);
  for (const char* same : {"m", "m/s", "m/s^2", "m^3/s", "rad", "N", "s", "V", "A", "1", "-"}) {
    EXPECT_EQ(factor(same), 1.0) << same;
  }
  EXPECT_EQ(find_unit("BAR"), nullptr);  // case matters: mm vs Mm
  EXPECT_EQ(find_unit("degC"), nullptr); // offsets are not supported
}

TEST(Units, EveryStandardSignalHasAnSiUnitInTheTable) {
  for (const auto& signal : standard_signals()) {
    const UnitScale* si = find_unit(signal.si_unit);
    ASSERT_NE(si, nullptr) << signal.name;
    EXPECT_EQ(si->factor, 1.0) << signal.name;
    EXPECT_EQ(si->si_unit, signal.si_unit) << signal.name;
  }
  EXPECT_EQ(find_standard_signal("theta")->si_unit, "rad");
  EXPECT_EQ(find_standard_signal("pressure"), nullptr);
}

// The Markdown tables in docs/data.md (and README.md once it carries the section) are
// generated from the code tables, so docs cannot drift: regenerate with the text this test prints.
std::string signals_markdown() {
  std::string out = "| name | SI unit | meaning |\n|---|---|---|\n";
  for (const auto& s : standard_signals()) out += "| `" + s.name + "` | " + s.si_unit + " | " + s.description + " |\n";
  return out;
}

std::string units_markdown() {
  std::string out = "| unit | SI unit | factor to SI |\n|---|---|---|\n";
  for (const auto& u : unit_table()) {
    char factor_text[32];
    std::snprintf(factor_text, sizeof factor_text, "%.10g", u.factor);
    out += "| `" + u.name + "` | " + u.si_unit + " | " + factor_text + " |\n";
  }
  return out;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(Units, DocsTablesMatchTheCode) {
  for (const std::string file : {"/docs/data.md", "/README.md"}) {
    const std::string text = read(std::string(HYDROID_SOURCE_DIR) + file);
    if (file == "/README.md" && text.find("<!-- data-units-table -->") == std::string::npos) continue;
    EXPECT_THAT(text, ::testing::HasSubstr("<!-- data-signals-table -->\n" + signals_markdown())) << file << "\n"
                                                                                                 << signals_markdown();
    EXPECT_THAT(text, ::testing::HasSubstr("<!-- data-units-table -->\n" + units_markdown())) << file << "\n"
                                                                                             << units_markdown();
  }
}

}  // namespace
}  // namespace hydroid
