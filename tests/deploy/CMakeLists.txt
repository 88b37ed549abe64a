# Deployment tests, no Docker engine needed: Dockerfile checks against the built binary's
# shared libraries, the image's viewer (the viewer stage replayed, the binary run in the runtime
# layout), the compose/k8s manifests and docs against the API schema and the sizing rules, and
# the two-replica nginx scale-out run of docker/nginx.conf.
if(NOT TARGET dupin-server)
  return()
endif()
find_program(DUPIN_BASH NAMES bash REQUIRED)
find_program(DUPIN_PYTHON3 NAMES python3 REQUIRED)
add_test(NAME deploy_dockerfile COMMAND ${DUPIN_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/test_dockerfile.sh)
add_test(NAME deploy_image_viewer COMMAND ${DUPIN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_image_viewer.py)
add_test(NAME deploy_manifests COMMAND ${DUPIN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_manifests.py)
add_test(NAME deploy_scale_out COMMAND ${DUPIN_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/scale_out_test.sh)
set_tests_properties(deploy_dockerfile deploy_image_viewer deploy_manifests deploy_scale_out PROPERTIES
  ENVIRONMENT "DUPIN_SERVER_BIN=$<TARGET_FILE:dupin-server>;PYTHONDONTWRITEBYTECODE=1" TIMEOUT 300)
