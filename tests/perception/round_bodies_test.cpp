// A round body seen from above is one object: its dome crowds the points of a few heights like a
// box's top face, which the stacked-objects cut must not take for one (the thesis's cuddly toy,
// seen from the trial's viewpoint, had its head cut into four slabs, each a sphere of its own).
#include <gtest/gtest.h>

#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/perception.hpp>
#include <string>
#include <vector>

#include "support/hand_view.hpp"
#include "support/test_data.hpp"

namespace primgrasp::perception {
namespace {

// The thesis object `name` alone on the table, seen from 0.6 m above and 0.6 m out at
// `azimuth` (rad about z) as the trial's hand-mounted camera sees it, with noise `seed`.
PerceptionResult seen_alone(const std::string& name, double azimuth, std::uint64_t seed) {
  const Scene truth = load_scene(testing::source_dir() / "examples/trials/thesis_objects.json");
  for (const auto& object : truth.objects) {
    if (object.name != name) continue;
    PerceptionRequest perception;
    perception.threads = 1;
    return extract(testing::hand_view_alone(truth, object, azimuth, seed).cloud.cloud, perception);
  }
  ADD_FAILURE() << "no object " << name;
  return {};
}

TEST(RoundBodies, CuddlyToysHeadIsOneSphereNotStackedSlabs) {
  for (int view = 0; view < 6; ++view) {
    const double azimuth = -0.4 + 0.16 * view;
    const auto result = seen_alone("cuddly_toy", azimuth, 11 + view);
    // Spheres of the head: best primitives that are spheres of 3.5-6 cm (the head's 0.09 x
    // 0.09 x 0.084 m ellipsoid).
    int head_spheres = 0;
    for (const auto& object : result.objects) {
      if (object.primitives.empty()) continue;
      const auto* s = std::get_if<Sphere>(&object.primitives[0].primitive);
      if (s && s->radius > 0.035 && s->radius < 0.06) ++head_spheres;
    }
    EXPECT_EQ(head_spheres, 1) << "view " << view << ": " << result.objects.size() << " objects";
    EXPECT_LE(result.objects.size(), 2u) << "view " << view << ": head and body at most";
  }
}

}  // namespace
}  // namespace primgrasp::perception
