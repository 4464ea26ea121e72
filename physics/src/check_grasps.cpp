#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <primgrasp/objects/error.hpp>
#include <primgrasp/physics/check_grasp.hpp>
#include <string>

namespace primgrasp {

std::vector<LiftResult> check_grasps(const Scene& truth, const HandModel& hand,
                                     const std::vector<PlannedGrasp>& grasps,
                                     const LiftRequest& request, int threads) {
  validate(request);
  if (threads < 0)
    throw InputError("check_grasps: threads: must be >= 0 (0 = all cores), got " +
                     std::to_string(threads));
  std::vector<LiftResult> results(grasps.size());
  // Each check builds its own Bullet world, so the checks share only the immutable inputs and
  // the order of evaluation cannot change a result.
  auto run = [&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, grasps.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t i = range.begin(); i != range.end(); ++i)
                          results[i] = check_grasp(truth, hand, grasps[i], request);
                      });
  };
  if (threads == 1 || grasps.size() < 2) {
    for (std::size_t i = 0; i < grasps.size(); ++i)
      results[i] = check_grasp(truth, hand, grasps[i], request);
  } else {
    tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
    arena.execute(run);
  }
  return results;
}

}  // namespace primgrasp
