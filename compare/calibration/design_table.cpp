#include "compare/calibration/design_table.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "cases/src/case_file.h"
#include "cases/src/results.h"

namespace straw::calibration {

namespace {

bool is_id_column(const std::string& name) {
  std::string l;
  for (char c : name) l += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return l == "run" || l == "no" || l == "no." || l == "id";
}

}  // namespace

DesignTable parse_design_table(const std::string& text, const std::string& name, const std::string& response) {
  DesignTable t;
  t.source = name;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::vector<std::string> header;
  int header_line = 0;
  std::vector<std::vector<double>> rows;
  int id_col = -1, resp_col = -1;
  std::vector<int> factor_cols;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string l = trim_blanks(line);
    if (l.empty() || l[0] == '#') continue;
    auto fields = split_csv_line(l, CsvDialect::hand_written);
    if (header.empty()) {
      header = fields;
      header_line = line_no;
      std::set<std::string> seen;
      for (std::size_t c = 0; c < header.size(); ++c) {
        const std::string col = "column " + std::to_string(c + 1);
        if (header[c].empty()) throw InputError(name, line_no, col, "empty column name in the header");
        if (!seen.insert(header[c]).second)
          throw InputError(name, line_no, header[c], "column name appears twice in the header");
        if (is_id_column(header[c])) {
          if (id_col >= 0) throw InputError(name, line_no, header[c], "a second run-label column");
          id_col = static_cast<int>(c);
        }
      }
      if (!response.empty()) {
        for (std::size_t c = 0; c < header.size(); ++c)
          if (header[c] == response) resp_col = static_cast<int>(c);
        if (resp_col < 0) throw InputError(name, line_no, response, "no such column in the header");
      } else {
        resp_col = static_cast<int>(header.size()) - 1;
      }
      if (resp_col == id_col)
        throw InputError(name, line_no, header[resp_col], "the run-label column cannot be the response");
      for (std::size_t c = 0; c < header.size(); ++c)
        if (static_cast<int>(c) != id_col && static_cast<int>(c) != resp_col)
          factor_cols.push_back(static_cast<int>(c));
      if (factor_cols.empty())
        throw InputError(name, line_no, "", "the header has no factor columns (need factors and a response)");
      continue;
    }
    if (fields.size() != header.size())
      throw InputError(name, line_no, "",
                       "expected " + std::to_string(header.size()) + " comma-separated fields (header on line " +
                           std::to_string(header_line) + "), found " + std::to_string(fields.size()));
    std::vector<double> row(header.size(), 0.0);
    for (std::size_t c = 0; c < fields.size(); ++c) {
      if (static_cast<int>(c) == id_col) continue;
      const std::string field = header[c] + " (column " + std::to_string(c + 1) + ")";
      if (fields[c].empty()) throw InputError(name, line_no, field, "empty value");
      char* end = nullptr;
      const double v = std::strtod(fields[c].c_str(), &end);
      if (end == fields[c].c_str() || *end != '\0')
        throw InputError(name, line_no, field, "'" + fields[c] + "' is not a number");
      if (!std::isfinite(v)) throw InputError(name, line_no, field, "'" + fields[c] + "' is not a finite number");
      row[c] = v;
    }
    t.run_ids.push_back(id_col >= 0 ? fields[id_col] : std::to_string(rows.size() + 1));
    t.lines.push_back(line_no);
    rows.push_back(row);
  }
  if (header.empty()) throw InputError(name, 0, "", "no header line (the table is empty)");
  if (rows.empty()) throw InputError(name, header_line, "", "the table has a header but no runs");
  for (int c : factor_cols) t.factor_names.push_back(header[c]);
  t.response_name = header[resp_col];
  t.actual.resize(rows.size(), factor_cols.size());
  t.response.resize(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t c = 0; c < factor_cols.size(); ++c) t.actual(i, c) = rows[i][factor_cols[c]];
    t.response(i) = rows[i][resp_col];
  }
  return t;
}

DesignTable read_design_table(const std::string& path, const std::string& response) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the table");
  std::stringstream s;
  s << in.rdbuf();
  return parse_design_table(s.str(), path, response);
}

std::string design_table_csv(const DesignTable& t, const std::string& comment) {
  std::ostringstream s;
  s.precision(10);
  if (!comment.empty()) {
    std::istringstream c(comment);
    std::string l;
    while (std::getline(c, l)) s << "# " << l << "\n";
  }
  s << "run";
  for (const auto& f : t.factor_names) s << "," << f;
  s << "," << t.response_name << "\n";
  for (Eigen::Index i = 0; i < t.actual.rows(); ++i) {
    s << t.run_ids[i];
    for (Eigen::Index c = 0; c < t.actual.cols(); ++c) s << "," << t.actual(i, c);
    s << "," << t.response(i) << "\n";
  }
  return s.str();
}

}  // namespace straw::calibration
