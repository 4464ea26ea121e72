#pragma once
/// Keyword arguments of the Python functions as the C++ requests: each keyword is the request
/// field of the same name (PlanRequest, its GraspRequest `grasp` as a dict, PerceptionRequest),
/// checked by the C++ validation, so the messages are the C++ ones.
#include <pybind11/pybind11.h>

#include <primgrasp/perception/perception_request.hpp>
#include <primgrasp/planner/plan.hpp>

namespace primgrasp::python {

/// PlanRequest from keywords: method ("planner", "heuristic", "both"), density, top_k, mu,
/// include_without_force_closure, threads, view_direction (3 floats), standoff,
/// max_span, grasp (a dict of GraspRequest fields: contact_band, max_travel, max_backoffs,
/// backoff_step, merge_radius, cone_edges, compute_volume). Throws TypeError for an unknown
/// keyword, ValueError (the C++ InputError) for a value that breaks a rule.
PlanRequest plan_request_from(const pybind11::dict& kwargs);

/// PerceptionRequest from keywords named as its fields (perception::set_param's names; vectors
/// as 3 floats). Throws TypeError for an unknown keyword, ValueError for a bad value.
perception::PerceptionRequest perception_request_from(const pybind11::dict& kwargs);

}  // namespace primgrasp::python
