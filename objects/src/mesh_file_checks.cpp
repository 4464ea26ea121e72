#include "mesh_file_checks.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>
#include <primgrasp/objects/json_input.hpp>
#include <primgrasp/objects/xml_nesting.hpp>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "ply_ascii_data.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;

std::string lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

/// How much of a mesh file the header checks read: headers must end within it.
constexpr std::size_t kHeaderBytes = 65536;

std::string header_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string head(kHeaderBytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  return head;
}

/// Whether assimp takes the file for `format` (lowercase, 3 letters: "ply", "off"): by the
/// extension, or by the format's name as the file's first bytes in any case.
bool taken_for(const fs::path& file, const std::string& head, const std::string& format) {
  return lowercase(head.substr(0, 3)) == format ||
         lowercase(file.extension().string()) == "." + format;
}

/// The bytes of a PLY scalar type in binary data; 0 for a name that is not one.
int ply_type_size(const std::string& type) {
  const std::optional<PlyScalarType> scalar = ply_scalar_type(type);
  return scalar ? scalar->bytes : 0;
}

// The JSON of a glTF file: the whole .gltf, or the first chunk of a .glb (a 12-byte header,
// then chunk length and type "JSON"). Empty when there is none to read.
std::string gltf_json(const fs::path& file, const std::string& extension) {
  std::ifstream in(file, std::ios::binary);
  if (extension == ".gltf") {
    std::stringstream whole;
    whole << in.rdbuf();
    return whole.str();
  }
  unsigned char header[20];
  if (!in.read(reinterpret_cast<char*>(header), sizeof header)) return {};
  if (std::memcmp(header, "glTF", 4) != 0 || std::memcmp(header + 16, "JSON", 4) != 0) return {};
  std::uint32_t length = 0;
  std::memcpy(&length, header + 12, sizeof length);  // glTF is little-endian, as this machine
  std::error_code ec;
  if (length > fs::file_size(file, ec) || ec) return {};
  std::string json(length, '\0');
  in.read(json.data(), static_cast<std::streamsize>(length));
  return in ? json : std::string();
}

}  // namespace

bool is_space_byte(unsigned char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

// A PLY's header, checked before assimp reads the file: assimp 5.2 loops forever on a header
// without "end_header", trusts element counts (a cut-off file then crashes its
// post-processing) and skips whitespace after "end_header", so a binary PLY whose first data
// byte happens to be a whitespace byte is misread and trips an assertion that aborts; a header
// line it does not understand makes it misread the data, and its triangulation asserts on the
// faces that come out. Each is refused with a message instead.
void check_ply_header(const fs::path& file) {
  const std::string head = header_bytes(file);
  // assimp takes a file for PLY by its extension or by a "ply" magic in any case, and then
  // reads past the end of a header it cannot parse: whatever it would read as PLY must start
  // with the magic line of the format, lowercase.
  if (!taken_for(file, head, "ply")) return;
  if (head.rfind("ply\n", 0) != 0 && head.rfind("ply\r\n", 0) != 0)
    throw InputError(file.string() + ": a PLY file must start with the line \"ply\"");
  // The end_header line, not the word anywhere ("vend_header" in a property line).
  const size_t end_line = head.find("\nend_header");
  const size_t end = end_line == std::string::npos ? end_line : end_line + 1;
  if (end == std::string::npos)
    throw InputError(file.string() + ": PLY header without end_header in its first 64 KiB");
  // Each element is a line of ASCII data, or at least its scalar properties' bytes (and its
  // lists' counts) of binary data: a cut-off file is refused here, not misread by assimp.
  std::error_code ec;
  const auto file_size = static_cast<double>(fs::file_size(file, ec));
  std::istringstream header(head.substr(0, end));
  std::vector<PlyElement> elements;
  double min_bytes = 0.0, element_count = 0.0;
  bool ascii = false, has_format = false;
  int number = 0;
  for (std::string line; std::getline(header, line);) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto refuse = [&](const std::string& problem) {
      throw InputError(file.string() + ": PLY header line " + std::to_string(number) + ": " +
                       problem);
    };
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (number == 1 || keyword == "comment" || keyword == "obj_info") continue;
    if (!std::all_of(line.begin(), line.end(),
                     [](char c) { return c == '\t' || (c >= 0x20 && c < 0x7f); }))
      refuse("not text");
    if (keyword.empty()) continue;
    if (keyword == "format") {
      std::string format, version;
      if (!(words >> format >> version) || !(words >> std::ws).eof() || version != "1.0" ||
          (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian"))
        refuse("format must be ascii, binary_little_endian or binary_big_endian, version 1.0");
      ascii = format == "ascii";
      has_format = true;
    } else if (keyword == "element") {
      if (!has_format) refuse("element before the format line");
      std::string name;
      if (!(words >> name >> element_count) || !(words >> std::ws).eof() ||
          !(element_count >= 0.0) || element_count != std::floor(element_count))
        refuse("malformed element '" + line + "'");
      // assimp reads a name that starts with digits as the count (a fuzz find: an element
      // "7777...vertex 4" made it allocate 45 GB).
      if (!std::isalpha(static_cast<unsigned char>(name[0])) && name[0] != '_')
        refuse("element name '" + name + "' must start with a letter");
      elements.push_back({name, element_count, {}});
    } else if (keyword == "property") {
      std::string type, name;
      if (!(words >> type)) refuse("property without a type");
      int bytes = 0;
      std::string count_type;
      if (type == "list") {
        if (!(words >> count_type >> type) || ply_type_size(count_type) == 0)
          refuse("malformed list property '" + line + "'");
        bytes = ply_type_size(count_type);
      } else {
        bytes = ply_type_size(type);
      }
      if (ply_type_size(type) == 0 || !(words >> name) || !(words >> std::ws).eof())
        refuse("malformed property '" + line + "'");
      if (elements.empty()) refuse("property before any element");
      elements.back().properties.push_back({name, type, count_type});
      min_bytes += element_count * bytes;
    } else {
      refuse("unknown keyword '" + keyword + "'");
    }
  }
  if (!has_format) throw InputError(file.string() + ": PLY header without a format line");
  size_t data = end + 10;
  if (data < head.size() && head[data] == '\r') ++data;
  if (data >= head.size() || head[data] != '\n')
    throw InputError(file.string() + ": PLY header: end_header must end its line");
  ++data;
  const double data_bytes = file_size - static_cast<double>(data);
  if (ascii) {
    check_ascii_ply_data(file, data, number + 2, elements);
    return;
  }
  if (data_bytes < min_bytes) {
    double instances = 0.0;
    for (const PlyElement& e : elements) instances += e.count;
    throw InputError(file.string() + ": PLY data is shorter than its header's " +
                     format_number(instances) + " elements need (a cut-off file?)");
  }
  if (data < head.size() && is_space_byte(static_cast<unsigned char>(head[data])))
    throw InputError(file.string() +
                     ": binary PLY whose data starts with a whitespace byte, which assimp 5.2 "
                     "misreads; convert it to ASCII PLY or another format");
}

// The OFF header as assimp 5.2's reader walks it (OFFLoader.cpp): tokens separated by spaces,
// tabs and line ends, '#' comments to the end of a line, optional ST/C/N/4/n prefix letters,
// "OFF", then the vertex, face and edge counts, each read as an unsigned 32-bit number that
// wraps around (strtoul10): the wrapped value is what it allocates.
namespace {

struct OffCounts {
  double vertices = 0.0, faces = 0.0;  // as written
  std::size_t end = 0;                 // offset after the header
};

std::size_t next_off_token(const std::string& text, std::size_t at) {
  const auto skip_blank = [&] {
    while (at < text.size() &&
           (text[at] == ' ' || text[at] == '\t' || text[at] == '\r' || text[at] == '\n'))
      ++at;
  };
  skip_blank();
  while (at < text.size() && text[at] == '#') {
    while (at < text.size() && text[at] != '\n' && text[at] != '\r' && text[at] != '\0') ++at;
    skip_blank();
  }
  return at;
}

// A count as written (assimp's own reading wraps around 2^32 instead).
double off_number(const std::string& text, std::size_t& at) {
  double value = 0.0;
  for (; at < text.size() && text[at] >= '0' && text[at] <= '9'; ++at)
    value = value * 10.0 + (text[at] - '0');
  return value;
}

std::optional<OffCounts> off_counts(const std::string& text) {
  std::size_t at = next_off_token(text, 0);
  const auto skip = [&](const char* prefix) {
    const std::size_t n = std::strlen(prefix);
    if (text.compare(at, n, prefix) == 0) {
      at += n;
      return true;
    }
    return false;
  };
  skip("ST");
  skip("C");
  skip("N");
  skip("4");
  const bool has_dimension = skip("n");
  if (!skip("OFF")) {
    at = next_off_token(text, at);
    if (at >= text.size() || text[at] < '0' || text[at] > '9') return std::nullopt;
  }
  at = next_off_token(text, at);
  if (has_dimension) {
    off_number(text, at);
    at = next_off_token(text, at);
  }
  OffCounts counts;
  counts.vertices = off_number(text, at);
  at = next_off_token(text, at);
  counts.faces = off_number(text, at);
  at = next_off_token(text, at);
  off_number(text, at);  // the edge count, unused
  counts.end = next_off_token(text, at);
  return counts;
}

}  // namespace

// assimp sizes its vertex and face arrays by the header's counts before it reads a line, and a
// count that wrapped around 2^32 is as large as any: a 23-digit face count became 3.4e9 faces,
// a 55 GB allocation (a fuzz find). Each vertex and each face takes a line of at least one
// byte, so counts within the bytes after the header bound the allocation by the file's size.
void check_off_header(const fs::path& file) {
  const std::string head = header_bytes(file);
  if (!taken_for(file, head, "off")) return;
  const std::optional<OffCounts> counts = off_counts(head);
  if (!counts || counts->vertices == 0 || counts->faces == 0) return;  // assimp refuses these
  if (counts->end >= head.size() && head.size() == kHeaderBytes)
    throw InputError(file.string() + ": OFF header does not end in its first 64 KiB");
  std::error_code ec;
  const std::uint64_t file_size = fs::file_size(file, ec);
  const double data_bytes =
      file_size > counts->end ? static_cast<double>(file_size - counts->end) : 0.0;
  // Compared as written: a count that wraps around 2^32 is beyond any file under 4 GB.
  if (counts->vertices + counts->faces > data_bytes)
    throw InputError(file.string() + ": OFF header counts " + format_number(counts->vertices) +
                     " vertices and " + format_number(counts->faces) +
                     " faces, more lines than the " + format_number(data_bytes) +
                     " bytes after it hold (a corrupt file?)");
}

void check_gltf_node_depth(const fs::path& file) {
  const std::string extension = lowercase(file.extension().string());
  if (extension != ".gltf" && extension != ".glb") return;
  std::istringstream text(gltf_json(file, extension));
  nlohmann::json gltf;
  try {
    gltf = parse_json_input(text, file.string());
  } catch (const InputError&) {
    return;  // assimp reports malformed JSON itself
  }
  const auto nodes = gltf.find("nodes");
  if (!gltf.is_object() || nodes == gltf.end() || !nodes->is_array()) return;
  // Longest chain of children from each node, by an explicit stack (the tree to check is the
  // one too deep for recursion). depth 0: not reached yet; -1: on the current path.
  const std::size_t count = nodes->size();
  std::vector<int> depth(count, 0);
  const auto children = [&](std::size_t n) {
    std::vector<std::size_t> out;
    const nlohmann::json& node = (*nodes)[n];
    const auto list = node.is_object() ? node.find("children") : node.end();
    if (list == node.end() || !list->is_array()) return out;
    for (const nlohmann::json& child : *list)
      if (child.is_number_unsigned() && child.get<std::size_t>() < count)
        out.push_back(child.get<std::size_t>());
    return out;
  };
  for (std::size_t root = 0; root < count; ++root) {
    if (depth[root] != 0) continue;
    std::vector<std::pair<std::size_t, std::vector<std::size_t>>> path;
    path.emplace_back(root, children(root));
    depth[root] = -1;
    while (!path.empty()) {
      auto& [node, pending] = path.back();
      if (pending.empty()) {
        int deepest = 0;
        for (const std::size_t child : children(node)) deepest = std::max(deepest, depth[child]);
        depth[node] = deepest + 1;
        if (depth[node] > kMaxMeshNodeDepth)
          throw InputError(file.string() + ": glTF node tree deeper than " +
                           std::to_string(kMaxMeshNodeDepth) + " levels");
        path.pop_back();
        continue;
      }
      const std::size_t child = pending.back();
      pending.pop_back();
      if (depth[child] == -1)
        throw InputError(file.string() + ": glTF node " + std::to_string(child) +
                         " is its own ancestor");
      if (depth[child] != 0) continue;
      depth[child] = -1;
      path.emplace_back(child, children(child));
    }
  }
}

void check_collada_nesting(const fs::path& file) {
  if (lowercase(file.extension().string()) != ".dae") return;
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!xml_nesting_within(text.str(), kMaxMeshNodeDepth))
    throw InputError(file.string() + ": COLLADA XML nested deeper than " +
                     std::to_string(kMaxMeshNodeDepth) + " elements");
}

}  // namespace primgrasp
