#include "request_kwargs.hpp"

#include <pybind11/stl.h>

#include <array>
#include <functional>
#include <map>
#include <primgrasp/objects/error.hpp>
#include <sstream>
#include <string>

namespace py = pybind11;

namespace primgrasp::python {

namespace {

template <typename Request>
using Setters = std::map<std::string, std::function<void(Request&, const py::handle&)>>;

Eigen::Vector3d vector3(const std::string& name, const py::handle& value) {
  const std::vector<double> v = value.cast<std::vector<double>>();
  if (v.size() != 3)
    throw InputError(name + ": expected 3 numbers, got " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

template <typename Request>
void apply(Request& request, const py::dict& kwargs, const Setters<Request>& setters,
           const std::string& function) {
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key);
    const auto setter = setters.find(name);
    if (setter == setters.end()) {
      std::string known;
      for (const auto& [field, unused] : setters) known += (known.empty() ? "" : ", ") + field;
      throw py::type_error(function + ": unknown keyword '" + name + "' (known: " + known + ")");
    }
    try {
      setter->second(request, value);
    } catch (const py::cast_error&) {
      throw py::type_error(function + ": " + name + ": wrong type " +
                           std::string(py::str(py::type::of(value).attr("__name__"))));
    }
  }
}

Setters<GraspRequest> grasp_setters() {
  return {
      {"contact_band",
       [](GraspRequest& r, const py::handle& v) { r.contact_band = v.cast<double>(); }},
      {"max_travel", [](GraspRequest& r, const py::handle& v) { r.max_travel = v.cast<double>(); }},
      {"max_backoffs",
       [](GraspRequest& r, const py::handle& v) { r.max_backoffs = v.cast<int>(); }},
      {"backoff_step",
       [](GraspRequest& r, const py::handle& v) { r.backoff_step = v.cast<double>(); }},
      {"merge_radius",
       [](GraspRequest& r, const py::handle& v) { r.merge_radius = v.cast<double>(); }},
      {"cone_edges", [](GraspRequest& r, const py::handle& v) { r.cone_edges = v.cast<int>(); }},
      {"compute_volume",
       [](GraspRequest& r, const py::handle& v) { r.compute_volume = v.cast<bool>(); }},
  };
}

Setters<RobustnessRequest> robustness_setters() {
  return {
      {"enabled", [](RobustnessRequest& r, const py::handle& v) { r.enabled = v.cast<bool>(); }},
      {"samples", [](RobustnessRequest& r, const py::handle& v) { r.samples = v.cast<int>(); }},
      {"position_sigma",
       [](RobustnessRequest& r, const py::handle& v) {
         r.position_sigma = vector3("PlanRequest.robustness.position_sigma", v);
       }},
      {"angle_sigma",
       [](RobustnessRequest& r, const py::handle& v) { r.angle_sigma = v.cast<double>(); }},
      {"size_sigma",
       [](RobustnessRequest& r, const py::handle& v) { r.size_sigma = v.cast<double>(); }},
      {"spread_from_fit",
       [](RobustnessRequest& r, const py::handle& v) { r.spread_from_fit = v.cast<bool>(); }},
      {"object_error",
       [](RobustnessRequest& r, const py::handle& v) { r.object_error = v.cast<bool>(); }},
      {"quantile",
       [](RobustnessRequest& r, const py::handle& v) { r.quantile = v.cast<double>(); }},
      {"pool", [](RobustnessRequest& r, const py::handle& v) { r.pool = v.cast<int>(); }},
      {"max_failed",
       [](RobustnessRequest& r, const py::handle& v) { r.max_failed = v.cast<double>(); }},
      {"table_margin",
       [](RobustnessRequest& r, const py::handle& v) { r.table_margin = v.cast<double>(); }},
      {"min_p_force_closure",
       [](RobustnessRequest& r, const py::handle& v) { r.min_p_force_closure = v.cast<double>(); }},
      {"stop_error",
       [](RobustnessRequest& r, const py::handle& v) { r.stop_error = v.cast<double>(); }},
      {"seed", [](RobustnessRequest& r, const py::handle& v) { r.seed = v.cast<std::uint64_t>(); }},
  };
}

Setters<PlanRequest> plan_setters() {
  return {
      {"method",
       [](PlanRequest& r, const py::handle& v) {
         const std::string name = v.cast<std::string>();
         const std::optional<PlanMethod> method = parse_plan_method(name);
         if (!method)
           throw InputError("PlanRequest.method: must be planner, heuristic or both, got '" + name +
                            "'");
         r.method = *method;
       }},
      {"density", [](PlanRequest& r, const py::handle& v) { r.density = v.cast<int>(); }},
      {"top_k", [](PlanRequest& r, const py::handle& v) { r.top_k = v.cast<int>(); }},
      {"mu",
       [](PlanRequest& r, const py::handle& v) {
         r.mu = v.is_none() ? std::nullopt : std::optional<double>(v.cast<double>());
       }},
      {"include_without_force_closure",
       [](PlanRequest& r, const py::handle& v) {
         r.include_without_force_closure = v.cast<bool>();
       }},
      {"threads", [](PlanRequest& r, const py::handle& v) { r.threads = v.cast<int>(); }},
      {"view_direction",
       [](PlanRequest& r, const py::handle& v) {
         if (v.is_none())
           r.view_direction.reset();
         else
           r.view_direction = vector3("PlanRequest.view_direction", v);
       }},
      {"standoff", [](PlanRequest& r, const py::handle& v) { r.standoff = v.cast<double>(); }},
      {"table_clearance",
       [](PlanRequest& r, const py::handle& v) { r.table_clearance = v.cast<double>(); }},
      {"max_span",
       [](PlanRequest& r, const py::handle& v) {
         r.max_span = v.is_none() ? std::nullopt : std::optional<double>(v.cast<double>());
       }},
      {"grasp",
       [](PlanRequest& r, const py::handle& v) {
         apply(r.grasp, v.cast<py::dict>(), grasp_setters(), "plan(grasp=...)");
       }},
      {"robustness",
       [](PlanRequest& r, const py::handle& v) {
         r.robustness.enabled = true;  // asking for it turns it on unless enabled=False
         apply(r.robustness, v.cast<py::dict>(), robustness_setters(), "plan(robustness=...)");
       }},
  };
}

/// The keyword's value as set_param() reads it: booleans true/false, vectors "x,y,z", numbers
/// with every digit.
std::string param_text(const std::string& name, const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value)) return std::to_string(value.cast<long long>());
  if (py::isinstance<py::float_>(value)) {
    std::ostringstream s;
    s.precision(17);
    s << value.cast<double>();
    return s.str();
  }
  const Eigen::Vector3d v = vector3(name, value);
  std::ostringstream s;
  s.precision(17);
  s << v.x() << ',' << v.y() << ',' << v.z();
  return s.str();
}

}  // namespace

PlanRequest plan_request_from(const py::dict& kwargs) {
  PlanRequest request;
  apply(request, kwargs, plan_setters(), "plan()");
  validate(request);
  return request;
}

perception::PerceptionRequest perception_request_from(const py::dict& kwargs) {
  perception::PerceptionRequest request;
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key);
    const std::string param = name + "=" + param_text(name, value);
    try {
      perception::set_param(request, param);
    } catch (const InputError& error) {
      // set_param speaks of the command's flag; here the keyword is the argument.
      std::string message = error.what();
      const std::string flag = "--param " + param + ": ";
      if (message.rfind(flag, 0) == 0)
        message = "extract(): " + name + ": " + message.substr(flag.size());
      if (message.find("unknown") != std::string::npos) throw py::type_error(message);
      throw InputError(message);
    }
  }
  perception::validate(request);
  return request;
}

}  // namespace primgrasp::python
