// libFuzzer target: a scene file (JSON, design.md section 2). Bad input must end in InputError;
// anything else thrown, a crash or a sanitizer report is a bug.
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/scene.hpp>

#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const primgrasp::fuzz::FuzzFolder folder;
  try {
    primgrasp::load_scene(folder.write("scene.json", data, size));
  } catch (const primgrasp::InputError&) {
  }
  return 0;
}
