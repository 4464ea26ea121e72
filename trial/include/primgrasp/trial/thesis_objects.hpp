#pragma once
/// The nine objects of the thesis's robot experiment (its section 5.4, Table 5.2) as their
/// real shapes, rather than as the primitives perception fits to them. Sizes are estimates of
/// typical objects of each kind (the thesis gives none); examples/trials/README.md lists them.
#include <filesystem>
#include <primgrasp/objects/object.hpp>
#include <primgrasp/objects/scene.hpp>
#include <string>
#include <vector>

namespace primgrasp::trial {

/// One object in its own frame: standing (or lying) on z = 0, centred on the z axis.
struct ThesisObject {
  /// The body: a primitive where the object is one (soccer ball, box), else a closed mesh
  /// (MeshBody::file = "<name>.ply", pose identity, scale 1).
  Object object;
  std::string shape;  ///< what the body is, for the README ("revolved profile with ...")
};

/// The nine objects, in the thesis's order: soccer_ball, bottle, box, cuddly_toy,
/// massage_ball, wooden_pentagon, spectacle_case, sponge, creme_tube.
std::vector<ThesisObject> thesis_objects();

/// The scene of examples/trials/thesis_objects.json: the table z = 0 and the nine objects in a
/// row along y, 0.3 m apart, in the order of thesis_objects(); mesh bodies at their place
/// through MeshBody::pose.
Scene thesis_objects_scene();

/// Writes every mesh of thesis_objects() as `dir`/<name>.ply (binary PLY through assimp) and
/// the scene as `dir`/thesis_objects.json. Throws InputError when a file cannot be written.
void write_thesis_objects(const std::filesystem::path& dir);

/// The spacing of the objects in the scene (m), and the distance the trials keep between
/// objects: wider than the open Barrett hand (0.31 m across its fingertips) would be better,
/// but the trials place one object at a time.
inline constexpr double kThesisObjectSpacing = 0.3;

}  // namespace primgrasp::trial
