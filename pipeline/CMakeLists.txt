# One static library per stage folder, so a change (or a half-finished file) in one stage
# rebuilds and relinks only what depends on it. Sources are globbed per folder.
# Each is installed and exported as dupin::<name> (cmake/install.cmake); headers keep their
# "<stage>/<file>.h" include paths under include/dupin in the installed tree.
function(dupin_stage name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  set(includes $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/dupin>)
  if(NOT srcs)  # a stage not written yet: headers only
    add_library(dupin_${name} INTERFACE)
    target_include_directories(dupin_${name} INTERFACE ${includes})
    target_link_libraries(dupin_${name} INTERFACE ${ARG_DEPS})
    target_compile_features(dupin_${name} INTERFACE cxx_std_20)
  else()
    add_library(dupin_${name} STATIC ${srcs})
    target_include_directories(dupin_${name} PUBLIC ${includes})
    target_link_libraries(dupin_${name} PUBLIC ${ARG_DEPS})
    target_link_libraries(dupin_${name} PRIVATE $<BUILD_INTERFACE:dupin_warnings>)
    target_compile_features(dupin_${name} PUBLIC cxx_std_20)  # the headers are C++20
  endif()
  set_target_properties(dupin_${name} PROPERTIES EXPORT_NAME ${name})
  add_library(dupin::${name} ALIAS dupin_${name})
  set_property(GLOBAL APPEND PROPERTY DUPIN_LIBRARY_TARGETS dupin_${name})
endfunction()

# CHOLMOD (cmake/FindCHOLMOD.cmake) behind core/sparse_cholesky.h, the factorisation the solver
# stages share (today planarization's two solvers).
dupin_stage(core DEPS Eigen3::Eigen CHOLMOD::CHOLMOD Threads::Threads)
dupin_stage(io DEPS dupin_core OpenMeshCore draco::draco nlohmann_json::nlohmann_json)
dupin_stage(measure DEPS dupin_core CGAL::CGAL)
dupin_stage(generate DEPS dupin_core)
dupin_stage(tpi DEPS dupin_core)
dupin_stage(features DEPS dupin_core)
dupin_stage(curvature DEPS dupin_core)
dupin_stage(field DEPS dupin_curvature)
dupin_stage(param DEPS dupin_field)
dupin_stage(guidance DEPS dupin_core)
dupin_stage(extract DEPS dupin_param dupin_features CGAL::CGAL)
dupin_stage(reshape DEPS dupin_extract dupin_measure)
dupin_stage(planarize DEPS dupin_core dupin_measure CGAL::CGAL)
# Optional, after measure: panel schedule, nodes and beams, panel types, cut sheets.
dupin_stage(fabricate DEPS dupin_core dupin_measure)

add_library(dupin_pipeline STATIC pipeline.cpp)
target_include_directories(dupin_pipeline PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/dupin>)
set_target_properties(dupin_pipeline PROPERTIES EXPORT_NAME pipeline)
add_library(dupin::pipeline ALIAS dupin_pipeline)
set_property(GLOBAL APPEND PROPERTY DUPIN_LIBRARY_TARGETS dupin_pipeline)
target_link_libraries(dupin_pipeline PUBLIC dupin_io dupin_measure dupin_tpi dupin_features dupin_curvature
  dupin_field dupin_guidance dupin_param dupin_extract dupin_reshape dupin_planarize dupin_fabricate dupin_generate
  Threads::Threads)
target_link_libraries(dupin_pipeline PRIVATE $<BUILD_INTERFACE:dupin_warnings>)
