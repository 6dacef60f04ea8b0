// MATLAB .mat reader of the data contract (libmatio: v4, v5/v7, and v7.3 when matio has HDF5).
// Accepted layouts: one struct variable whose fields are equal-length numeric vectors (the seed
// report's valve data: data1.SpoolPOS, data1.QA), or top-level numeric vector variables.
// char, cell, nested-struct and empty fields carry no samples and are skipped; any other numeric
// field of the wrong shape or length is an error.

#include <matio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>

#include "ident/data/mat_v4_claims.h"
#include "ident/data/mat_v5_claims.h"
#include "ident/data/raw_table.h"

#include "ident/io/input_file.h"

namespace hydroid::data_detail {
namespace {

struct MatFileCloser {
  void operator()(mat_t* file) const { Mat_Close(file); }
};
struct MatVarFreer {
  void operator()(matvar_t* var) const { Mat_VarFree(var); }
};
using MatFile = std::unique_ptr<mat_t, MatFileCloser>;
using MatVar = std::unique_ptr<matvar_t, MatVarFreer>;

std::size_t element_count(const matvar_t* var) {
  // A header without dimensions (rank 0, found by fuzz/mat_reader_fuzz.cc) holds nothing; the
  // empty product would say one element, and libmatio would then index a struct's missing fields.
  if (var->rank <= 0) return 0;
  std::size_t count = 1;
  for (int i = 0; i < var->rank; ++i) count *= var->dims[i];
  return count;
}

bool is_numeric_class(matio_classes c) {
  switch (c) {
    case MAT_C_DOUBLE: case MAT_C_SINGLE: case MAT_C_INT8: case MAT_C_UINT8: case MAT_C_INT16:
    case MAT_C_UINT16: case MAT_C_INT32: case MAT_C_UINT32: case MAT_C_INT64: case MAT_C_UINT64:
      return true;
    default:
      return false;
  }
}

template <typename Stored>
void append_as_double(const void* data, std::size_t count, std::vector<double>& out) {
  const Stored* values = static_cast<const Stored*>(data);
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) out.push_back(static_cast<double>(values[i]));
}

std::vector<double> to_doubles(const matvar_t* var) {
  const std::size_t count = element_count(var);
  std::vector<double> out;
  switch (var->class_type) {
    case MAT_C_DOUBLE: append_as_double<double>(var->data, count, out); break;
    case MAT_C_SINGLE: append_as_double<float>(var->data, count, out); break;
    case MAT_C_INT8: append_as_double<std::int8_t>(var->data, count, out); break;
    case MAT_C_UINT8: append_as_double<std::uint8_t>(var->data, count, out); break;
    case MAT_C_INT16: append_as_double<std::int16_t>(var->data, count, out); break;
    case MAT_C_UINT16: append_as_double<std::uint16_t>(var->data, count, out); break;
    case MAT_C_INT32: append_as_double<std::int32_t>(var->data, count, out); break;
    case MAT_C_UINT32: append_as_double<std::uint32_t>(var->data, count, out); break;
    case MAT_C_INT64: append_as_double<std::int64_t>(var->data, count, out); break;
    case MAT_C_UINT64: append_as_double<std::uint64_t>(var->data, count, out); break;
    default: break;
  }
  return out;
}

std::string shape_of(const matvar_t* var) {
  if (var->rank <= 0) return "0-dimensional";
  std::string out;
  for (int i = 0; i < var->rank; ++i) out += (i ? "x" : "") + std::to_string(var->dims[i]);
  return out;
}

const char* class_name(matio_classes c) {
  switch (c) {
    case MAT_C_CELL: return "cell array";
    case MAT_C_STRUCT: return "struct";
    case MAT_C_OBJECT: return "object";
    case MAT_C_CHAR: return "char";
    case MAT_C_SPARSE: return "sparse matrix";
    case MAT_C_FUNCTION: return "function handle";
    case MAT_C_OPAQUE: return "opaque object (e.g. a MATLAB table or timeseries)";
    case MAT_C_EMPTY: return "empty";
    default: return is_numeric_class(c) ? "numeric" : "unknown class";
  }
}

/// "data1.name (char 1x4)" or "data1.x (not readable by libmatio)": what a variable or field is.
std::string describe(const std::string& mat_path, const matvar_t* var) {
  if (var == nullptr) return mat_path + " (not readable by libmatio)";
  return mat_path + " (" + class_name(var->class_type) + " " + shape_of(var) + ")";
}

// libmatio believes a header's sizes: it allocates what dimensions and field-name sizes declare, and
// returns variables whose data the file does not hold. Found by fuzz/mat_reader_fuzz.cc: an 848-byte
// file declaring 68 million struct fields (minutes spent describing them), a 483-byte file declaring
// a vector of 5 GB (`inspect` took 60 s and 5.4 GB before refusing its time column). What the file
// can hold bounds both: a stored field takes at least a data element's 8-byte tag, and data expands
// at most 1032-fold (deflate's limit; v5 compressed variables, v7.3's HDF5 filter).
constexpr std::uintmax_t kMinBytesPerStructField = 8;

/// Throws InputError when `var` (named `mat_path`; a variable's info or the variable, its struct
/// fields checked too) declares more than a file of `file_size` bytes can hold.
void check_declared_size(const std::string& path, const std::string& mat_path, const matvar_t* var,
                         std::uintmax_t file_size) {
  if (var == nullptr) return;
  if (var->class_type == MAT_C_STRUCT) {
    const unsigned field_count = Mat_VarGetNumberOfFields(const_cast<matvar_t*>(var));
    if (field_count > file_size / kMinBytesPerStructField) {
      throw InputError({path, 0, 0}, "struct '" + mat_path + "' declares " + std::to_string(field_count) +
                                         " fields, more than a file of " + std::to_string(file_size) +
                                         " bytes can hold (each takes at least 8 bytes): the file is corrupt");
    }
    // Fields an info holds without their data (or none at all: a struct with no elements).
    if (var->data == nullptr || element_count(var) == 0) return;
    char* const* names = Mat_VarGetStructFieldnames(var);
    for (unsigned i = 0; i < field_count; ++i) {
      const matvar_t* field = Mat_VarGetStructFieldByIndex(const_cast<matvar_t*>(var), i, 0);
      check_declared_size(path, mat_path + "." + (names != nullptr && names[i] != nullptr ? names[i] : "?"),
                          field, file_size);
    }
    return;
  }
  if (!is_numeric_class(var->class_type)) return;
  double bytes = static_cast<double>(Mat_SizeOfClass(var->class_type)) * (var->isComplex ? 2.0 : 1.0);
  for (int i = 0; i < var->rank; ++i) bytes *= static_cast<double>(var->dims[i]);  // double: no overflow
  if (bytes > kMaxDeflateExpansion * static_cast<double>(file_size)) {
    // In GiB from the double: a claim of 2^64 bytes or more has no integer (converting it was
    // undefined behaviour, and printed "0 bytes" for two 2^32 - 1 dimensions).
    constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
    char size[48];
    std::snprintf(size, sizeof size, "%.3g GiB", bytes / kGiB);
    throw InputError({path, 0, 0}, mat_path + ": declares a " + shape_of(var) + " array (" +
                                       (bytes < kGiB ? format_file_size(static_cast<std::uintmax_t>(bytes)) : size) +
                                       "), more than a file of " + format_file_size(file_size) +
                                       " can hold: the file is corrupt");
  }
}

/// What hydroid reads from a .mat file and how to save data so that it can.
const char* kMatLayoutHelp =
    "hydroid reads a 1x1 struct whose fields are real numeric vectors, or top-level numeric vectors; nested "
    "structs, cell arrays, strings, tables and timeseries are not read. Save the vectors flat, e.g. in "
    "MATLAB/Octave: s = data1; save('flat.mat', '-struct', 's', '-v7') (each field its own variable), with "
    "every field a double vector of equal length";

/// Adds `var` (named `mat_path`) as a column if it holds samples; throws for numeric non-vectors.
void add_column(const std::string& path, const std::string& mat_path, const matvar_t* var, RawTable& table) {
  if (var == nullptr || !is_numeric_class(var->class_type) || element_count(var) == 0) return;
  if (var->isComplex) {
    throw InputError({path, 0, 0}, mat_path + ": complex values; expected a real numeric vector");
  }
  const bool vector = var->rank == 2 && (var->dims[0] == 1 || var->dims[1] == 1);
  if (!vector) {
    throw InputError({path, 0, 0}, mat_path + ": expected a numeric vector (N x 1 or 1 x N), found a " +
                                       shape_of(var) + " array");
  }
  if (var->data == nullptr) {
    throw InputError({path, 0, 0}, mat_path + ": matio could not read the data");
  }
  RawColumn column;
  column.name = mat_path.substr(mat_path.find('.') == std::string::npos ? 0 : mat_path.find('.') + 1);
  column.mat_path = mat_path;
  column.values = to_doubles(var);
  for (std::size_t i = 0; i < column.values.size(); ++i) {
    if (!std::isfinite(column.values[i])) {
      throw InputError({path, 0, 0}, mat_path + "(" + std::to_string(i + 1) + "): non-finite value " +
                                         std::to_string(column.values[i]) +
                                         "; expected a finite number (NaN and inf are not allowed)");
    }
  }
  if (!table.columns.empty() && column.values.size() != table.columns.front().values.size()) {
    throw InputError({path, 0, 0}, mat_path + ": " + std::to_string(column.values.size()) +
                                       " elements, expected " +
                                       std::to_string(table.columns.front().values.size()) + " (as " +
                                       table.columns.front().mat_path + "): all vectors must have equal length");
  }
  table.columns.push_back(std::move(column));
}

}  // namespace

RawTable read_mat_table(const std::string& path, const std::string& mat_variable) {
  // Headers checked before libmatio allocates what they declare (mat_v4_claims.h, mat_v5_claims.h).
  const std::string contents = read_input_file(path, "data file", InputFileKind::data);
  check_mat_v4_claims(path, contents);
  check_mat_v5_claims(path, contents);
  MatFile file(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!file) {
    throw InputError({path, 0, 0}, "not a MATLAB .mat file that libmatio can read (v4, v5/v7, v7.3)");
  }
  RawTable table;
  table.path = path;
  table.is_csv = false;
  const std::uintmax_t file_size = std::filesystem::file_size(path);

  // Inventory: names and classes of the top-level variables.
  std::vector<std::string> structs;
  std::vector<std::string> others;
  for (;;) {
    MatVar info(Mat_VarReadNextInfo(file.get()));
    if (!info) break;
    if (info->name == nullptr) continue;
    check_declared_size(path, info->name, info.get(), file_size);
    (info->class_type == MAT_C_STRUCT ? structs : others).push_back(info->name);
  }
  if (structs.empty() && others.empty()) {
    throw InputError({path, 0, 0}, "empty .mat file: expected a struct of equal-length vectors or vector variables");
  }

  std::string chosen = mat_variable;
  if (chosen.empty() && structs.size() == 1) chosen = structs.front();
  if (chosen.empty() && structs.size() > 1) {
    std::string names;
    for (const auto& s : structs) names += (names.empty() ? "" : ", ") + s;
    throw InputError({path, 0, 0}, "the file holds several struct variables (" + names +
                                       "); choose one with --mat-variable NAME (LoadOptions::mat_variable)");
  }

  std::string found;  // what was there, for the message when nothing could be read
  if (!chosen.empty()) {
    MatVar var(Mat_VarRead(file.get(), chosen.c_str()));
    if (!var) {
      const bool listed = std::find(structs.begin(), structs.end(), chosen) != structs.end() ||
                          std::find(others.begin(), others.end(), chosen) != others.end();
      if (listed) {
        throw InputError({path, 0, 0}, "variable '" + chosen + "' is in the file, but libmatio cannot read its " +
                                           "layout. " + kMatLayoutHelp);
      }
      throw InputError({path, 0, 0}, "no variable '" + chosen + "' in the file");
    }
    if (var->class_type != MAT_C_STRUCT) {
      throw InputError({path, 0, 0}, "variable '" + chosen + "' is not a struct; expected a struct whose fields "
                                     "are equal-length vectors");
    }
    check_declared_size(path, chosen, var.get(), file_size);
    if (element_count(var.get()) != 1) {
      throw InputError({path, 0, 0}, "variable '" + chosen + "' is a " + shape_of(var.get()) +
                                         " struct array; expected a 1x1 struct");
    }
    if (var->data == nullptr) {
      throw InputError({path, 0, 0}, "struct '" + chosen + "': libmatio could not read its fields. " + kMatLayoutHelp);
    }
    const unsigned field_count = Mat_VarGetNumberOfFields(var.get());
    char* const* names = Mat_VarGetStructFieldnames(var.get());
    for (unsigned i = 0; i < field_count; ++i) {
      const matvar_t* field = Mat_VarGetStructFieldByIndex(var.get(), i, 0);
      const std::string field_path = chosen + "." + (names != nullptr && names[i] != nullptr ? names[i] : "?");
      add_column(path, field_path, field, table);
      found += (found.empty() ? "" : ", ") + describe(field_path, field);
    }
    if (field_count == 0) found = describe(chosen, var.get()) + " without fields";
  } else {
    for (const auto& name : others) {
      MatVar var(Mat_VarRead(file.get(), name.c_str()));
      check_declared_size(path, name, var.get(), file_size);
      add_column(path, name, var.get(), table);
      found += (found.empty() ? "" : ", ") + describe(name, var.get());
    }
  }
  if (table.columns.empty()) {
    throw InputError({path, 0, 0}, "no numeric vectors found" +
                                       (chosen.empty() ? std::string() : " in struct '" + chosen + "'") +
                                       "; found: " + found + ". This layout is not supported: " + kMatLayoutHelp);
  }
  return table;
}

}  // namespace hydroid::data_detail
