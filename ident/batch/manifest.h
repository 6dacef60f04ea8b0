#pragma once
// A batch manifest (docs/batch.md): one configuration template applied to many recordings.
//
// {
//   "kind": "fit",                              // fit | diagnose
//   "configuration": "fleet.fit.json",          // a `hydroid fit` / `hydroid diagnose` configuration;
//                                               // each item replaces the paths of its experiments
//   "output": "results",                        // folder for the items' files and the summary
//   "items": [                                  // explicit items, optional
//     {"name": "A_d1", "rig": "A", "date": "2026-12-01", "test": "sine",   // name: default from keys
//      "experiments": ["data/A/2026-12-01_sine.csv"],  // as many as the template's "experiments"
//      "validation": ["data/A/2026-12-01_check.csv"]}  // optional; as many as the template's "validation"
//   ],
//   "globs": [                                  // recording patterns, optional (recording_pattern.h)
//     {"experiments": "data/{rig}/{date}_sine.csv",    // one item per match (one experiment)
//      "validation": "data/{rig}/{date}_check.csv",    // optional, filled from the match's keys
//      "test": "sine"}                                 // keys the pattern does not capture
//   ],
//   "summary": {"parameters": ["cylinder.leakage_coefficient"],   // trended per rig
//               "drift_sigma": 3},              // |slope| > drift_sigma x its standard error = drift
//   "diagnose": {"threads": 1, "max_effects": 3, "candidates": ["coulomb_friction"]}  // kind diagnose
// }
//
// Paths are relative to the manifest. Items are the explicit ones in order, then each glob's matches
// in path order; names are unique and made of letters, digits, '.', '_' and '-'.

#include <string>
#include <vector>

#include "ident/core/json_document.h"

namespace hydroid::batch {

enum class BatchKind { kFit, kDiagnose };

struct BatchItem {
  std::string name;  ///< unique; the stem of the item's output files
  std::string rig, date, test;
  std::vector<std::string> experiments;  ///< recordings (manifest folder applied), template order
  std::vector<std::string> validation;   ///< empty = the template's own validation recordings
  std::string pointer;                   ///< JSON pointer of the manifest entry that made it
};

/// `hydroid diagnose` options for kind diagnose (its flags --threads, --max-effects, --candidates).
struct DiagnoseSettings {
  int threads = 1;       ///< candidate refits in parallel within one item, >= 1
  int max_effects = 3;   ///< effects added at most, >= 0
  std::vector<std::string> candidates;  ///< effect names; empty = every effect the system supports
};

struct BatchManifest {
  std::string path;
  nlohmann::json json;  ///< the manifest as read (the summary page's provenance)
  JsonDocument locator;
  BatchKind kind = BatchKind::kFit;
  std::string configuration;  ///< template, resolved against the manifest's folder
  std::string output;         ///< output folder, resolved against the manifest's folder
  std::vector<BatchItem> items;
  std::vector<std::string> summary_parameters;
  double drift_sigma = 3.0;   ///< > 0
  DiagnoseSettings diagnose;
};

/// Parses `text` (the contents of `path`) and expands its globs. Throws InputError at
/// path:line:column and the JSON pointer for an unknown key, a wrong type, a pattern that matches
/// nothing or names an unknown {KEY}, a repeated or ill-formed item name.
BatchManifest parse_batch_manifest(const std::string& text, const std::string& path);
BatchManifest read_batch_manifest(const std::string& path);

/// "batch manifest ITEM \"NAME\" (manifest.json:L:C)": how messages name an item.
std::string describe_item(const BatchManifest& manifest, const BatchItem& item);

}  // namespace hydroid::batch
