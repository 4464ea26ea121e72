#pragma once
/// Output of the primgrasp program: JSON or aligned tables on stdout, or a file written
/// through a temporary name and renamed, so no half-written file is ever left.
#include <nlohmann/json.hpp>
#include <primgrasp/objects/primitives.hpp>
#include <string>
#include <vector>

namespace primgrasp::cli {

/// Writes `text` to `file` atomically (temp file + rename); "-" or "" means stdout.
/// Throws InputError "<file>: <problem>" when the file cannot be written.
void write_output(const std::string& file, const std::string& text);

/// A table with a header row; columns padded to their widest cell, numbers right-aligned.
class Table {
 public:
  explicit Table(std::vector<std::string> header);
  void add_row(std::vector<std::string> row);
  std::string str() const;

 private:
  std::vector<std::vector<std::string>> rows_;
};

/// A number with `digits` decimals ("0.0350"); a vector as "[0.000, 0.000, 0.075]".
std::string fixed(double value, int digits = 4);
std::string fixed(const std::vector<double>& values, int digits = 4);

/// "center [0.0000, 0.0000, 0.0750] axis [...] radius 0.0350 ..." from the primitive's
/// scene-file JSON, in a fixed field order (for the tables of info and extract).
std::string primitive_parameters(const Primitive& primitive);

}  // namespace primgrasp::cli
