# The seeded mutation fuzzer (tests/fuzz/fuzz.py), a few thousand cases in about a minute on two
# cores; `make fuzz` runs 100,000. Inputs of failing cases are kept in fuzz-findings/ of the build.
# Tolerated for now: the solvers' known hangs and NaN on bad settings and exact two-reach gaps
# (being fixed with issue 19's items 3 and 4); they are still counted, kept and printed. Drop the
# --tolerate list once those fixes land.
add_test(NAME fuzz.quick
         COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz.py --cases 3000 --seed 19 --workers 2
                 --timeout 5 --keep ${PROJECT_BINARY_DIR}/fuzz-findings
                 --tolerate animate:hang,animate:nonfinite,animate:invalid,animate:memory,scene:nonfinite
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(fuzz.quick PROPERTIES LABELS "fuzz;python" TIMEOUT 600 PROCESSORS 2
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;BRACHIATE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
