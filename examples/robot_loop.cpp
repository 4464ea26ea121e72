// Robot code as it would call primgrasp: load the models once, then query per frame.
// Until the planner lands this prints the mass properties of each object of a scene.
#include <iostream>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/scene.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: robot_loop SCENE.json\n";
    return 2;
  }
  try {
    const primgrasp::Scene scene = primgrasp::load_scene(argv[1]);
    for (const primgrasp::Object& object : scene.objects) {
      const primgrasp::MassProperties mp = primgrasp::mass_properties(object);
      std::cout << object.name << ": volume " << mp.volume << " m^3, max radius "
                << mp.max_radius << " m\n";
    }
  } catch (const primgrasp::InputError& e) {
    std::cerr << "robot_loop: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
