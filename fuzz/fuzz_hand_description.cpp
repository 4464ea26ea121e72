// libFuzzer target: a hand description (JSON, hands/README.md) naming the Barrett's URDF.
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/error.hpp>

#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const primgrasp::fuzz::FuzzFolder folder{{"hands/barrett/bh8_282.urdf", "bh8_282.urdf"}};
  try {
    primgrasp::HandModel::load(folder.write("hand.hand.json", data, size));
  } catch (const primgrasp::InputError&) {
  }
  return 0;
}
