// The `primgrasp` Python module: hands, scenes and clouds in; extract() and plan() with the C++
// request fields as keywords; results as plain Python objects (types.SimpleNamespace) with
// numpy arrays for poses, and to_json() giving the command's JSON. The GIL is released while
// perception and the planner run, so Python threads plan in parallel.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <memory>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/io/moveit_grasp.hpp>
#include <primgrasp/io/plan_input.hpp>
#include <primgrasp/io/plan_json.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/perception.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>

#include "numpy_cloud.hpp"
#include "request_kwargs.hpp"

namespace py = pybind11;

namespace primgrasp::python {

namespace {

/// A file argument that does not exist raises FileNotFoundError (an OSError) with the C++
/// message ("<file>: no such file").
std::filesystem::path existing(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    PyErr_SetString(PyExc_FileNotFoundError, (file.string() + ": no such file").c_str());
    throw py::error_already_set();
  }
  return file;
}

py::object namespace_of(py::dict fields) {
  return py::module_::import("types").attr("SimpleNamespace")(**fields);
}

py::object json_value(const nlohmann::json& value) {
  return py::module_::import("json").attr("loads")(value.dump());
}

Eigen::Matrix4d matrix(const Eigen::Isometry3d& pose) { return pose.matrix(); }

/// A plan's input: the scene (frame, table, objects), and for a cloud the primitives' inliers.
struct Input {
  PlanInput input;
};

/// A plan's result with what its JSON needs (the input and the hand it was planned with).
struct Plan {
  PlanInput input;
  PlanResult result;
  std::shared_ptr<const HandModel> hand;
  std::uint64_t seed = 1;
};

py::object grasp_object(const PlannedGrasp& grasp, const std::string& object, int rank,
                        const HandModel& hand) {
  py::dict g;
  g["id"] = grasp_id(object, rank);
  g["rank"] = rank;
  g["method"] = grasp_method_name(grasp.method);
  g["pregrasp"] = pregrasp_name(grasp.pregrasp);
  g["pose"] = matrix(grasp.pose);
  g["tcp_pose"] = matrix(grasp.pose * hand.T_palm_tcp());
  g["flange_pose"] = matrix(grasp.pose * hand.T_palm_flange());
  g["approach"] = Eigen::Vector3d(grasp.approach);
  g["approach_travel"] = grasp.approach_travel;
  py::dict dofs, joints;
  for (const auto& [name, value] : grasp.dofs) dofs[py::str(name)] = value;
  for (const auto& [name, value] : grasp.joints) joints[py::str(name)] = value;
  g["dofs"] = dofs;
  g["joints"] = joints;
  g["epsilon"] = grasp.quality.epsilon;
  g["volume"] = grasp.quality.volume;
  g["force_closure"] = grasp.quality.force_closure;
  // None unless planned with robustness=... (and re-executed on the perturbed models).
  g["p_force_closure"] =
      grasp.robustness ? py::object(py::float_(grasp.robustness->p_force_closure)) : py::none();
  g["epsilon_q25"] =
      grasp.robustness ? py::object(py::float_(grasp.robustness->epsilon_q25)) : py::none();
  g["robust_shortlisted"] =
      grasp.robustness ? py::object(py::bool_(grasp.robustness->shortlisted)) : py::none();
  py::list contacts;
  for (const Contact& c : grasp.contacts) {
    py::dict contact;
    contact["link"] = c.link;
    contact["position"] = Eigen::Vector3d(c.position);
    contact["normal"] = Eigen::Vector3d(c.normal);
    contacts.append(namespace_of(contact));
  }
  g["contacts"] = contacts;
  return namespace_of(g);
}

py::list plan_objects(const Plan& plan) {
  py::list objects;
  for (const ObjectPlan& object : plan.result.objects) {
    py::dict o;
    o["name"] = object.name;
    py::list grasps;
    for (std::size_t g = 0; g < object.grasps.size(); ++g)
      grasps.append(
          grasp_object(object.grasps[g], object.name, static_cast<int>(g) + 1, *plan.hand));
    o["grasps"] = grasps;
    o["no_grasp_reason"] = no_grasp_reason(object);
    o["candidates"] = object.candidates;
    o["executed"] = object.executed;
    o["force_closure"] = object.force_closure;
    o["planning_ms"] = object.planning_ms;
    objects.append(namespace_of(o));
  }
  return objects;
}

/// The input of plan(): a file (str or os.PathLike), a cloud array, a Scene or an Input.
/// `seed` seeds perception's RANSAC (a cloud); perception runs on request.threads.
PlanInput plan_input_of(const py::object& source, const PlanRequest& request, std::uint64_t seed) {
  if (py::isinstance<Input>(source)) return source.cast<const Input&>().input;
  if (py::isinstance<Scene>(source)) {
    PlanInput input;
    input.scene = source.cast<const Scene&>();
    return input;
  }
  if (py::isinstance<py::array>(source)) {
    const perception::Cloud cloud = cloud_from_array(source.cast<py::array>());
    py::gil_scoped_release release;
    return plan_input_from_cloud(cloud, seed, request.threads);
  }
  if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
    const std::filesystem::path file = existing(source.cast<std::filesystem::path>());
    py::gil_scoped_release release;
    return load_plan_input(file, false, seed, request.threads);
  }
  throw py::type_error(
      "plan(): input: expected a file path, an (N,3) or (H,W,3) array, a Scene "
      "or an Input, got " +
      std::string(py::str(py::type::of(source).attr("__name__"))));
}

Plan run_plan(const py::object& source, const std::shared_ptr<const HandModel>& hand,
              std::uint64_t seed, const py::kwargs& kwargs) {
  PlanRequest request = plan_request_from(kwargs);
  // The perturbations follow plan()'s seed unless robustness={"seed": ...} sets their own.
  if (!(kwargs.contains("robustness") && kwargs["robustness"].cast<py::dict>().contains("seed")))
    request.robustness.seed = seed;
  Plan plan;
  plan.input = plan_input_of(source, request, seed);
  // A cloud's observed points are its obstacle, as for `primgrasp plan` (null for a scene).
  request.observed = plan.input.observed;
  plan.hand = hand ? hand : std::make_shared<const HandModel>(HandModel::barrett());
  plan.seed = seed;
  {
    py::gil_scoped_release release;
    plan.result = primgrasp::plan(plan.input.scene, *plan.hand, request);
  }
  return plan;
}

py::object extraction_object(const perception::PerceptionResult& result) {
  py::dict out;
  if (result.table) {
    py::dict table;
    table["normal"] = Eigen::Vector3d(result.table->normal);
    table["offset"] = result.table->offset;
    table["points"] = result.table_indices.size();
    table["pose"] = matrix(result.T_camera_table);
    out["table"] = namespace_of(table);
  } else {
    out["table"] = py::none();
  }
  py::list objects;
  for (std::size_t i = 0; i < result.objects.size(); ++i) {
    py::dict o;
    o["name"] = "object_" + std::to_string(i);
    o["points"] = result.objects[i].indices.size();
    py::list primitives;
    for (const auto& detected : result.objects[i].primitives) {
      py::dict p = json_value(primitive_to_json(detected.primitive));
      p["inliers"] = detected.inliers;
      primitives.append(p);
    }
    o["primitives"] = primitives;
    objects.append(namespace_of(o));
  }
  out["objects"] = objects;
  out["reason"] = result.reason;
  out["frame"] = "camera";
  out["scene"] = perception::to_scene(result).scene;
  return namespace_of(out);
}

/// Hand: the hand models.
void bind_hand(py::module_& m) {
  py::class_<HandModel, std::shared_ptr<HandModel>>(m, "Hand",
                                                    "A hand model (immutable, shareable)")
      .def_static(
          "barrett", [] { return std::make_shared<HandModel>(HandModel::barrett()); },
          "The Barrett BH8-282 shipped with primgrasp")
      .def_static(
          "load",
          [](const std::filesystem::path& file) {
            return std::make_shared<HandModel>(HandModel::load(existing(file)));
          },
          py::arg("file"), "A hand description (.hand.json) or a URDF")
      .def_property_readonly("name", &HandModel::name)
      .def_property_readonly("dofs",
                             [](const HandModel& h) {
                               std::vector<std::string> names;
                               for (const HandDof& d : h.dofs()) names.push_back(d.name);
                               return names;
                             })
      .def_property_readonly("joints",
                             [](const HandModel& h) {
                               std::vector<std::string> names;
                               for (const HandJoint& j : h.joints())
                                 if (j.type != JointType::Fixed) names.push_back(j.name);
                               return names;
                             })
      .def_property_readonly("flange_link", &HandModel::flange_link)
      .def_property_readonly("T_palm_flange",
                             [](const HandModel& h) { return matrix(h.T_palm_flange()); })
      .def_property_readonly("T_palm_tcp",
                             [](const HandModel& h) { return matrix(h.T_palm_tcp()); });
}

/// Scene, Input and load_input(): what a plan reads.
void bind_inputs(py::module_& m) {
  py::class_<Scene>(m, "Scene", "Objects (primitives, meshes) and a table, in one frame")
      .def_static(
          "load", [](const std::filesystem::path& file) { return load_scene(existing(file)); },
          py::arg("file"))
      .def_readonly("frame", &Scene::frame)
      .def_property_readonly("objects",
                             [](const Scene& s) {
                               std::vector<std::string> names;
                               for (const Object& o : s.objects) names.push_back(o.name);
                               return names;
                             })
      .def_property_readonly("has_table", [](const Scene& s) { return s.table.has_value(); })
      .def("to_json", [](const Scene& s) { return scene_to_json(s).dump(2); });

  py::class_<Input>(m, "Input", "A plan's input read from a file: a scene, a mesh or a cloud")
      .def_property_readonly("scene", [](const Input& i) { return i.input.scene; })
      .def_property_readonly("kind",
                             [](const Input& i) {
                               switch (i.input.kind) {
                                 case InputKind::Mesh:
                                   return "mesh";
                                 case InputKind::Cloud:
                                   return "cloud";
                                 case InputKind::Scene:
                                   break;
                               }
                               return "scene";
                             })
      .def_property_readonly("reason", [](const Input& i) { return i.input.reason; });

  m.def(
      "load_input",
      [](const std::filesystem::path& file, const std::string& units, std::uint64_t seed,
         int threads) {
        if (units != "m" && units != "mm")
          throw InputError("load_input(): units: must be m or mm, got '" + units + "'");
        const std::filesystem::path checked = existing(file);
        py::gil_scoped_release release;
        return Input{load_plan_input(checked, units == "mm", seed, threads)};
      },
      py::arg("file"), py::kw_only(), py::arg("units") = "m", py::arg("seed") = 1,
      py::arg("threads") = 1,
      "A scene (.json), a mesh or a cloud (.pcd, .ply); a cloud goes through perception");
}

/// load_cloud() and extract(): clouds and perception.
void bind_perception(py::module_& m) {
  m.def(
      "load_cloud",
      [](const std::filesystem::path& file) {
        return cloud_to_array(perception::load_cloud(existing(file)));
      },
      py::arg("file"), "A PCD or PLY cloud as an (H,W,3) float32 array (NaN: no return)");

  m.def(
      "extract",
      [](const py::object& cloud, const py::kwargs& kwargs) {
        const perception::PerceptionRequest request = perception_request_from(kwargs);
        perception::Cloud points;
        if (py::isinstance<py::array>(cloud))
          points = cloud_from_array(cloud.cast<py::array>());
        else
          points = perception::load_cloud(existing(cloud.cast<std::filesystem::path>()));
        perception::PerceptionResult result;
        {
          py::gil_scoped_release release;
          result = perception::extract(points, request);
        }
        return extraction_object(result);
      },
      py::arg("cloud"),
      "Table, clusters and primitives of a cloud (an (N,3)/(H,W,3) array or a file); keywords "
      "are PerceptionRequest's fields");
}

/// PlanResult and plan().
void bind_planning(py::module_& m) {
  py::class_<Plan>(m, "PlanResult", "Ranked grasps per object")
      .def_property_readonly("objects", &plan_objects)
      .def_property_readonly("frame", [](const Plan& p) { return p.input.scene.frame; })
      .def_property_readonly("planning_ms", [](const Plan& p) { return p.result.planning_ms; })
      .def(
          "to_json",
          [](const Plan& p, int indent) {
            return plan_json(p.input, p.result, *p.hand, p.seed).dump(indent);
          },
          py::arg("indent") = 2, "The JSON of `primgrasp plan --json`")
      .def(
          "to_moveit",
          [](const Plan& p, int indent) {
            return moveit_grasps(p.result, p.input.scene, *p.hand).dump(indent);
          },
          py::arg("indent") = 2,
          "The grasps as moveit_msgs/Grasp JSON (`primgrasp plan --format moveit`)");

  m.def(
      "plan",
      [](const py::object& input, std::shared_ptr<HandModel> hand, std::uint64_t seed,
         const py::kwargs& kwargs) { return run_plan(input, hand, seed, kwargs); },
      py::arg("input"), py::kw_only(), py::arg("hand") = nullptr, py::arg("seed") = 1,
      "Plans every object of `input` (a file, a cloud array, a Scene or an Input) with `hand` "
      "(default: the Barrett hand); `seed` seeds perception's RANSAC for a cloud (the command's "
      "--seed); the other keywords are PlanRequest's fields");
}

}  // namespace

}  // namespace primgrasp::python

PYBIND11_MODULE(primgrasp, m) {
  using namespace primgrasp;
  using namespace primgrasp::python;
  m.doc() =
      "primgrasp: grasp planning on shape primitives (GraspIt!-style). Lengths in metres, "
      "angles in radians; poses are 4x4 numpy arrays in the input's frame.";

  // InputError derives from std::invalid_argument: pybind11 raises it as ValueError with the
  // C++ message.

  bind_hand(m);
  bind_inputs(m);
  bind_perception(m);
  bind_planning(m);
}
