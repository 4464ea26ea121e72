primgrasp_add_module(physics)
# Bullet's HACD (libbullet-extras-dev): the convex decomposition of mesh bodies; libqhull_r: the
# hull of a mesh that is convex already.
find_library(PRIMGRASP_BULLET_HACD_LIBRARY NAMES HACD REQUIRED)
# Bullet stays private (check_grasp() takes and returns primgrasp types only). It is the
# single-precision build FindBullet finds, the one the camera links: one process must not load
# both the float and the float64 builds (same symbols, different layouts).
target_link_libraries(primgrasp_physics
  PUBLIC primgrasp::objects primgrasp::hands primgrasp::planner
  PRIVATE ${BULLET_LIBRARIES} ${PRIMGRASP_BULLET_HACD_LIBRARY} Qhull::qhull_r TBB::tbb)
target_include_directories(primgrasp_physics SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
