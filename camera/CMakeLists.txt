primgrasp_add_module(camera)
target_link_libraries(primgrasp_camera
  PUBLIC primgrasp::objects
  PRIVATE ${BULLET_LIBRARIES} pcl_common pcl_io)
target_include_directories(primgrasp_camera SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS})
