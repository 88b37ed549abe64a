# One static library per stage folder, so a change (or a half-finished file) in one stage
# rebuilds and relinks only what depends on it. Sources are globbed per folder.
function(dupin_stage name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT srcs)  # a stage not written yet: headers only
    add_library(dupin_${name} INTERFACE)
    target_include_directories(dupin_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(dupin_${name} INTERFACE ${ARG_DEPS})
    return()
  endif()
  add_library(dupin_${name} STATIC ${srcs})
  target_include_directories(dupin_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(dupin_${name} PUBLIC ${ARG_DEPS})
  target_link_libraries(dupin_${name} PRIVATE $<BUILD_INTERFACE:dupin_warnings>)
endfunction()

dupin_stage(core DEPS Eigen3::Eigen)
dupin_stage(io DEPS dupin_core OpenMeshCore draco::draco nlohmann_json::nlohmann_json)
dupin_stage(measure DEPS dupin_core CGAL::CGAL nlohmann_json::nlohmann_json)
dupin_stage(generate DEPS dupin_core)
dupin_stage(tpi DEPS dupin_core)
dupin_stage(curvature DEPS dupin_core)
dupin_stage(field DEPS dupin_curvature)
dupin_stage(param DEPS dupin_field)
dupin_stage(extract DEPS dupin_param CGAL::CGAL)
dupin_stage(reshape DEPS dupin_extract dupin_measure)
# CHOLMOD (SuiteSparse, no CMake or pkg-config file on Debian 12): supernodal Cholesky for the
# guided-projection normal equations.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
dupin_stage(planarize DEPS dupin_core dupin_measure CGAL::CGAL ${CHOLMOD_LIBRARY})
target_include_directories(dupin_planarize PRIVATE ${CHOLMOD_INCLUDE_DIR})

add_library(dupin_pipeline STATIC pipeline.cpp)
target_include_directories(dupin_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dupin_pipeline PUBLIC dupin_io dupin_measure dupin_tpi dupin_curvature
  dupin_field dupin_param dupin_extract dupin_reshape dupin_planarize dupin_generate
  nlohmann_json::nlohmann_json Threads::Threads)
target_link_libraries(dupin_pipeline PRIVATE $<BUILD_INTERFACE:dupin_warnings>)
