add_library(dupin_api STATIC options.cpp error_codes.cpp result_json.cpp fabrication_json.cpp statistics_json.cpp guidance_json.cpp request.cpp request_size.cpp hops.cpp media_type.cpp)
target_include_directories(dupin_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dupin_api PUBLIC dupin_pipeline nlohmann_json::nlohmann_json)
target_link_libraries(dupin_api PRIVATE $<BUILD_INTERFACE:dupin_warnings>)
