// Unit strings: spellings of one unit compare equal, different units do not, nothing is converted,
// and the Modelica rewriting follows Modelica's unit syntax (factors joined by '.', integer
// exponents after the symbol, one '/').

#include "ident/params/unit_string.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hydroid {
namespace {

struct ModelicaCase {
  const char* ours;
  const char* modelica;  ///< nullptr: not expressible
};

const ModelicaCase kModelicaCases[] = {
    {"Pa", "Pa"},
    {"m^3/s", "m3/s"},
    {"N s/m", "N.s/m"},
    {"N*s/m", "N.s/m"},
    {"N\xC2\xB7s/m", "N.s/m"},  // N·s/m
    {"N.s/m", "N.s/m"},         // already Modelica
    {"rad/s", "rad/s"},
    {"1/s", "1/s"},
    {"s^-1", "1/s"},
    {"-", "1"},
    {"", "1"},
    {"1", "1"},
    {"m^2", "m2"},
    {"m\xC2\xB2", "m2"},  // m²
    {"kg m^2", "kg.m2"},
    {"m^3/(s Pa)", "m3/(s.Pa)"},
    {"Pa/(m^3/s)", "Pa.s/m3"},
    {"kg/m/s", "kg/(m.s)"},
    {"m/s^2", "m/s2"},
    {"kg.m/s2", "kg.m/s2"},  // Modelica's own example
    {"m/m", "1"},
    {"m^3/(s\xC2\xB7Pa^0.5)", nullptr},  // K_v: Pa^0.5 has no Modelica spelling
    {"Pa^(1/2)", nullptr},
    {"\xC2\xB5m", nullptr},  // µm: not ASCII
    {"m^", nullptr},
    {"m//s", nullptr},
    {"(m", nullptr},
    {"%", nullptr},
    {"2 m", nullptr},
};

class ModelicaUnit : public ::testing::TestWithParam<ModelicaCase> {};

TEST_P(ModelicaUnit, RewritesOrRefuses) {
  const ModelicaCase& c = GetParam();
  const auto got = modelica_unit(c.ours);
  if (c.modelica == nullptr) {
    EXPECT_FALSE(got.has_value()) << c.ours << " -> " << got.value_or("");
  } else {
    ASSERT_TRUE(got.has_value()) << c.ours;
    EXPECT_EQ(*got, c.modelica) << c.ours;
  }
}

INSTANTIATE_TEST_SUITE_P(Table, ModelicaUnit, ::testing::ValuesIn(kModelicaCases));

TEST(ParseUnit, RationalExponentsAndCombination) {
  const auto kv = parse_unit("m^3/(s*Pa^0.5)");
  ASSERT_TRUE(kv.has_value());
  ASSERT_EQ(kv->size(), 3u);
  EXPECT_EQ((*kv)[0].symbol, "m");
  EXPECT_EQ((*kv)[0].numerator, 3);
  EXPECT_EQ((*kv)[1].symbol, "s");
  EXPECT_EQ((*kv)[1].numerator, -1);
  EXPECT_EQ((*kv)[2].symbol, "Pa");
  EXPECT_EQ((*kv)[2].numerator, -1);
  EXPECT_EQ((*kv)[2].denominator, 2);

  const auto combined = parse_unit("m^2 s/m");  // m^2 * s / m = m s
  ASSERT_TRUE(combined.has_value());
  ASSERT_EQ(combined->size(), 2u);
  EXPECT_EQ((*combined)[0].symbol, "m");
  EXPECT_EQ((*combined)[0].numerator, 1);

  EXPECT_TRUE(parse_unit("-")->empty());
  EXPECT_FALSE(parse_unit("m^0").has_value());
}

TEST(SameUnit, SpellingsOfOneUnitAreEqualDifferentUnitsAreNot) {
  EXPECT_TRUE(same_unit("N s/m", "N*s/m"));
  EXPECT_TRUE(same_unit("N s/m", "s N/m"));
  EXPECT_TRUE(same_unit("N s/m", "N.s.m-1"));
  EXPECT_TRUE(same_unit("m^3/(s Pa^0.5)", "m^3/(s Pa^(1/2))"));
  EXPECT_TRUE(same_unit("-", "1"));
  EXPECT_TRUE(same_unit("-", ""));
  EXPECT_TRUE(same_unit("1/s", "s^-1"));
  EXPECT_FALSE(same_unit("Pa", "bar"));   // never converted
  EXPECT_FALSE(same_unit("m", "mm"));     // a prefix is a different symbol
  EXPECT_FALSE(same_unit("N s/m", "N/m"));
  EXPECT_FALSE(same_unit("m^3/s", "m^3"));
  EXPECT_FALSE(same_unit("%", "-"));      // '%' does not parse: compared as text
  EXPECT_TRUE(same_unit("%", "%"));
}

}  // namespace
}  // namespace hydroid
