primgrasp_add_module(camera)
# PCL is public: RenderedCloud holds a pcl::PointCloud. Bullet and TBB stay private (the ray
# casts are behind render()). Bullet is the single-precision build FindBullet finds: the
# hits are recomputed in double (exact ray-triangle plane, then onto the analytic primitive
# surface), so Bullet's float only has to find the right triangle.
target_link_libraries(primgrasp_camera
  PUBLIC primgrasp::objects pcl_common
  PRIVATE ${BULLET_LIBRARIES} pcl_io TBB::tbb)
target_include_directories(primgrasp_camera SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
