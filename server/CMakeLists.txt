# dupin-server: HTTP logic in dupin_server_lib (tests link it), the binary is main.cpp only.
find_package(PkgConfig REQUIRED)
# Debian's cpp-httplib 0.11 is a compiled library; its .pc sets the CPPHTTPLIB_*_SUPPORT defines
# it was built with (OpenSSL, zlib, brotli) — other defines would break the ABI.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(ZLIB REQUIRED)

add_library(dupin_server_lib STATIC
  server.cpp rest_routes.cpp hops_routes.cpp http_hooks.cpp pipeline_runner.cpp body.cpp gzip.cpp peer.cpp
  access_log.cpp reply.cpp memory_estimate.cpp config.cpp cors.cpp connection.cpp metrics.cpp worker_pool.cpp
  viewer_dir.cpp progress_stream.cpp)
target_include_directories(dupin_server_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dupin_server_lib PUBLIC dupin_api PkgConfig::HTTPLIB ZLIB::ZLIB Threads::Threads)
target_compile_definitions(dupin_server_lib PRIVATE DUPIN_VERSION="${PROJECT_VERSION}"
  DUPIN_SOURCE_VIEWER_DIR="${PROJECT_SOURCE_DIR}/clients/viewer/dist")
target_link_libraries(dupin_server_lib PRIVATE $<BUILD_INTERFACE:dupin_warnings>)

add_executable(dupin-server main.cpp)
target_link_libraries(dupin-server PRIVATE dupin_server_lib)
target_link_libraries(dupin-server PRIVATE $<BUILD_INTERFACE:dupin_warnings>)

# `cmake --install`: <prefix>/bin/dupin-server and the built viewer (npm run build in
# clients/viewer) in <prefix>/share/dupin/viewer, where the binary looks for it (viewer_dir.h).
# Literal paths, not GNUInstallDirs: the binary finds the viewer by this relative layout.
install(TARGETS dupin-server RUNTIME DESTINATION bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/clients/viewer/dist/ DESTINATION share/dupin/viewer OPTIONAL)

if(DUPIN_BUILD_TESTS)
  enable_testing()  # the top level enables testing only after adding server/
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    # The real binary: saturation, deadline, disconnect, SIGTERM with requests in flight.
    add_test(NAME server_integration
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/server_integration_test.py $<TARGET_FILE:dupin-server>)
    set_tests_properties(server_integration PROPERTIES TIMEOUT 180)
  endif()
  find_program(CURL_PROGRAM curl)
  if(CURL_PROGRAM)
    add_test(NAME server_smoke
             COMMAND ${PROJECT_SOURCE_DIR}/tests/smoke/smoke-test.sh $<TARGET_FILE:dupin-server> $<TARGET_FILE:dupin>)
    set_tests_properties(server_smoke PROPERTIES TIMEOUT 120)
  endif()
endif()
