# The seeded mutation fuzzer (tests/fuzz/fuzz.py), a few thousand cases in about a minute on two
# cores; `make fuzz` runs 100,000. Inputs of failing cases are kept in fuzz-findings/ of the build.
add_test(NAME fuzz.quick
         COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz.py --cases 3000 --seed 19 --workers 2
                 --timeout 5 --keep ${PROJECT_BINARY_DIR}/fuzz-findings
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(fuzz.quick PROPERTIES LABELS "fuzz;python" TIMEOUT 600 PROCESSORS 2
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;BRACHIATE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
