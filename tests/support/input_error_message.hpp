#pragma once
/// The message of the InputError a call throws, for tests of bad input.
#include <primgrasp/objects/error.hpp>
#include <string>

namespace primgrasp::testing {

/// What `call()` threw as InputError, or "(no error)" when it returned.
template <class Call>
std::string input_error_message(Call&& call) {
  try {
    call();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace primgrasp::testing
