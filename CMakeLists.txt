cmake_minimum_required(VERSION 3.20)
project(dupin VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(DUPIN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DUPIN_BUILD_SERVER "Build dupin-server" ON)
option(DUPIN_SANITIZE "Build with AddressSanitizer + UBSan" OFF)
# libFuzzer targets: clang only; see fuzz/CMakeLists.txt, CMakePresets.json "asan",
# scripts/sanitize.sh. One sanitized build serves both the tests and the fuzzers: everything is
# compiled with -fsanitize=fuzzer-no-link (coverage hooks; without libFuzzer linked, the ASan
# runtime's no-op defaults answer them), only the fuzz/ executables link the libFuzzer main.
option(DUPIN_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang; implies DUPIN_SANITIZE)" OFF)
if(DUPIN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DUPIN_FUZZ=ON needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ "
                        "or the \"asan\" preset")
  endif()
  set(DUPIN_SANITIZE ON CACHE BOOL "Build with AddressSanitizer + UBSan" FORCE)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(DUPIN_SANITIZE)
  # -fno-sanitize-recover: a UBSan finding aborts the test (or fuzz input) that caused it.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Third-party code UBSan flags that dupin cannot change (each entry says why).
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_compile_options(-fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/tests/reliability/ubsan_ignorelist.txt)
  else()
    add_compile_options(-fno-sanitize=vptr)  # GCC has no ignore list: the CGAL reason in that file
  endif()
endif()
option(DUPIN_BUILD_BENCH "Build dupin-bench" ON)
option(DUPIN_WERROR "Treat compiler warnings as errors (CI turns it on)" OFF)

# The one set of warning flags; every dupin target links it PRIVATE, so consumers of the
# installed libraries never inherit it (BUILD_INTERFACE keeps it out of the export set).
add_library(dupin_warnings INTERFACE)
target_compile_options(dupin_warnings INTERFACE -Wall -Wextra -Wshadow)
if(DUPIN_WERROR)
  target_compile_options(dupin_warnings INTERFACE -Werror)
endif()

list(PREPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)  # FindCHOLMOD.cmake
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# CGAL's own FindOpenMesh.cmake shadows OpenMesh's config and fails: ask for CONFIG explicitly.
find_package(OpenMesh CONFIG REQUIRED)
find_package(CGAL REQUIRED)
find_package(draco REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(CHOLMOD REQUIRED)

add_subdirectory(pipeline)
include(cmake/install.cmake)  # the pipeline libraries as a CMake package: find_package(dupin)
add_subdirectory(api)
add_subdirectory(cli)
if(DUPIN_BUILD_SERVER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/server/CMakeLists.txt)
  add_subdirectory(server)
endif()
if(DUPIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DUPIN_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(DUPIN_FUZZ)
  add_subdirectory(fuzz)
endif()
