#pragma once
/// The planner's one parallel loop: every index on its own slot, so results do not depend on
/// the thread count.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cstddef>

namespace primgrasp::planner_detail {

/// Calls body(i) for i in [0, n) on `threads` workers (0: all cores). Each i writes only its
/// own slot, so the result does not depend on the thread count.
template <typename Body>
void for_each_index(std::size_t n, int threads, const Body& body) {
  if (threads == 1 || n < 2) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  tbb::task_arena arena(threads == 0 ? tbb::task_arena::automatic : threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t i = range.begin(); i != range.end(); ++i) body(i);
                      });
  });
}

}  // namespace primgrasp::planner_detail
