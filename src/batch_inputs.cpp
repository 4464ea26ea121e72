#include "batch_inputs.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <primgrasp/objects/error.hpp>
#include <sstream>

#include "content_hash.hpp"

namespace primgrasp::cli {

namespace {

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

bool is_mesh_file(const std::filesystem::path& file) {
  const std::string ext = lowercase(file.extension().string());
  return ext == ".ply" || ext == ".obj" || ext == ".stl" || ext == ".dae" || ext == ".gltf" ||
         ext == ".glb";
}

/// The hash of the file's bytes and the options that change what is planned. A file that
/// cannot be read is hashed by its path, so it is still stored (as failed) once.
void hash_input(BatchInput& input) {
  std::ostringstream options;
  options.precision(17);
  options << "scale=" << input.scale
          << " material=" << (input.material ? material_name(*input.material) : "");
  std::string file_hash;
  std::error_code ec;
  try {
    if (!std::filesystem::is_regular_file(input.path, ec))
      throw InputError(input.path.string() + ": no such file");
    file_hash = file_sha256(input.path);
  } catch (const InputError& e) {
    input.error = e.what();
    file_hash = "unreadable:" + input.path.string();
  }
  input.content_hash = sha256_hex(file_hash + "\n" + options.str());
}

BatchInput list_line_input(const std::filesystem::path& list, int line_number,
                           const std::string& line, double scale) {
  const std::string where = list.string() + ":" + std::to_string(line_number);
  std::istringstream words(line);
  std::string path;
  words >> path;
  BatchInput input;
  input.path = list.parent_path() / path;
  input.scale = scale;
  std::string word;
  while (words >> word) {
    const std::size_t equals = word.find('=');
    const std::string key = word.substr(0, equals);
    const std::string value = equals == std::string::npos ? "" : word.substr(equals + 1);
    if (key == "scale") {
      double factor = 0.0;
      std::istringstream number(value);
      if (!(number >> factor) || !number.eof() || !std::isfinite(factor) || factor <= 0.0)
        throw InputError(where + ": scale: must be a positive number, got '" + value + "'");
      input.scale *= factor;
    } else if (key == "units") {
      if (value != "m" && value != "mm")
        throw InputError(where + ": units: must be m or mm, got '" + value + "'");
      if (value == "mm") input.scale *= 1e-3;
    } else if (key == "material") {
      input.material = parse_material(value);
      if (!input.material) throw InputError(where + ": material: unknown, got '" + value + "'");
    } else {
      throw InputError(where + ": unknown option '" + word +
                       "' (expected scale=, units= or material=)");
    }
  }
  return input;
}

std::vector<BatchInput> list_file_inputs(const std::filesystem::path& list, double scale) {
  std::ifstream in(list);
  if (!in) throw InputError(list.string() + ": cannot open for reading");
  std::vector<BatchInput> inputs;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    line = line.substr(0, line.find('#'));
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    inputs.push_back(list_line_input(list, number, line, scale));
  }
  return inputs;
}

std::vector<BatchInput> folder_inputs(const std::filesystem::path& folder, double scale) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(folder, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_regular_file(ec) && is_mesh_file(it->path())) files.push_back(it->path());
  }
  if (ec) throw InputError(folder.string() + ": cannot list the folder: " + ec.message());
  std::sort(files.begin(), files.end());
  std::vector<BatchInput> inputs;
  for (const auto& file : files) {
    BatchInput input;
    input.path = file;
    input.scale = scale;
    inputs.push_back(std::move(input));
  }
  return inputs;
}

}  // namespace

std::vector<BatchInput> batch_inputs(const std::filesystem::path& objects, double scale) {
  std::error_code ec;
  if (!std::filesystem::exists(objects, ec))
    throw InputError(objects.string() + ": no such file or folder");
  const std::string ext = lowercase(objects.extension().string());
  std::vector<BatchInput> inputs;
  if (std::filesystem::is_directory(objects, ec)) {
    inputs = folder_inputs(objects, scale);
  } else if (ext == ".txt" || ext == ".list") {
    inputs = list_file_inputs(objects, scale);
  } else {
    BatchInput input;
    input.path = objects;
    input.scale = scale;
    inputs.push_back(std::move(input));
  }
  for (BatchInput& input : inputs) hash_input(input);
  return inputs;
}

std::uint64_t shard_of(const BatchInput& input, std::uint64_t shards) {
  // The first 16 hex digits of the SHA-256: uniform, and the same on every machine.
  return std::stoull(input.content_hash.substr(0, 16), nullptr, 16) % shards;
}

}  // namespace primgrasp::cli
