#pragma once
// The data of an ASCII PLY, checked value by value against its header before assimp reads it:
// assimp 5.2 leaks the mesh it was building whenever its PLY reader throws (a value that is not
// a number, an index too long for its type), so what it would throw on is refused here first.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace primgrasp {

/// A PLY scalar type: its bytes in binary data, and whether it is an integer with its range.
struct PlyScalarType {
  int bytes = 0;
  bool integer = false;
  double min = 0.0, max = 0.0;  ///< an integer type's range
};

/// The scalar type of that name ("uchar", "float32", ...); nullopt for a name that is not one.
std::optional<PlyScalarType> ply_scalar_type(const std::string& name);

/// One property of a PLY element: a scalar, or a list (its count, then that many values).
struct PlyProperty {
  std::string name;
  std::string type;        ///< the scalar's or the list values' type ("float", "int", ...)
  std::string count_type;  ///< a list's count type ("uchar", ...); empty for a scalar
};

/// One element of a PLY header: its name, how many instances the data holds, its properties.
struct PlyElement {
  std::string name;
  double count = 0.0;
  std::vector<PlyProperty> properties;
};

/// The ASCII data after end_header (from byte `offset`, which is line `first_line` of the file):
/// one non-blank line per element instance in the header's order, each holding exactly its
/// properties' values; every value a number (an integer type's an integer in the type's range, a
/// float type's finite), a list's count in range, and a face's vertex indices below the vertex
/// count. Throws InputError "<file>: ASCII PLY line N: <problem>", or "<file>: PLY data is
/// shorter than its header's N elements need (a cut-off file?)".
void check_ascii_ply_data(const std::filesystem::path& file, std::size_t offset, int first_line,
                          const std::vector<PlyElement>& elements);

}  // namespace primgrasp
