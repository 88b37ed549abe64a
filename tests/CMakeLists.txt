# One executable per tests/<lib>_<what>_test.cpp; <lib> (the file name up to the first '_')
# picks the stage library it links, plus the generators and measures every test uses.
# "pipeline_*" tests link the driver; "api_*", "cli_*" and "server_*" the API layer on top.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${test_sources})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX MATCH "^[a-z]+" lib ${name})
  add_executable(${name} ${src})
  if(lib STREQUAL "pipeline")
    set(stage_lib dupin_pipeline)
  elseif(lib STREQUAL "api" OR lib STREQUAL "cli" OR lib STREQUAL "server")
    if(NOT TARGET dupin_api)
      continue()
    endif()
    set(stage_lib dupin_api)
  else()
    set(stage_lib dupin_${lib})
  endif()
  target_link_libraries(${name} PRIVATE ${stage_lib} dupin_generate dupin_measure dupin_io
    GTest::gtest GTest::gtest_main Threads::Threads)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE DUPIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DUPIN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# server_* tests also link the HTTP layer (server/), when it is built.
if(TARGET dupin_server_lib)
  foreach(src ${test_sources})
    get_filename_component(name ${src} NAME_WE)
    if(name MATCHES "^server_" AND TARGET ${name})
      target_link_libraries(${name} PRIVATE dupin_server_lib)
    endif()
  endforeach()
endif()
