#pragma once
// Internal to ident/data: what a file reader produces before the contract's mapping, unit and time
// rules are applied (load_experiment in experiment.cc). Not part of the public API.

#include <string>
#include <vector>

#include "ident/core/input_error.h"

namespace hydroid::data_detail {

struct RawColumn {
  std::string name;            ///< header text or .mat field / variable name
  std::vector<double> values;  ///< as in the file (finite, checked by the reader)
  int csv_column = 0;          ///< CSV: 1-based field index; .mat: 0
  std::string mat_path;        ///< .mat: "data1.QA" or "QA"; CSV: ""
};

struct RawTable {
  std::string path;
  bool is_csv = true;
  int header_line = 0;            ///< CSV: 1-based line of the header
  std::vector<int> row_lines;     ///< CSV: 1-based line of each data row; .mat: empty
  std::vector<RawColumn> columns;

  /// Location of sample `row` of `column` (CSV: file:line:column; .mat: file only).
  SourceLocation at(std::size_t row, const RawColumn& column) const {
    if (is_csv) return {path, row_lines[row], column.csv_column};
    return {path, 0, 0};
  }
  /// Location of a column's header (CSV) or the file (.mat).
  SourceLocation header(const RawColumn& column) const {
    if (is_csv) return {path, header_line, column.csv_column};
    return {path, 0, 0};
  }
  /// "column 3 'p1'" (CSV) or "field data1.QA" (.mat), for messages.
  std::string describe(const RawColumn& column) const {
    if (is_csv) return "column " + std::to_string(column.csv_column) + " '" + column.name + "'";
    return "field " + column.mat_path;
  }
  /// "element 12 of data1.QA" for .mat messages; "" for CSV (the location says it).
  std::string element(std::size_t row, const RawColumn& column) const {
    if (is_csv) return "";
    return " (element " + std::to_string(row + 1) + " of " + column.mat_path + ")";
  }
};

RawTable read_csv_table(const std::string& path);
RawTable read_mat_table(const std::string& path, const std::string& mat_variable);

}  // namespace hydroid::data_detail
