# Every third-party package primgrasp's libraries use; shared by the build and the installed
# package config (find_dependency there, find_package here).
include(CMakeFindDependencyMacro)
if(NOT COMMAND primgrasp_find)
  macro(primgrasp_find)
    if(PRIMGRASP_FINDING_FOR_CONFIG)
      find_dependency(${ARGN})
    else()
      find_package(${ARGN} REQUIRED)
    endif()
  endmacro()
endif()
primgrasp_find(Eigen3 3.3 NO_MODULE)
primgrasp_find(nlohmann_json 3)
primgrasp_find(assimp)
primgrasp_find(urdfdom)
primgrasp_find(fcl)
primgrasp_find(octomap)  # the observed-points obstacle: fcl::OcTree over an octomap::OcTree
primgrasp_find(Qhull)
primgrasp_find(Bullet MODULE)  # CMake's FindBullet: absolute paths (Debian's BulletConfig has relative ones)
primgrasp_find(TBB)
primgrasp_find(nanoflann)  # perception's k-nearest-neighbour normals
primgrasp_find(PCL 1.10 COMPONENTS common io kdtree search features filters sample_consensus octree
               segmentation surface)
