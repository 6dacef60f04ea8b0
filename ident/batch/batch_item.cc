#include "ident/batch/batch_item.h"

#include <chrono>
#include <filesystem>
#include <system_error>

#include "ident/core/input_error.h"
#include "ident/core/run_failure.h"
#include "ident/data/sidecar.h"
#include "ident/diagnosis/diagnose.h"
#include "ident/fit/fit_kind.h"
#include "ident/io/output_file.h"
#include "ident/params/parameter_set.h"

namespace hydroid::batch {
namespace {

namespace fs = std::filesystem;

/// `recording` as a configuration file in `config_path`'s folder would name it.
std::string relative_to_configuration(const std::string& recording, const std::string& config_path) {
  // absolute() before parent_path(): "template.fit.json" has the folder "", which absolute() refuses.
  const fs::path from = fs::absolute(config_path).parent_path().lexically_normal();
  const fs::path to = fs::absolute(recording).lexically_normal();
  const fs::path relative = to.lexically_relative(from);
  return relative.empty() ? to.string() : relative.generic_string();
}

/// The item's recordings in place of `specs`' paths (and in the JSON the parameter file records).
void substitute(const std::vector<std::string>& recordings, const std::string& key, const std::string& config_path,
                std::vector<fit::ExperimentSpec>* specs, nlohmann::json* json, const BatchManifest& manifest,
                const BatchItem& item) {
  if (recordings.empty()) return;
  if (recordings.size() != specs->size())
    throw InputError(describe_item(manifest, item) + ": gives " + std::to_string(recordings.size()) + " \"" + key +
                     "\" recording(s), but the configuration " + config_path + " has " +
                     std::to_string(specs->size()) + "; expected one recording per entry of its \"" + key + "\"");
  for (std::size_t i = 0; i < recordings.size(); ++i) {
    fit::ExperimentSpec& spec = (*specs)[i];
    spec.given_path = relative_to_configuration(recordings[i], config_path);
    // As fit_config's resolve(): the configuration's folder joined with the path as written.
    spec.path = fs::path(spec.given_path).is_absolute()
                    ? spec.given_path
                    : (fs::path(config_path).parent_path() / spec.given_path).lexically_normal().string();
    nlohmann::json& entry = (*json)[key][i];
    if (entry.is_object()) {
      entry["path"] = spec.given_path;
    } else {
      entry = spec.given_path;
    }
  }
}

fs::file_time_type modified(const std::string& path, bool* exists) {
  std::error_code error;
  const fs::file_time_type t = fs::last_write_time(path, error);
  *exists = !error;
  return t;
}

std::string output_path(const BatchManifest& manifest, const BatchItem& item, const std::string& suffix) {
  return (fs::path(manifest.output) / (item.name + suffix)).string();
}

void run_fit_item(const fit::FitConfig& config, const std::string& output) {
  const fit::FitRun fitted = fit::fit_kind(config.model, config.locator, "/model").run(config, {});
  write_parameter_set(fitted.parameters, output, true);
}

void run_diagnose_item(const BatchManifest& manifest, const fit::FitConfig& config, const std::string& parameters,
                       const std::string& report) {
  diagnosis::DiagnoseOptions options;
  options.threads = manifest.diagnose.threads;
  options.max_accepted = manifest.diagnose.max_effects;
  options.candidates = diagnosis::effects_from_names(manifest.diagnose.candidates,
                                                     format_location(manifest.locator.at("/diagnose/candidates")) +
                                                         "at /diagnose/candidates");
  const diagnosis::DiagnosisResult result = diagnosis::diagnose_configuration(config, options);
  if (result.final_model.parameter_set) write_parameter_set(*result.final_model.parameter_set, parameters, true);
  write_file_atomically(report, diagnosis::to_json(result).dump(2) + "\n", true);
}

}  // namespace

fit::FitConfig item_configuration(const BatchManifest& manifest, const fit::FitConfig& base, const BatchItem& item) {
  fit::FitConfig config = base;
  substitute(item.experiments, "experiments", base.path, &config.experiments, &config.json, manifest, item);
  substitute(item.validation, "validation", base.path, &config.validation, &config.json, manifest, item);
  return config;
}

std::vector<std::string> item_outputs(const BatchManifest& manifest, const BatchItem& item) {
  if (manifest.kind == BatchKind::kDiagnose)
    return {output_path(manifest, item, ".extended.params.json"), output_path(manifest, item, ".diagnosis.json")};
  return {output_path(manifest, item, ".params.json")};
}

std::vector<std::string> item_inputs(const fit::FitConfig& config) {
  std::vector<std::string> inputs = {config.path};
  for (const auto* list : {&config.experiments, &config.validation}) {
    for (const fit::ExperimentSpec& spec : *list) {
      inputs.push_back(spec.path);
      const std::string sidecar = sidecar_path_for(spec.path);
      std::error_code error;
      if (fs::exists(sidecar, error)) inputs.push_back(sidecar);
    }
  }
  for (const fit::StartFile& start : config.start_files) inputs.push_back(start.path);
  return inputs;
}

bool up_to_date(const std::string& marker, const std::vector<std::string>& inputs) {
  bool exists = false;
  const fs::file_time_type written = modified(marker, &exists);
  if (!exists) return false;
  for (const std::string& input : inputs) {
    const fs::file_time_type t = modified(input, &exists);
    if (!exists || t >= written) return false;
  }
  return true;
}

const char* to_string(ItemStatus status) {
  switch (status) {
    case ItemStatus::kDone: return "done";
    case ItemStatus::kSkipped: return "skipped";
    case ItemStatus::kFailed: return "failed";
  }
  return "failed";
}

ItemOutcome run_item(const BatchManifest& manifest, const fit::FitConfig& base, const BatchItem& item,
                     bool rerun) {
  ItemOutcome outcome;
  const auto start = std::chrono::steady_clock::now();
  try {
    const fit::FitConfig config = item_configuration(manifest, base, item);
    const std::vector<std::string> outputs = item_outputs(manifest, item);
    if (!rerun && up_to_date(outputs.back(), item_inputs(config))) {
      outcome.status = ItemStatus::kSkipped;
      return outcome;
    }
    if (manifest.kind == BatchKind::kDiagnose) {
      run_diagnose_item(manifest, config, outputs.front(), outputs.back());
    } else {
      run_fit_item(config, outputs.back());
    }
    outcome.status = ItemStatus::kDone;
  } catch (const InputError& e) {
    outcome.exit_class = 2;
    outcome.error = e.what();
  } catch (const RunFailure& e) {
    outcome.exit_class = 3;
    outcome.error = e.what();
  } catch (const std::exception& e) {
    outcome.exit_class = 3;
    outcome.error = std::string("internal error: ") + e.what();
  }
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

}  // namespace hydroid::batch
