# The Python module `heliotrope` (docs/python.md), built when Debian's python3-dev, pybind11-dev
# and python3-numpy are there: into python/ under the build folder, installed by
# `cmake --install <build> --component python`.
# Debian's python3, whose numpy and pytest are the packages' (not one earlier on PATH).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "heliotrope: no pybind11 or Python 3 development files: the Python module is not built")
  return()
endif()

# A shared module links the static libraries: they must be position independent. Their
# functions are not to be interposed by another library's, so the compiler may inline them
# in the module as it does in the CLI (as python3 itself is built). The campaign measured the
# same with and without it (docs/performance.md, "From Python").
set_target_properties(heliotrope heliotrope_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(heliotrope PRIVATE -fno-semantic-interposition)
target_compile_options(heliotrope_io PRIVATE -fno-semantic-interposition)
pybind11_add_module(heliotrope_python module.cc)
set_target_properties(heliotrope_python PROPERTIES OUTPUT_NAME heliotrope
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_include_directories(heliotrope_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(heliotrope_python PRIVATE heliotrope_io fmt::fmt heliotrope_warnings)
# GCC 12's link-time optimisation of the module inlines std::string's copies into
# fault::Labels and campaign::Summarize and then warns of a bound it cannot prove
# (-Wstringop-overflow on a size it derived as >= 2^63): a known false positive of that GCC.
target_link_options(heliotrope_python PRIVATE -Wno-stringop-overflow)
install(TARGETS heliotrope_python LIBRARY DESTINATION ${Python3_SITEARCH} COMPONENT python
        EXCLUDE_FROM_ALL)

if(HELIOTROPE_BUILD_TESTS AND HELIOTROPE_BUILD_CLI)
  add_test(NAME python_module
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test)
  set_tests_properties(python_module PROPERTIES
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;HELIOTROPE_CLI=$<TARGET_FILE:heliotrope_cli>")
  # The benchmark script, small, so that it keeps working (its figures: docs/performance.md).
  add_test(NAME python_bench_runs
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench.py
                   --cli $<TARGET_FILE:heliotrope_cli> --rows 1000 --cases 20 --repeats 1)
  set_tests_properties(python_bench_runs PROPERTIES
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endif()
