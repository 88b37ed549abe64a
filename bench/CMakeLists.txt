# dupin-bench checks the server's admission estimate (server/memory_estimate.h) against measured
# peaks, so it needs the server library.
if(NOT TARGET dupin_server_lib)
  message(STATUS "dupin-bench skipped: it needs the server library (DUPIN_BUILD_SERVER=ON)")
  return()
endif()
add_executable(dupin-bench dupin_bench.cpp scaling_real.cpp)
target_link_libraries(dupin-bench PRIVATE dupin_api dupin_warnings)
target_compile_definitions(dupin-bench PRIVATE DUPIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(dupin-bench PRIVATE dupin_server_lib)
