add_executable(dupin-bench dupin_bench.cpp)
target_link_libraries(dupin-bench PRIVATE dupin_api dupin_warnings)
target_compile_definitions(dupin-bench PRIVATE DUPIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
