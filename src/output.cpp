#include "output.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/objects/temporary_file.hpp>
#include <sstream>
#include <system_error>

namespace primgrasp::cli {

void write_output(const std::string& file, const std::string& text) {
  if (file.empty() || file == "-") {
    std::cout << text;
    std::cout.flush();
    return;
  }
  namespace fs = std::filesystem;
  const fs::path target(file);
  const fs::path temp = temporary_beside(target);
  {
    std::ofstream out(temp, std::ios::binary);
    if (!out) throw InputError(file + ": cannot open for writing");
    out << text;
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(temp, ignored);
      throw InputError(file + ": write failed");
    }
  }
  std::error_code ec;
  fs::rename(temp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw InputError(file + ": cannot rename the temporary file into place: " + ec.message());
  }
}

Table::Table(std::vector<std::string> header) { rows_.push_back(std::move(header)); }

void Table::add_row(std::vector<std::string> row) { rows_.push_back(std::move(row)); }

namespace {
bool looks_numeric(const std::string& cell) {
  if (cell.empty()) return false;
  const char c = cell.front();
  return std::isdigit(static_cast<unsigned char>(c)) ||
         ((c == '-' || c == '+' || c == '.') && cell.size() > 1);
}
}  // namespace

std::string Table::str() const {
  std::vector<size_t> width;
  for (const auto& row : rows_) {
    if (width.size() < row.size()) width.resize(row.size(), 0);
    for (size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
  }
  std::ostringstream out;
  for (size_t r = 0; r < rows_.size(); ++r) {
    const auto& row = rows_[r];
    std::string line;
    for (size_t i = 0; i < row.size(); ++i) {
      const std::string pad(width[i] - row[i].size(), ' ');
      const bool right = r > 0 && looks_numeric(row[i]);
      line += right ? pad + row[i] : row[i] + pad;
      if (i + 1 < row.size()) line += "  ";
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << '\n';
  }
  return out.str();
}

std::string fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

std::string fixed(const std::vector<double>& values, int digits) {
  std::string s = "[";
  for (size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + fixed(values[i], digits);
  return s + "]";
}

std::string primitive_parameters(const Primitive& primitive) {
  const nlohmann::json j = primitive_to_json(primitive);
  std::string text;
  for (const char* key : {"center", "apex", "axis", "normal", "x_axis", "radius", "half_angle",
                          "offset", "width", "height", "size", "orientation"}) {
    const auto it = j.find(key);
    if (it == j.end()) continue;
    if (!text.empty()) text += " ";
    if (it->is_array())
      text += std::string(key) + " " + fixed(it->get<std::vector<double>>(), 4);
    else
      text += std::string(key) + " " + fixed(it->get<double>(), 4);
  }
  return text;
}

}  // namespace primgrasp::cli
