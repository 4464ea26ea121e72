#include <primgrasp/objects/error.hpp>
#include <primgrasp/physics/check_grasp.hpp>

namespace primgrasp {

LiftResult check_grasp(const Scene&, const HandModel&, const PlannedGrasp&, const LiftRequest&) {
  throw std::logic_error("check_grasp: not implemented yet");
}

}  // namespace primgrasp
