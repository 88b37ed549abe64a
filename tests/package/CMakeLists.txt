# The installed package (cmake/install.cmake). scripts/test.sh also installs it and builds
# examples/ against it; this test catches a public header that includes a non-public one.
add_test(NAME package_public_headers
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/pipeline
          "-DHEADERS=${DUPIN_PUBLIC_HEADERS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/public_headers.cmake)
