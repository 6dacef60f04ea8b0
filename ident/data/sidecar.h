#pragma once
// The optional JSON sidecar NAME.json beside a data file NAME.csv / NAME.mat (README "Data
// contract"). Keys under "units", "columns", "noise" and "hold" name FILE columns (or .mat fields);
// "derive" operands name signals after the column mapping.

#include <map>
#include <string>

#include "ident/core/input_error.h"
#include "ident/core/json_document.h"
#include "ident/data/derive_spec.h"

namespace hydroid {

struct Sidecar {
  std::string path;                             ///< "" if there is none
  std::string description;
  std::string rig;
  std::string reference;
  std::string notes;
  std::map<std::string, std::string> units;     ///< file column -> unit name (ident/data/units.h)
  std::map<std::string, std::string> columns;   ///< file column -> signal name
  std::map<std::string, double> noise;          ///< file column -> noise std in the column's file unit
  std::map<std::string, std::string> hold;      ///< file column -> "zero_order" | "linear" (checked)
  SignalProcessing processing;                  ///< "resample", "derive", "decimate" (ident/data/derive_spec.h)
  JsonDocument document;                        ///< where the keys are, for messages

  /// file:line:column of `"key"` inside the `section` object ("units", "columns", "noise", "hold"); falls
  /// back to the section, then to the file.
  SourceLocation locate(const std::string& section, const std::string& key) const;
};

/// NAME.json for NAME.csv / NAME.mat (same folder, extension replaced).
std::string sidecar_path_for(const std::string& data_path);

/// Reads and validates the sidecar at `path` (ident/core/json_document.h). Throws InputError at
/// file:line:column for malformed JSON, a non-object top level, unknown keys or values of the wrong type.
Sidecar read_sidecar(const std::string& path);

}  // namespace hydroid
