# Built against an installed primgrasp, as robot code would be:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.16)
project(primgrasp_examples LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(primgrasp CONFIG REQUIRED)
add_executable(robot_loop robot_loop.cpp)
target_link_libraries(robot_loop PRIVATE primgrasp::planner)
