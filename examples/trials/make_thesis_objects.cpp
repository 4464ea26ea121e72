// Writes the true bodies of the thesis's nine trial objects (their meshes and the scene
// thesis_objects.json) into a folder: `make_thesis_objects examples/trials`.
#include <exception>
#include <iostream>
#include <primgrasp/trial/thesis_objects.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_thesis_objects DIR\n";
    return 2;
  }
  try {
    primgrasp::trial::write_thesis_objects(argv[1]);
  } catch (const std::exception& e) {
    std::cerr << "make_thesis_objects: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
