add_executable(dupin dupin.cpp)
target_link_libraries(dupin PRIVATE dupin_pipeline)
target_compile_options(dupin PRIVATE -Wall -Wextra -Wno-unused-parameter)
