add_executable(dupin dupin.cpp)
target_link_libraries(dupin PRIVATE dupin_api)
target_compile_definitions(dupin PRIVATE DUPIN_VERSION="${PROJECT_VERSION}")
target_link_libraries(dupin PRIVATE $<BUILD_INTERFACE:dupin_warnings>)
