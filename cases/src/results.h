// Writing result files: JSON and CSV, each written to a temporary file and renamed into place,
// so that an interrupted run never leaves a partial result behind.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace straw {

/// Write `text` to `path` atomically (temporary file in the same folder, then rename).
void write_file_atomic(const std::string& path, const std::string& text);
void write_json(const std::string& path, const nlohmann::json& j);

/// A CSV table whose column names carry their units (`force_N`, `displacement_mm`).
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::string to_string(int precision = 10) const;
};
void write_csv(const std::string& path, const CsvTable& table);
/// Read a CSV written by write_csv (a header row, then numbers); errors name file, line, column.
CsvTable read_csv(const std::string& path);
/// The same from the file's text; errors name `path`.
CsvTable parse_csv(const std::string& text, const std::string& path);
/// Index of a named column; throws naming the file and the columns it has.
std::size_t column_index(const CsvTable& table, const std::string& name, const std::string& file);

/// How a CSV line is cut into fields.  `written`: files this program wrote (no quotes, no padding);
/// `hand_written`: tables people type or export (a double quote starts and ends a quoted stretch in
/// which commas do not separate; spaces, tabs and carriage returns around a field are dropped);
/// `tester_export`: testing machines' exports (Bluehill quotes every number): quotes protect the
/// separator as in hand_written but stay in the field, and each field is trimmed of white space and
/// of one pair of enclosing quotes (a stray quote inside stays, for the number check to refuse).
enum class CsvDialect { written, hand_written, tester_export };
/// The fields of one line: always one more than its separators (',' unless given).
std::vector<std::string> split_csv_line(const std::string& line, CsvDialect dialect, char separator = ',');
/// `s` without leading and trailing blanks (spaces, tabs, carriage returns).
std::string trim_blanks(const std::string& s);
/// `s` without leading and trailing white space (std::isspace: also newlines, vertical tabs, form feeds).
std::string trim_space(const std::string& s);

/// Create a folder and its parents; throws with the path on failure.
void make_directories(const std::string& path);

/// The command line of this process (set once by `straw`'s main) for the provenance of results.
void set_command_line(int argc, char** argv);
/// Where a result came from: {command, commit (git HEAD of the working directory's repository,
/// "+ local changes" when it has any; "unknown" outside one), date_utc (ISO 8601)}.
nlohmann::json provenance();

}  // namespace straw
