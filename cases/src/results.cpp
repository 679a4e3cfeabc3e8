#include "results.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace straw {

void make_directories(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw std::runtime_error("cannot create folder '" + path + "': " + ec.message());
}

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + tmp + "'");
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("error while writing '" + tmp + "'");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "'");
  }
}

void write_json(const std::string& path, const nlohmann::json& j) {
  write_file_atomic(path, j.dump(2) + "\n");
}

std::string CsvTable::to_string(int precision) const {
  std::ostringstream s;
  s.precision(precision);
  for (std::size_t c = 0; c < columns.size(); ++c) s << (c ? "," : "") << columns[c];
  s << "\n";
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) s << (c ? "," : "") << row[c];
    s << "\n";
  }
  return s.str();
}

void write_csv(const std::string& path, const CsvTable& table) {
  write_file_atomic(path, table.to_string());
}

}  // namespace straw
