# Reliability tests against the real dupin-server binary: bad-input corpus, faults,
# a bounded load run.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND OR NOT TARGET dupin-server)
  return()
endif()
set(here ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME reliability_bad_inputs COMMAND ${Python3_EXECUTABLE} ${here}/bad_inputs_test.py $<TARGET_FILE:dupin-server>)
add_test(NAME reliability_faults COMMAND ${Python3_EXECUTABLE} ${here}/faults_test.py $<TARGET_FILE:dupin-server>)
# Small hostile requests (crash, runaway work, wrong values, paths, methods, connections, memory).
add_test(NAME reliability_limits COMMAND ${Python3_EXECUTABLE} ${here}/limits_test.py $<TARGET_FILE:dupin-server>)
# DUPIN_LOAD_SECONDS (or DUPIN_CI_LOAD_SECONDS) sets the measured time; 15 s when neither is set.
add_test(NAME reliability_load COMMAND ${Python3_EXECUTABLE} ${here}/load_test.py $<TARGET_FILE:dupin-server> --default-seconds 15)
set_tests_properties(reliability_bad_inputs reliability_faults reliability_limits PROPERTIES TIMEOUT 600)
set_tests_properties(reliability_load PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# Fuzzing (scripts/fuzz.sh) and the ASan + UBSan run of this ctest (scripts/sanitize.sh) use their
# own clang build (build-asan): scripts/test.sh (CI) runs them after this ctest; see README
# "Reliability".
