# Reliability tests (issue 10) against the real dupin-server binary: bad-input corpus, faults,
# a bounded load run; plus opt-in CI parts (fuzzing, the ASan ctest run) that report "skipped"
# unless their environment variable is set (see ci_opt_in.sh).
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND OR NOT TARGET dupin-server)
  return()
endif()
set(here ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME reliability_bad_inputs COMMAND ${Python3_EXECUTABLE} ${here}/bad_inputs_test.py $<TARGET_FILE:dupin-server>)
add_test(NAME reliability_faults COMMAND ${Python3_EXECUTABLE} ${here}/faults_test.py $<TARGET_FILE:dupin-server>)
# DUPIN_LOAD_SECONDS (or DUPIN_CI_LOAD_SECONDS) sets the measured time; 15 s when neither is set.
add_test(NAME reliability_load COMMAND ${Python3_EXECUTABLE} ${here}/load_test.py $<TARGET_FILE:dupin-server> --default-seconds 15)
set_tests_properties(reliability_bad_inputs reliability_faults PROPERTIES TIMEOUT 600)
set_tests_properties(reliability_load PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# Opt-in: DUPIN_CI_FUZZ_SECONDS=N runs scripts/fuzz.sh (N s per target) in <build>-fuzz;
# DUPIN_CI_ASAN=1 runs scripts/sanitize.sh in <build>-asan. Exit 77 = skipped.
add_test(NAME reliability_fuzz COMMAND bash ${here}/ci_opt_in.sh fuzz ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}-fuzz)
add_test(NAME reliability_asan COMMAND bash ${here}/ci_opt_in.sh asan ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}-asan)
set_tests_properties(reliability_fuzz reliability_asan PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 3600 RUN_SERIAL TRUE)
