# Client tests: each starts its own dupin-server on a loopback port, so they need the
# server target; the binary's path reaches them through DUPIN_SERVER_BIN.
if(NOT TARGET dupin-server)
  return()
endif()
find_program(DUPIN_PYTHON3 NAMES python3 REQUIRED)
find_program(DUPIN_BASH NAMES bash REQUIRED)
set(_env "DUPIN_SERVER_BIN=$<TARGET_FILE:dupin-server>" "PYTHONDONTWRITEBYTECODE=1")

add_test(NAME clients_python
  COMMAND ${DUPIN_PYTHON3} -m unittest -v test_python_client
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME clients_python_fabrication
  COMMAND ${DUPIN_PYTHON3} -m unittest -v test_python_fabrication
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME clients_grasshopper
  COMMAND ${DUPIN_PYTHON3} -m unittest -v test_grasshopper
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME clients_js COMMAND ${DUPIN_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_js_tests.sh)
add_test(NAME clients_js_fabrication COMMAND ${DUPIN_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_js_tests.sh js_fabrication.test.mjs)
add_test(NAME clients_curl COMMAND ${DUPIN_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/test_curl_scripts.sh)
add_test(NAME clients_viewer COMMAND ${DUPIN_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_viewer_test.sh)
add_test(NAME clients_viewer_fabrication COMMAND ${DUPIN_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_viewer_test.sh
  viewer_fabrication_e2e.mjs)
add_test(NAME clients_viewer_guidance COMMAND ${DUPIN_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_viewer_test.sh
  viewer_guidance_e2e.mjs)
set_tests_properties(clients_python clients_python_fabrication clients_grasshopper clients_js clients_js_fabrication clients_curl clients_viewer clients_viewer_fabrication clients_viewer_guidance PROPERTIES
  ENVIRONMENT "${_env}" TIMEOUT 300)
# both build clients/viewer/dist; the viewer copies clients/js/src, and each JS test's `npm ci`
# wipes and refills clients/js/node_modules under the other's feet: one at a time
set_tests_properties(clients_viewer clients_viewer_fabrication clients_viewer_guidance PROPERTIES RESOURCE_LOCK "viewer_dist;js_node_modules")
set_tests_properties(clients_js clients_js_fabrication PROPERTIES RESOURCE_LOCK js_node_modules)
set_property(TEST clients_viewer APPEND PROPERTY ENVIRONMENT
  "DUPIN_VIEWER_SCREENSHOT=${CMAKE_CURRENT_BINARY_DIR}/viewer-e2e.png")
