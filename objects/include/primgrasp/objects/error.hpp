#pragma once
/// The project's error type for bad input: a file, a field or an argument that breaks a rule.
#include <stdexcept>
#include <string>

namespace primgrasp {

/// Thrown for bad input at an API edge. The message is one line naming the file and/or the
/// field or argument, its value where it helps, and the rule it breaks, e.g.
/// `scene.json: objects[0].primitives[1].radius: must be positive, got -0.02`.
/// The CLI prints what() on stderr and exits with status 2.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace primgrasp
