#include "ply_ascii_data.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>
#include <utility>

namespace primgrasp {
namespace {

namespace fs = std::filesystem;

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

/// The blank-separated values of one data line.
std::vector<std::string> values_of(const std::string& line) {
  std::vector<std::string> values;
  for (std::size_t at = 0; at < line.size();) {
    while (at < line.size() && is_blank(line[at])) ++at;
    std::size_t end = at;
    while (end < line.size() && !is_blank(line[end])) ++end;
    if (end > at) values.push_back(line.substr(at, end - at));
    at = end;
  }
  return values;
}

/// A value of `type`, or an empty optional when it is not one. Integers are digits with an
/// optional sign (assimp reads them with its own strtol, which stops at a point or an exponent
/// and then misreads the rest of the line); floats are what strtod reads whole.
std::optional<double> value_of(const std::string& text, const std::string& type) {
  const auto in_a_number = [](char c) {
    return (c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E';
  };
  for (char c : text)
    if (!in_a_number(c)) return std::nullopt;
  const std::optional<PlyScalarType> scalar = ply_scalar_type(type);
  if (scalar && scalar->integer) {
    const std::size_t digits = text[0] == '+' || text[0] == '-' ? 1 : 0;
    if (digits == text.size() || text.find_first_not_of("0123456789", digits) != std::string::npos)
      return std::nullopt;
    const double value = std::strtod(text.c_str(), nullptr);
    if (value < scalar->min || value > scalar->max) return std::nullopt;
    return value;
  }
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value))
    return std::nullopt;
  return value;
}

bool is_face_index_list(const PlyElement& element, const PlyProperty& property) {
  return element.name == "face" && !property.count_type.empty() &&
         (property.name == "vertex_indices" || property.name == "vertex_index");
}

/// The problem with one instance's values, or an empty string: each property's value (a list:
/// its count, then that many values), nothing missing, nothing left over.
std::string instance_problem(const std::vector<std::string>& values, const PlyElement& element,
                             double vertex_count) {
  std::size_t at = 0;
  std::string problem;
  // Reads values[at] as `type` into `value`; false, with the problem set, when it is missing
  // or not one.
  const auto read = [&](const std::string& type, const std::string& what, double& value) {
    if (at == values.size()) {
      problem = "element '" + element.name + "' needs more than the " +
                std::to_string(values.size()) + " values the line holds";
      return false;
    }
    const auto parsed = value_of(values[at], type);
    if (!parsed) {
      problem = "value '" + values[at] + "' of " + what + " is not a number of type " + type +
                " (ASCII PLY data holds numbers only)";
      return false;
    }
    value = *parsed;
    ++at;
    return true;
  };
  for (const PlyProperty& property : element.properties) {
    double count = 1.0, value = 0.0;
    const std::string what = "property '" + property.name + "'";
    if (!property.count_type.empty() && !read(property.count_type, what + "'s count", count))
      return problem;
    for (double i = 0; i < count; ++i) {
      if (!read(property.type, what, value)) return problem;
      if (is_face_index_list(element, property) && (value < 0 || value >= vertex_count))
        return "vertex index " + values[at - 1] + " is outside the " + format_number(vertex_count) +
               " vertices";
    }
  }
  if (at != values.size())
    return "element '" + element.name + "' has " + std::to_string(at) +
           " values here, the line holds " + std::to_string(values.size());
  return {};
}

double count_of(const std::vector<PlyElement>& elements, const std::string& name) {
  for (const PlyElement& e : elements)
    if (e.name == name) return e.count;
  return 0.0;
}

}  // namespace

std::optional<PlyScalarType> ply_scalar_type(const std::string& name) {
  static const std::map<std::string, PlyScalarType> types = {
      {"char", {1, true, -128, 127}},
      {"int8", {1, true, -128, 127}},
      {"uchar", {1, true, 0, 255}},
      {"uint8", {1, true, 0, 255}},
      {"short", {2, true, -32768, 32767}},
      {"int16", {2, true, -32768, 32767}},
      {"ushort", {2, true, 0, 65535}},
      {"uint16", {2, true, 0, 65535}},
      {"int", {4, true, -2147483648.0, 2147483647.0}},
      {"int32", {4, true, -2147483648.0, 2147483647.0}},
      {"uint", {4, true, 0, 4294967295.0}},
      {"uint32", {4, true, 0, 4294967295.0}},
      {"float", {4}},
      {"float32", {4}},
      {"double", {8}},
      {"float64", {8}}};
  const auto it = types.find(name);
  if (it == types.end()) return std::nullopt;
  return it->second;
}

void check_ascii_ply_data(const fs::path& file, std::size_t offset, int first_line,
                          const std::vector<PlyElement>& elements) {
  const auto refuse = [&](int line, const std::string& problem) {
    throw InputError(file.string() + ": ASCII PLY line " + std::to_string(line) + ": " + problem);
  };
  double instances = 0.0;
  for (const PlyElement& e : elements) instances += e.count;
  // The lines first: a count the file cannot hold is a cut-off (or lying) file, said as such.
  std::ifstream in(file, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(offset));
  double lines = 0.0;
  for (std::string line; lines < instances && std::getline(in, line);) ++lines;
  if (lines < instances)
    throw InputError(file.string() + ": PLY data is shorter than its header's " +
                     format_number(instances) + " elements need (a cut-off file?)");
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  const double vertex_count = count_of(elements, "vertex");
  int number = first_line;
  for (const PlyElement& element : elements) {
    std::string line;
    for (double i = 0; i < element.count && std::getline(in, line); ++i, ++number) {
      const std::vector<std::string> values = values_of(line);
      // assimp 5.2 reads one instance a line, a blank line too (as one with no values).
      if (values.empty()) refuse(number, "a blank line where element '" + element.name + "' is");
      const std::string problem = instance_problem(values, element, vertex_count);
      if (!problem.empty()) refuse(number, problem);
    }
  }
}

}  // namespace primgrasp
