#pragma once
/// How deep the elements of an XML text nest, checked before a recursive parser sees it
/// (TinyXML for URDFs, assimp for COLLADA meshes): 100,000 nested elements overflow their stacks.
#include <cstddef>
#include <string_view>

namespace primgrasp {

/// Whether the elements of `text` nest at most `limit` deep, counted by tags alone ("<a" opens,
/// "</a" and "/>" close; comments, declarations and processing instructions are skipped): an
/// over-count at worst, so a real file always passes.
inline bool xml_nesting_within(std::string_view text, int limit) {
  int depth = 0;
  for (std::size_t i = 0; i + 1 < text.size(); ++i) {
    if (text[i] == '<') {
      const char next = text[i + 1];
      if (next == '/') {
        --depth;
      } else if (next != '!' && next != '?') {
        if (++depth > limit) return false;
      }
    } else if (text[i] == '/' && text[i + 1] == '>') {
      --depth;
    }
  }
  return true;
}

}  // namespace primgrasp
