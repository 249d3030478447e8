# The fesctl Python package for the interpreter found in the root CMakeLists.txt (Debian's
# /usr/bin/python3): the extension module fesctl._fesctl (bindings/, one file per library
# area) and the pure-Python files of fesctl/, laid out together in <build>/python/fesctl so
# that PYTHONPATH=<build>/python imports the package straight from the build.
set(FESCTL_PYTHON_PACKAGE_DIR "${PROJECT_BINARY_DIR}/python/fesctl")

file(GLOB binding_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bindings/*.cpp")
pybind11_add_module(fesctl_python MODULE NO_EXTRAS ${binding_sources})
set_target_properties(fesctl_python PROPERTIES OUTPUT_NAME _fesctl LIBRARY_OUTPUT_DIRECTORY
                                               "${FESCTL_PYTHON_PACKAGE_DIR}")
target_link_libraries(fesctl_python PRIVATE fesctl_model fesctl_ident fesctl_design fesctl_control fesctl_ilc
                      fesctl_plants fesctl_sessions fesctl_version nlohmann_json::nlohmann_json Eigen3::Eigen)
fesctl_warnings(fesctl_python)

file(GLOB package_files CONFIGURE_DEPENDS RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}/fesctl"
     "${CMAKE_CURRENT_SOURCE_DIR}/fesctl/*.py")
foreach(f IN LISTS package_files)
  configure_file("fesctl/${f}" "${FESCTL_PYTHON_PACKAGE_DIR}/${f}" COPYONLY)
endforeach()

# `cmake --install build --component python --prefix ~/.local` puts the package where this
# interpreter looks for a user's packages (~/.local/lib/python3.X/site-packages).
set(FESCTL_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Install folder of the fesctl Python package, relative to the prefix")
install(TARGETS fesctl_python LIBRARY DESTINATION "${FESCTL_PYTHON_INSTALL_DIR}/fesctl" COMPONENT python)
foreach(f IN LISTS package_files)
  install(FILES "fesctl/${f}" DESTINATION "${FESCTL_PYTHON_INSTALL_DIR}/fesctl" COMPONENT python)
endforeach()

# python/tests with pytest, each file one CTest case; they compare with the command line's JSON.
if(FESCTL_BUILD_TESTS)
  set(FESCTL_DRYER_CSV "/work/shared/data/daisy-dryer/dryer.csv"
      CACHE FILEPATH "The DaISy hair-dryer record (t_s,u,y) the Python identification test reads")
  set(python_test_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "FESCTL_CLI=$<TARGET_FILE:fesctl>"
      "FESCTL_DRYER_CSV=${FESCTL_DRYER_CSV}" "MPLBACKEND=Agg" "FESCTL_TEST_OUT=${PROJECT_BINARY_DIR}/python-tests")
  file(GLOB python_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py")
  foreach(test_file IN LISTS python_tests)
    get_filename_component(test_name "${test_file}" NAME_WE)
    add_test(NAME python.${test_name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider "${test_file}"
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python.${test_name} PROPERTIES LABELS "integration:python" ENVIRONMENT
                                                        "${python_test_env}")
  endforeach()
  # The example script, headless (matplotlib's Agg backend), as a researcher runs it.
  add_test(NAME python.example_m1_lqg
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/m1_lqg.py
                   --out ${PROJECT_BINARY_DIR}/python-tests/m1_lqg.png
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.example_m1_lqg PROPERTIES LABELS "integration:python" ENVIRONMENT
                                                        "${python_test_env}")
endif()
