# primgrasp_add_module(NAME): the library primgrasp_NAME (alias primgrasp::NAME) from
# NAME/src/*.cpp with public headers in NAME/include, installed and exported.
function(primgrasp_add_module name)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
  add_library(primgrasp_${name} ${sources})
  add_library(primgrasp::${name} ALIAS primgrasp_${name})
  set_target_properties(primgrasp_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(primgrasp_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  install(TARGETS primgrasp_${name} EXPORT primgraspTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
