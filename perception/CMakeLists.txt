primgrasp_add_module(perception)
target_link_libraries(primgrasp_perception
  PUBLIC primgrasp::objects pcl_common pcl_io pcl_kdtree pcl_search pcl_features pcl_filters
         pcl_sample_consensus pcl_segmentation pcl_surface pcl_octree)
# nanoflann: the k-d tree of the normals' neighbour search (src/nanoflann_search.hpp)
target_link_libraries(primgrasp_perception PRIVATE nanoflann::nanoflann)
target_include_directories(primgrasp_perception SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
