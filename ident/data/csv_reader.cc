// CSV reader of the data contract: whole-file buffer, std::from_chars per cell (no iostreams per
// cell), every violation an InputError with file:line:column (column = 1-based field index).

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "ident/data/raw_table.h"

#include "ident/io/input_file.h"

namespace hydroid::data_detail {
namespace {

std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) text.remove_suffix(1);
  return text;
}

bool is_blank(std::string_view line) { return trim(line).empty(); }

/// Splits at ',' into `fields` (reused buffer, no allocation per row once warmed up).
void split(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(line.substr(start));
      return;
    }
    fields.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

std::string quoted(std::string_view text) {
  constexpr std::size_t max_shown = 40;
  std::string shown(text.substr(0, max_shown));
  if (text.size() > max_shown) shown += "...";
  return "'" + shown + "'";
}

enum class CellStatus { ok, empty, not_a_number, not_finite, out_of_range };

CellStatus parse_cell(std::string_view text, double& value) {
  text = trim(text);
  if (text.empty()) return CellStatus::empty;
  std::string_view digits = text;
  if (digits.front() == '+') digits.remove_prefix(1);
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::result_out_of_range) return CellStatus::out_of_range;
  if (error != std::errc() || end != digits.data() + digits.size()) return CellStatus::not_a_number;
  if (!std::isfinite(value)) return CellStatus::not_finite;
  return CellStatus::ok;
}

}  // namespace

RawTable read_csv_table(const std::string& path) {
  const std::string bytes = read_input_file(path, "data file", InputFileKind::data);
  RawTable table;
  table.path = path;
  table.is_csv = true;

  std::string_view rest(bytes);
  if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);  // UTF-8 byte-order mark
  if (rest.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    throw InputError({path, 0, 0}, "empty file: expected optional '#' comment lines, a header row "
                                   "starting with 't', and numeric rows");
  }

  int line_number = 0;
  auto next_line = [&](std::string_view& line) {
    if (rest.empty()) return false;
    const std::size_t newline = rest.find('\n');
    line = rest.substr(0, newline);
    rest = newline == std::string_view::npos ? std::string_view() : rest.substr(newline + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++line_number;
    return true;
  };

  // Leading comment and blank lines, then the header.
  std::string_view line;
  bool have_header = false;
  while (next_line(line)) {
    if (is_blank(line)) continue;
    if (trim(line).front() == '#') continue;
    have_header = true;
    break;
  }
  if (!have_header) {
    throw InputError({path, line_number, 0}, "no header row: the file has only '#' comment lines; expected "
                                             "a header row such as 't,u,x,pA,pB'");
  }

  std::vector<std::string_view> fields;
  split(line, fields);
  table.header_line = line_number;
  {
    double probe = 0.0;
    if (parse_cell(fields.front(), probe) == CellStatus::ok) {
      throw InputError({path, line_number, 1}, "no header row: expected column names such as 't,u,x', found "
                                               "the numeric row " + quoted(trim(line)));
    }
  }
  std::unordered_map<std::string, int> seen;
  for (std::size_t j = 0; j < fields.size(); ++j) {
    std::string_view name = trim(fields[j]);
    if (name.size() >= 2 && name.front() == '"' && name.back() == '"') name = name.substr(1, name.size() - 2);
    const int column = static_cast<int>(j) + 1;
    if (name.empty()) {
      throw InputError({path, line_number, column}, "header: column " + std::to_string(column) +
                                                        " has no name; expected a column name");
    }
    const auto [it, inserted] = seen.emplace(std::string(name), column);
    if (!inserted) {
      throw InputError({path, line_number, column},
                       "header: duplicate column '" + std::string(name) + "' (also column " +
                           std::to_string(it->second) + "); expected unique column names");
    }
    RawColumn raw;
    raw.name = std::string(name);
    raw.csv_column = column;
    table.columns.push_back(std::move(raw));
  }

  const std::size_t width = table.columns.size();
  // Rough row count from the byte size keeps reallocation low for large files.
  const std::size_t estimate = rest.size() / (width * 8 + 1) + 1;
  for (auto& column : table.columns) column.values.reserve(estimate);
  table.row_lines.reserve(estimate);

  while (next_line(line)) {
    if (is_blank(line)) continue;
    if (trim(line).front() == '#') {
      throw InputError({path, line_number, 1}, "'#' comment lines are allowed only before the header "
                                               "(line " + std::to_string(table.header_line) + ")");
    }
    split(line, fields);
    if (fields.size() != width) {
      throw InputError({path, line_number, static_cast<int>(std::min(fields.size(), width) + 1)},
                       "ragged row: expected " + std::to_string(width) + " fields (as in the header, line " +
                           std::to_string(table.header_line) + "), found " + std::to_string(fields.size()));
    }
    for (std::size_t j = 0; j < width; ++j) {
      double value = 0.0;
      const CellStatus status = parse_cell(fields[j], value);
      if (status != CellStatus::ok) {
        const SourceLocation where{path, line_number, static_cast<int>(j) + 1};
        const std::string column = " in column '" + table.columns[j].name + "'";
        switch (status) {
          case CellStatus::empty:
            throw InputError(where, "empty cell" + column + "; expected a number");
          case CellStatus::not_finite:
            throw InputError(where, "non-finite value " + quoted(trim(fields[j])) + column +
                                        "; expected a finite number (NaN and inf are not allowed: remove or "
                                        "interpolate the sample)");
          case CellStatus::out_of_range:
            throw InputError(where, "number out of range " + quoted(trim(fields[j])) + column);
          default:
            throw InputError(where, "expected a number" + column + ", found " + quoted(trim(fields[j])));
        }
      }
      table.columns[j].values.push_back(value);
    }
    table.row_lines.push_back(line_number);
  }
  return table;
}

}  // namespace hydroid::data_detail
