// libFuzzer target: a view manifest (extract/plan --views), beside the example's three clouds.
#include <primgrasp/objects/error.hpp>
#include <primgrasp/perception/view_manifest.hpp>

#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const primgrasp::fuzz::FuzzFolder folder{
      {"examples/clouds/two_objects_views/view_000.pcd", "view_000.pcd"},
      {"examples/clouds/two_objects_views/view_001.pcd", "view_001.pcd"},
      {"examples/clouds/two_objects_views/view_002.pcd", "view_002.pcd"}};
  try {
    primgrasp::perception::load_view_sequence(folder.write("views.json", data, size));
  } catch (const primgrasp::InputError&) {
  }
  return 0;
}
