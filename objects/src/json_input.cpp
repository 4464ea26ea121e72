#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/json_input.hpp>

namespace primgrasp {

nlohmann::json parse_json_input(std::istream& in, const std::string& name) {
  using nlohmann::json;
  // nlohmann's parser itself is iterative; the depth is checked as each array or object opens,
  // before a deep document is ever built.
  const json::parser_callback_t bound_depth = [&name](int depth, json::parse_event_t event, json&) {
    if ((event == json::parse_event_t::object_start || event == json::parse_event_t::array_start) &&
        depth >= kMaxJsonDepth)
      throw InputError(name + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                       " levels");
    return true;
  };
  try {
    return json::parse(in, bound_depth);
  } catch (const json::exception& e) {
    throw InputError(name + ": malformed JSON: " + e.what());
  }
}

}  // namespace primgrasp
