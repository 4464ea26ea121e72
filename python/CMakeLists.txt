# The `primgrasp` Python module (pybind11), built when Python 3 with its headers and pybind11
# are found. Debian's interpreter is the default: it is the one python3-numpy,
# python3-pytest and pybind11-dev belong to (a pyenv python3 earlier on PATH has none of them).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 the primgrasp module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "primgrasp: no Python module (Python3 found: ${Python3_FOUND}, pybind11 found: "
                 "${pybind11_FOUND})")
  return()
endif()

file(GLOB python_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
# NO_EXTRAS: no link-time optimisation (its serial-LTRANS note is a warning on every build).
pybind11_add_module(primgrasp_python NO_EXTRAS ${python_sources})
set_target_properties(primgrasp_python PROPERTIES OUTPUT_NAME primgrasp)
target_compile_options(primgrasp_python PRIVATE -Wall -Wextra)
target_link_libraries(primgrasp_python PRIVATE primgrasp::io primgrasp::planner
  primgrasp::perception primgrasp::hands primgrasp::objects)

set(PRIMGRASP_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING
    "Where `cmake --install` puts the primgrasp Python module (relative to the prefix)")
install(TARGETS primgrasp_python LIBRARY DESTINATION ${PRIMGRASP_PYTHON_INSTALL_DIR})
