# Deployment tests, no Docker engine needed: Dockerfile checks against the built binary's
# shared libraries, and the two-replica nginx scale-out run of docker/nginx.conf.
if(NOT TARGET dupin-server)
  return()
endif()
find_program(DUPIN_BASH NAMES bash REQUIRED)
add_test(NAME deploy_dockerfile COMMAND ${DUPIN_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/test_dockerfile.sh)
add_test(NAME deploy_scale_out COMMAND ${DUPIN_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/scale_out_test.sh)
set_tests_properties(deploy_dockerfile deploy_scale_out PROPERTIES
  ENVIRONMENT "DUPIN_SERVER_BIN=$<TARGET_FILE:dupin-server>" TIMEOUT 300)
