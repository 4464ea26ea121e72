// libFuzzer target: the URDF of a hand, loaded with the Barrett's description beside it.
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/error.hpp>

#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const primgrasp::fuzz::FuzzFolder folder{
      {"hands/barrett/bh8_282.hand.json", "bh8_282.hand.json"}};
  try {
    primgrasp::HandModel::load(folder.write("bh8_282.urdf", data, size));
  } catch (const primgrasp::InputError&) {
  }
  return 0;
}
