// Input hold on the data side: the default of each standard signal, the sidecar's "hold", a
// configuration's "hold" overriding it, and bad values or keys reported where they were written.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "ident/core/input_error.h"
#include "ident/data/experiment.h"
#include "ident/fit/fit_config.h"
#include "tests/data/temp_files.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;
using testing_data::input_error_message;
using testing_data::write_temp;

const std::string csv = "t,u,theta_ref,pS,valve_cmd\n0,0,0,1e7,0\n0.001,1,0.1,1e7,1\n";

TEST(HoldSidecar, StandardDefaultsWithoutASidecar) {
  const Experiment e = load_experiment(write_temp("hold_default.csv", csv));
  EXPECT_EQ(e.find("u")->hold, InputHold::zero_order);
  EXPECT_EQ(e.find("u")->hold_source, "default for u");
  EXPECT_EQ(e.find("theta_ref")->hold, InputHold::zero_order);
  EXPECT_EQ(e.find("pS")->hold, InputHold::linear);
  EXPECT_EQ(e.find("valve_cmd")->hold, InputHold::linear);
}

TEST(HoldSidecar, SidecarDeclaresPerFileColumnAndTheConfigurationOverrides) {
  write_temp("hold_declared.json", R"({"columns": {"valve_cmd": "u2"}, "hold": {"valve_cmd": "zero_order", "u": "linear"}})");
  const std::string path = write_temp("hold_declared.csv", csv);
  const Experiment e = load_experiment(path);
  EXPECT_EQ(e.find("u2")->hold, InputHold::zero_order);  // key is the file column, not the mapped name
  EXPECT_EQ(e.find("u2")->hold_source, "sidecar");
  EXPECT_EQ(e.find("u")->hold, InputHold::linear);

  const std::string config = R"({"model": "friction_force_balance", "experiments": [
    {"path": ")" + path + R"(", "hold": {"u": "zero_order", "pS": "zero_order"}}]})";
  const fit::FitConfig c = fit::parse_fit_config(config, "/tmp/hold_config.json");
  const Experiment o = load_experiment(c.experiments[0].path, c.experiments[0].options);
  EXPECT_EQ(o.find("u")->hold, InputHold::zero_order);
  EXPECT_EQ(o.find("u")->hold_source, "configuration");
  EXPECT_EQ(o.find("pS")->hold, InputHold::zero_order);
  EXPECT_EQ(o.find("u2")->hold_source, "sidecar");
}

TEST(HoldSidecar, BadValueAndUnknownColumnAreLocated) {
  write_temp("hold_bad.json", "{\n  \"hold\": {\n    \"u\": \"first_order\"}}");
  std::string message = input_error_message([] { load_experiment(write_temp("hold_bad.csv", csv)); });
  EXPECT_THAT(message, HasSubstr("hold_bad.json:3:5"));
  EXPECT_THAT(message, HasSubstr("must be \"zero_order\""));
  EXPECT_THAT(message, HasSubstr("found \"first_order\""));

  write_temp("hold_nocol.json", "{\n  \"hold\": {\n    \"cmd\": \"zero_order\"}}");
  message = input_error_message([] { load_experiment(write_temp("hold_nocol.csv", csv)); });
  EXPECT_THAT(message, HasSubstr("hold_nocol.json:3:5"));
  EXPECT_THAT(message, HasSubstr("key 'cmd' names no column"));

  const std::string config = "{\"model\": \"friction_force_balance\", \"experiments\": [\n"
                             "  {\"path\": \"x.csv\", \"hold\": {\n \"u\": \"held\"}}]}";
  message = input_error_message([&] { fit::parse_fit_config(config, "/tmp/hold_bad_config.json"); });
  EXPECT_THAT(message, HasSubstr("/tmp/hold_bad_config.json:3:"));
  EXPECT_THAT(message, HasSubstr("/experiments/0/hold/u"));
}

}  // namespace
}  // namespace hydroid
