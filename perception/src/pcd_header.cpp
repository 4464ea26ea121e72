#include "pcd_header.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <numeric>
#include <primgrasp/objects/error.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace primgrasp::perception::detail {

namespace {

[[noreturn]] void refuse(const std::filesystem::path& file, const std::string& problem) {
  throw InputError(file.string() + ": PCD header: " + problem);
}

/// The words after a header keyword, as whole non-negative numbers (or refused).
std::vector<double> whole_numbers(const std::filesystem::path& file, const std::string& keyword,
                                  const std::vector<std::string>& words) {
  std::vector<double> out;
  for (const std::string& word : words) {
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (end == word.c_str() || *end != '\0' || !(v >= 0.0 && v <= 1e15) || v != std::floor(v))
      refuse(file, keyword + " must be whole non-negative numbers, got '" + word + "'");
    out.push_back(v);
  }
  return out;
}

/// The one number after WIDTH, HEIGHT or POINTS.
double single_number(const std::filesystem::path& file, const std::string& keyword,
                     const std::vector<std::string>& words) {
  if (words.size() != 1) refuse(file, keyword + " needs one number");
  return whole_numbers(file, keyword, words).front();
}

/// The values of an ASCII data line, split as PCL splits it (spaces, tabs, carriage returns).
double ascii_values(const std::string& row) {
  double values = 0;
  bool in_value = false;
  for (const char c : row) {
    const bool separator = c == ' ' || c == '\t' || c == '\r';
    if (!separator && !in_value) ++values;
    in_value = !separator;
  }
  return values;
}

/// PCL's header reader does not stop at DATA: it goes on while a line is empty, a comment or
/// starts with one of its keywords (as a prefix, after leading whitespace), and takes each as
/// header. The data's first line must end that: binary data starting "COLUMNS" redefined the
/// fields from binary bytes, and PCL then built a 106 TB string (a fuzz find).
void refuse_header_lines_after_data(const std::filesystem::path& file, std::istream& in) {
  static const char* const kPclPrefixes[] = {"#",      "VERSION",   "FIELDS", "COLUMNS",
                                             "SIZE",   "TYPE",      "COUNT",  "WIDTH",
                                             "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;  // PCL skips it and reads the next line as header too
    std::size_t first = 0;
    while (first < line.size() && std::isspace(static_cast<unsigned char>(line[first]))) ++first;
    for (const char* prefix : kPclPrefixes)
      if (line.compare(first, std::strlen(prefix), prefix) == 0)
        refuse(file, std::string("the data after DATA starts with '") + prefix +
                         "', which PCL would read as one more header line");
    return;
  }
}

using HeaderEntries = std::map<std::string, std::vector<std::string>>;

/// The header's keyword lines up to DATA (within the first 64 lines) and DATA's layout word.
/// PCL reads a file without VERSION, or with a keyword it does not know, as an older layout
/// and crashes on the data: only PCD 0.7's keywords pass.
std::string read_header_lines(const std::filesystem::path& file, std::istream& in,
                              HeaderEntries& entries) {
  static const char* const kKeywords[] = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                          "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
  std::string line, data;
  for (int n = 0; n < 64 && data.empty() && std::getline(in, line); ++n) {
    // PCL skips an empty line, but a line of only whitespace (a lone carriage return: a fuzz
    // find) makes its reader dereference null.
    if (!line.empty() &&
        std::all_of(line.begin(), line.end(), [](unsigned char c) { return std::isspace(c) != 0; }))
      refuse(file, "line " + std::to_string(n + 1) +
                       " holds only whitespace, which PCL's reader crashes on");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    if (!(words >> keyword) || keyword[0] == '#') continue;
    std::vector<std::string> values;
    for (std::string w; words >> w;) values.push_back(w);
    if (std::find(std::begin(kKeywords), std::end(kKeywords), keyword) == std::end(kKeywords))
      refuse(file, "unknown keyword '" + keyword + "' on line " + std::to_string(n + 1));
    // PCL applies each line as it comes, so a repeated FIELDS, SIZE or TYPE line redefines the
    // fields between the lines that size them: a fuzz find crashed PCL's reader that way. PCD
    // 0.7 gives each keyword once.
    if (entries.count(keyword))
      refuse(file, keyword + " appears a second time on line " + std::to_string(n + 1));
    if (keyword == "DATA") {
      if (values.size() != 1) refuse(file, "DATA needs one of ascii, binary, binary_compressed");
      data = values[0];
    } else {
      entries[keyword] = values;
    }
  }
  if (data.empty()) refuse(file, "no DATA line in the first 64 lines");
  const auto version = entries.find("VERSION");
  if (version == entries.end() || version->second.size() != 1 ||
      (version->second[0] != "0.7" && version->second[0] != ".7"))
    refuse(file, "VERSION must be 0.7");
  if (data != "ascii" && data != "binary" && data != "binary_compressed")
    refuse(file, "DATA must be ascii, binary or binary_compressed, got '" + data + "'");
  for (const char* keyword : {"FIELDS", "SIZE", "TYPE", "WIDTH", "HEIGHT", "POINTS"})
    if (!entries.count(keyword)) refuse(file, std::string("no ") + keyword + " line");
  return data;
}

/// One point's size in the data: its bytes (binary) and its values (ascii).
struct PointLayout {
  double bytes = 0.0;
  double values = 0.0;
};

/// FIELDS, SIZE, TYPE and COUNT checked against each other and PCL's types.
PointLayout point_layout(const std::filesystem::path& file, const HeaderEntries& entries) {
  const std::vector<std::string>& fields = entries.at("FIELDS");
  const std::vector<std::string>& types = entries.at("TYPE");
  const std::vector<double> sizes = whole_numbers(file, "SIZE", entries.at("SIZE"));
  const std::vector<double> counts = entries.count("COUNT")
                                         ? whole_numbers(file, "COUNT", entries.at("COUNT"))
                                         : std::vector<double>(fields.size(), 1.0);
  if (fields.empty()) refuse(file, "FIELDS names no field");
  if (sizes.size() != fields.size() || types.size() != fields.size() ||
      counts.size() != fields.size())
    refuse(file, "FIELDS, SIZE, TYPE and COUNT must have one entry per field (" +
                     std::to_string(fields.size()) + " fields)");
  PointLayout layout;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (sizes[i] != 1 && sizes[i] != 2 && sizes[i] != 4 && sizes[i] != 8)
      refuse(file, "SIZE of field '" + fields[i] + "' must be 1, 2, 4 or 8");
    if (types[i] != "I" && types[i] != "U" && types[i] != "F")
      refuse(file, "TYPE of field '" + fields[i] + "' must be I, U or F, got '" + types[i] + "'");
    if (types[i] == "F" && sizes[i] != 4 && sizes[i] != 8)
      refuse(file, "field '" + fields[i] + "' of TYPE F must have SIZE 4 or 8");
    if (!(counts[i] >= 1.0 && counts[i] <= 65536.0))
      refuse(file, "COUNT of field '" + fields[i] + "' must be within [1, 65536]");
    layout.bytes += sizes[i] * counts[i];
  }
  layout.values = std::accumulate(counts.begin(), counts.end(), 0.0);
  return layout;
}

/// POINTS, checked against WIDTH * HEIGHT and the limit.
double point_count(const std::filesystem::path& file, const HeaderEntries& entries) {
  const double width = single_number(file, "WIDTH", entries.at("WIDTH"));
  const double height = single_number(file, "HEIGHT", entries.at("HEIGHT"));
  const double points = single_number(file, "POINTS", entries.at("POINTS"));
  if (width * height != points) refuse(file, "POINTS must be WIDTH * HEIGHT");
  if (points > kMaxCloudPoints) refuse(file, "POINTS above the limit of 50,000,000");
  if (points == 0) refuse(file, "the cloud has no points");
  return points;
}

/// The binary data's bytes after the header (`remaining`) hold the points: raw, or one
/// compressed block whose sizes match.
void check_binary_data(const std::filesystem::path& file, std::istream& in, std::streamoff start,
                       double remaining, const std::string& data, double points,
                       const PointLayout& layout) {
  if (data == "binary" && remaining < points * layout.bytes)
    refuse(file, "DATA binary needs " +
                     std::to_string(static_cast<int64_t>(points * layout.bytes)) + " bytes for " +
                     std::to_string(static_cast<int64_t>(points)) + " points, the file has " +
                     std::to_string(static_cast<int64_t>(remaining)));
  if (data == "binary_compressed") {
    uint32_t block[2] = {0, 0};  // compressed size, uncompressed size (little-endian)
    in.seekg(start);
    if (!in.read(reinterpret_cast<char*>(block), sizeof block))
      refuse(file, "DATA binary_compressed without its block sizes");
    if (block[0] == 0 || static_cast<double>(block[1]) != points * layout.bytes ||
        remaining < 8.0 + block[0])
      refuse(file, "DATA binary_compressed block sizes do not match the points and the file");
  }
}

/// Every ASCII data line from `start` has the fields' number of values, and there is one per
/// point. PCL skips a line of the wrong number of values with a warning of its own and leaves
/// that point at (0, 0, 0): refused here, with its line.
void check_ascii_data(const std::filesystem::path& file, std::istream& in, std::streamoff start,
                      double points, double values_per_point) {
  in.seekg(start);
  double lines = 0;
  for (std::string row; lines < points && std::getline(in, row);) {
    if (row.find_first_not_of(" \t\r") == std::string::npos) continue;
    ++lines;
    const double values = ascii_values(row);
    if (values != values_per_point)
      refuse(file, "DATA ascii point " + std::to_string(static_cast<int64_t>(lines)) + " has " +
                       std::to_string(static_cast<int64_t>(values)) + " values, the fields need " +
                       std::to_string(static_cast<int64_t>(values_per_point)));
  }
  if (lines < points)
    refuse(file, "DATA ascii has " + std::to_string(static_cast<int64_t>(lines)) + " lines for " +
                     std::to_string(static_cast<int64_t>(points)) + " points");
}

}  // namespace

void check_pcd_header(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  HeaderEntries entries;
  const std::string data = read_header_lines(file, in, entries);
  const PointLayout layout = point_layout(file, entries);
  const double points = point_count(file, entries);

  in.clear();  // a DATA line ending the file without a newline leaves eof set
  const std::streamoff start = in.tellg();
  refuse_header_lines_after_data(file, in);
  in.clear();
  in.seekg(start);
  in.seekg(0, std::ios::end);
  const double remaining = static_cast<double>(in.tellg() - start);
  if (data == "ascii")
    check_ascii_data(file, in, start, points, layout.values);
  else
    check_binary_data(file, in, start, remaining, data, points, layout);
}

}  // namespace primgrasp::perception::detail
