# Installs the pipeline libraries as a CMake package, so that another project can
#   find_package(dupin CONFIG REQUIRED)
#   target_link_libraries(app PRIVATE dupin::pipeline)
# (examples/ is such a project). The static libraries are exported as dupin::<stage>; the
# headers a consumer needs go to include/dupin/ with their in-tree relative paths, so both
# #include <dupin/pipeline.h> and the headers' own "core/mesh.h" includes resolve.
include(CMakePackageConfigHelpers)
include(GNUInstallDirs)

# What run_pipeline, its options and result, the mesh types, the generators, mesh I/O and the
# adapters need, and nothing else (tests/package/public_headers.cmake checks it is closed).
set(DUPIN_PUBLIC_HEADERS
  pipeline.h
  core/cancel.h core/errors.h core/mesh.h core/option_range.h core/sheets.h
  curvature/curvature.h curvature/metric.h features/features.h
  extract/extract.h
  fabricate/fabricate.h
  field/field.h
  generate/generators.h
  guidance/guidance.h
  io/arrays.h io/mesh_io.h io/openmesh.h io/sheets.h io/validate.h
  measure/congruence.h measure/measure.h
  param/param.h
  planarize/planarize.h
  reshape/reshape.h
  tpi/tpi.h)
foreach(h ${DUPIN_PUBLIC_HEADERS})
  get_filename_component(dir ${h} DIRECTORY)
  install(FILES ${PROJECT_SOURCE_DIR}/pipeline/${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dupin/${dir})
endforeach()

get_property(dupin_library_targets GLOBAL PROPERTY DUPIN_LIBRARY_TARGETS)
install(TARGETS ${dupin_library_targets} EXPORT dupinTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/dupin)
install(EXPORT dupinTargets NAMESPACE dupin:: DESTINATION ${config_dir})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/dupinConfig.cmake.in
  ${PROJECT_BINARY_DIR}/dupinConfig.cmake INSTALL_DESTINATION ${config_dir})
# 0.x: a minor version may break the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dupinConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dupinConfig.cmake ${PROJECT_BINARY_DIR}/dupinConfigVersion.cmake
  ${CMAKE_CURRENT_LIST_DIR}/FindCHOLMOD.cmake DESTINATION ${config_dir})
