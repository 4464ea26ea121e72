#pragma once
/// The field checks of the physics requests: each throws InputError
/// "<Request>.<field>: must be <rule>, got <value>".
#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <sstream>

namespace primgrasp::physics_detail {

inline void require(bool ok, const char* request, const char* field, const char* rule,
                    double value) {
  if (ok) return;
  std::ostringstream message;
  message << request << "." << field << ": must be " << rule << ", got " << value;
  throw InputError(message.str());
}

inline void require_positive(double value, const char* request, const char* field) {
  require(std::isfinite(value) && value > 0.0, request, field, "positive", value);
}

inline void require_non_negative(double value, const char* request, const char* field) {
  require(std::isfinite(value) && value >= 0.0, request, field, ">= 0", value);
}

}  // namespace primgrasp::physics_detail
