// libFuzzer target: a mesh file (assimp). The first byte picks the extension, so one corpus
// covers PLY, OBJ, STL and OFF; the rest is the file.
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/mesh_io.hpp>

#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const primgrasp::fuzz::FuzzFolder folder;
  if (size == 0) return 0;
  static const char* const kNames[] = {"mesh.ply", "mesh.obj", "mesh.stl", "mesh.off"};
  const char* name = kNames[data[0] % 4];
  try {
    primgrasp::load_mesh(folder.write(name, data + 1, size - 1));
  } catch (const primgrasp::InputError&) {
  }
  return 0;
}
