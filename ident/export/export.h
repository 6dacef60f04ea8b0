#pragma once
// Parameter sets written for simulators: the normalised JSON file, an Octave/MATLAB script of
// struct-field assignments, or a Modelica record. The text is deterministic (no export time), so
// exporting the same file twice gives the same bytes.
//
// Names. Parameter names are "component.parameter"; a name without a dot belongs to the model
// itself. Only the first dot separates the component; further dots become '_' in the field.
//   MATLAB:   valve.natural_frequency = 40.5;   the model's own parameters go to a struct named
//             after the model (payload_mass of model "boom" -> boom.payload_mass); effects to the
//             struct `effects`, structure options (opening_interpolation, ...) to the struct
//             `structure` as character arrays ('linear').
//   Modelica: parameter Real natural_frequency(unit="rad/s") = 40.5 "...";   in the record of valve
//             parameters keep their name; effects are parameter Boolean, structure options
//             parameter String.
// Characters a target language does not allow in an identifier become '_', a leading digit or
// underscore gets a letter prefix, keywords get a trailing '_'; if two names then collide the later
// one gets "_2", "_3", ...; the comment (MATLAB) or description (Modelica) keeps the original name.
//
// Numbers: MATLAB with %.17g (the spec of the format: enough digits to reproduce every double);
// Modelica with the shortest decimal that reads back as the same double ("0.1", not
// "0.10000000000000001"), which Modelica's real literal syntax accepts.

#include <string>

#include "ident/params/parameter_set.h"

namespace hydroid {

enum class ExportFormat { kJson, kMatlab, kModelica };

/// "json", "matlab", "modelica"; InputError listing the choices otherwise.
ExportFormat parse_export_format(const std::string& name);

std::string export_parameter_set(const ParameterSet& set, ExportFormat format);

std::string export_json(const ParameterSet& set);      ///< parameter_set_text(set)
std::string export_matlab(const ParameterSet& set);
std::string export_modelica(const ParameterSet& set);

/// A valid MATLAB/Octave identifier (letter first, then letters, digits, '_'; at most 63
/// characters; not a keyword) made from `text`.
std::string matlab_identifier(const std::string& text);

/// A valid Modelica IDENT (letter or '_' first, then letters, digits, '_'; not a keyword).
std::string modelica_identifier(const std::string& text);

/// "boom" -> "BoomParameters", "excavator-arm" -> "ExcavatorArmParameters".
std::string modelica_record_name(const std::string& model);

}  // namespace hydroid
