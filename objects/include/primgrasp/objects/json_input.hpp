#pragma once
/// Parsing a JSON input file (scene, hand description, view manifest) within the project's
/// limits, so that every reader refuses the same things with the same kind of message.
#include <istream>
#include <nlohmann/json.hpp>
#include <string>

namespace primgrasp {

/// Deepest nesting of arrays and objects a JSON input may have. The project's formats nest at
/// most 6 deep; the bound keeps nlohmann's recursive dump() and comparisons (used in error
/// messages) off the end of the stack for an input of 100,000 nested '['.
inline constexpr int kMaxJsonDepth = 64;

/// Parses `in` as JSON. Throws InputError "<name>: malformed JSON: <nlohmann's message>" for
/// a syntax error or a number too large for a double, and "<name>: JSON nested deeper than 64
/// levels" beyond kMaxJsonDepth.
nlohmann::json parse_json_input(std::istream& in, const std::string& name);

}  // namespace primgrasp
