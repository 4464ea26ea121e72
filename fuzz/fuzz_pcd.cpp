// libFuzzer target: a PCD cloud read by perception (the input of extract and plan).
#include <primgrasp/objects/error.hpp>
#include <primgrasp/perception/cloud.hpp>

#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const primgrasp::fuzz::FuzzFolder folder;
  try {
    primgrasp::perception::load_cloud(folder.write("cloud.pcd", data, size));
  } catch (const primgrasp::InputError&) {
  }
  return 0;
}
