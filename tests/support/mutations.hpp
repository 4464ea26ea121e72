#pragma once
/// Seeded random mutations of a valid input file, as a fuzzer makes them: flipped and
/// replaced bytes, inserted structural characters and numbers, deleted runs, a cut-off end.
/// For the "every mutation ends in success or InputError" property tests of the readers.
#include <cstdint>
#include <random>
#include <string>

namespace primgrasp::testing {

inline std::string mutated(std::string text, std::uint32_t seed) {
  std::mt19937 rng(seed);
  const auto pick = [&](std::size_t n) {
    return n == 0 ? std::size_t{0} : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
  };
  static const char* const kInserts[] = {
      "[",  "]",   "{",  "}", "\"", ",", ":",  "-",          "0",           "1e308",
      "-1", "nan", "\n", " ", "<",  ">", "/>", "4294967295", "-2147483648", "1e-300"};
  const int edits = 1 + static_cast<int>(pick(8));
  for (int e = 0; e < edits && !text.empty(); ++e) {
    const std::size_t at = pick(text.size());
    switch (pick(5)) {
      case 0:  // flip a bit
        text[at] = static_cast<char>(text[at] ^ (1 << pick(8)));
        break;
      case 1:  // a random byte
        text[at] = static_cast<char>(pick(256));
        break;
      case 2:  // insert something structural or a number at a limit
        text.insert(at, kInserts[pick(sizeof kInserts / sizeof *kInserts)]);
        break;
      case 3:  // delete a run
        text.erase(at, 1 + pick(16));
        break;
      default:  // cut the end off
        text.resize(at);
        break;
    }
  }
  return text;
}

}  // namespace primgrasp::testing
