add_subdirectory(core)
if(BRACHIATE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
