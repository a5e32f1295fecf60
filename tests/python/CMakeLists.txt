# Each pytest file is its own ctest test, so ctest -j runs them in parallel.
file(GLOB BRACHIATE_PYTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test_file ${BRACHIATE_PYTESTS})
  get_filename_component(name ${test_file} NAME_WE)
  set(runner)
  if(name MATCHES "^test_view")
    # Rendering needs X; Debian's VTK has no headless window.
    find_program(XVFB_RUN xvfb-run REQUIRED)
    set(runner ${XVFB_RUN} -a -s "-screen 0 1280x1024x24")
  endif()
  add_test(NAME python.${name}
           COMMAND ${runner} ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.${name} PROPERTIES
    LABELS "python"
    TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;BRACHIATE_SOURCE_DIR=${PROJECT_SOURCE_DIR};BRACHIATE_BINARY_DIR=${PROJECT_BINARY_DIR}")
endforeach()
# Installing compiles: pip install . builds the extension anew (about a minute and a half on two
# cores), the install test builds the C++ example.
if(TEST python.test_pip_install)
  set_tests_properties(python.test_pip_install PROPERTIES TIMEOUT 1800 LABELS "python;install")
endif()
if(TEST python.test_install)
  set_tests_properties(python.test_install PROPERTIES TIMEOUT 900 LABELS "python;install")
endif()
# The batch tests start Dask workers, two at a time (a local cluster; a scheduler and two workers):
# like the fuzzer, they take both cores, so ctest -j2 runs nothing beside them.
if(TEST python.test_batch)
  set_tests_properties(python.test_batch PROPERTIES TIMEOUT 300 LABELS "python;batch" PROCESSORS 2)
endif()
