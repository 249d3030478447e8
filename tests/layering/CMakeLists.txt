# The layers are enforced by include paths (cmake/FesctlModule.cmake). Each case compiles
# one include with the include directories of a module's library: a declared dependency
# must compile, a module above it must not.
set(fesctl_layering_cases
    # module   header                                  expectation
    "poly       fesctl/model/transfer_function.hpp     fail"
    "model      fesctl/poly/polynomial.hpp             ok"
    "model      fesctl/design/design.hpp               fail"
    "design     fesctl/model/transfer_function.hpp     ok"
    "design     fesctl/control/rst.hpp                 fail"
    "ilc        fesctl/design/design.hpp               fail"
    "ident      fesctl/stim/stimulation_pattern.hpp    fail"
    "devices    fesctl/plants/virtual_cyclist.hpp      fail"
    "plants     fesctl/simulation/simulated_devices.hpp fail"
    "runtime    fesctl/report/html_report.hpp          fail"
    "runtime    fesctl/control/rst.hpp                 ok")
foreach(case IN LISTS fesctl_layering_cases)
  string(REGEX REPLACE " +" ";" fields "${case}")
  list(GET fields 0 module)
  list(GET fields 1 header)
  list(GET fields 2 expect)
  if(TARGET fesctl_${module})
    string(REPLACE "/" "." header_name "${header}")
    add_test(NAME layering.${module}.${header_name}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_include.sh ${CMAKE_CXX_COMPILER}
                     "$<TARGET_PROPERTY:fesctl_${module},INCLUDE_DIRECTORIES>" ${header} ${expect} ${PROJECT_SOURCE_DIR})
    set_tests_properties(layering.${module}.${header_name} PROPERTIES LABELS "unit;layering")
  endif()
endforeach()

# The module table of docs/architecture.md states the dependencies the build declares.
add_test(NAME layering.architecture_doc_matches_build
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/module-deps.py --check
                 ${PROJECT_SOURCE_DIR}/docs/architecture.md)
set_tests_properties(layering.architecture_doc_matches_build PROPERTIES LABELS "unit;layering")
