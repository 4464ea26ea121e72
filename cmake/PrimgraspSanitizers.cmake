# Sanitizer and fuzzing builds (scripts/test-sanitizers). Applied to every target of the tree,
# third-party libraries stay as Debian built them.
#   PRIMGRASP_SANITIZE = "address,undefined" or "thread" (empty: none)
#   PRIMGRASP_BUILD_FUZZERS: the libFuzzer targets of fuzz/ (clang only); the libraries the
#   readers live in then get coverage instrumentation (-fsanitize=fuzzer-no-link, fuzz/) so
#   libFuzzer sees their branches; the other modules do not need it (it costs ~10% compile time).
set(PRIMGRASP_SANITIZE "" CACHE STRING "Sanitizers for the whole tree: address,undefined or thread")
option(PRIMGRASP_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (needs clang)" OFF)

if(PRIMGRASP_SANITIZE)
  # Line tables only: symbolized reports at a fraction of the build time of full -g.
  add_compile_options(-fsanitize=${PRIMGRASP_SANITIZE} -fno-omit-frame-pointer -gline-tables-only)
  add_link_options(-fsanitize=${PRIMGRASP_SANITIZE})
  if(PRIMGRASP_SANITIZE MATCHES "undefined")
    # A UB report fails the test instead of printing and going on.
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  if(PRIMGRASP_SANITIZE MATCHES "address")
    # Eigen's aligned allocator and the prebuilt PCL must agree on who frees aligned memory:
    # without this, pcl::ConvexHull reports a false "free of memory not malloc()-ed".
    add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
endif()

if(PRIMGRASP_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PRIMGRASP_BUILD_FUZZERS needs clang (libFuzzer): "
                        "configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
endif()
