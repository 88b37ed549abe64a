# libFuzzer targets. Configured by DUPIN_FUZZ=ON with clang (CMakePresets.json "asan",
# scripts/sanitize.sh, scripts/fuzz.sh): the top-level CMakeLists.txt then compiles everything with
# -fsanitize=fuzzer-no-link,address,undefined, so the libraries are coverage-instrumented; only
# these executables link the libFuzzer main (-fsanitize=fuzzer). The tests in the same build dir
# link normally and so run under ASan + UBSan.
set(fuzz_targets fuzz_mesh_readers fuzz_draco fuzz_json_stream fuzz_json_request fuzz_hops fuzz_hops_data fuzz_pipeline)
foreach(t ${fuzz_targets})
  add_executable(${t} ${t}.cpp)
  # The reader targets need only stage 0 (quick to build); the others the API and all stages.
  if(t STREQUAL "fuzz_mesh_readers" OR t STREQUAL "fuzz_draco" OR t STREQUAL "fuzz_json_stream")
    target_link_libraries(${t} PRIVATE dupin_io)
  elseif(t STREQUAL "fuzz_pipeline")
    target_link_libraries(${t} PRIVATE dupin_pipeline)
  else()
    target_link_libraries(${t} PRIVATE dupin_api)
  endif()
  target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${t} PRIVATE dupin_warnings)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzz_all DEPENDS ${fuzz_targets})
