find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(TBB REQUIRED)
find_package(assimp REQUIRED)
file(GLOB cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(primgrasp ${cli_sources})
target_compile_definitions(primgrasp PRIVATE PRIMGRASP_VERSION="${PROJECT_VERSION}")
target_link_libraries(primgrasp PRIVATE primgrasp::objects primgrasp::hands primgrasp::camera
  primgrasp::perception primgrasp::planner primgrasp::io primgrasp::physics primgrasp::trial
  CLI11::CLI11 SQLite::SQLite3 OpenSSL::Crypto TBB::tbb assimp::assimp pcl_io pcl_common)
install(TARGETS primgrasp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
