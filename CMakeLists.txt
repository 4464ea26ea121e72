cmake_minimum_required(VERSION 3.16)
# C is needed: Debian's PCL config pulls VTK, whose MPI target needs the C language.
project(primgrasp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# The one place of the warning flags: every target of this project (libraries, the program,
# tests, benches) builds with them, and the build is kept free of warnings.
add_compile_options(-Wall -Wextra)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PRIMGRASP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PRIMGRASP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(PRIMGRASP_BUILD_PYTHON "Build the Python module (when Python 3 and pybind11 are found)" ON)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(PrimgraspDependencies)
include(PrimgraspModule)
include(PrimgraspSanitizers)

# Where the shipped hand models live: the source tree for builds, share/ once installed.
set(PRIMGRASP_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/primgrasp")

add_subdirectory(objects)
add_subdirectory(hands)
add_subdirectory(camera)
add_subdirectory(perception)
add_subdirectory(planner)
add_subdirectory(physics)
add_subdirectory(io)
add_subdirectory(trial)
add_subdirectory(src)
if(PRIMGRASP_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(PRIMGRASP_BUILD_TESTS OR PRIMGRASP_BUILD_BENCHMARKS)
  add_subdirectory(tests/support)  # the fixtures tests and benches share
endif()
if(PRIMGRASP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PRIMGRASP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(PRIMGRASP_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

include(CMakePackageConfigHelpers)
install(EXPORT primgraspTargets NAMESPACE primgrasp::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/primgrasp)
configure_package_config_file(cmake/primgraspConfig.cmake.in
  "${PROJECT_BINARY_DIR}/primgraspConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/primgrasp)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/primgraspConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/primgraspConfig.cmake"
              "${PROJECT_BINARY_DIR}/primgraspConfigVersion.cmake"
              cmake/PrimgraspDependencies.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/primgrasp)
