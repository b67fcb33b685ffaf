# The installed package as a consumer sees it (the test embed_example; cmake -P):
# installs the build into a scratch prefix, configures and builds examples/embed against it
# with the build's compiler, flags, build type and LTO setting (so a sanitizer build's
# consumer is instrumented too), runs it, and checks that its four figures equal those of
# the installed `heliotrope simulate --json`, and that `heliotrope --version` gives VERSION.
#
#   cmake -DBUILD_DIR=build/release -DEXAMPLE_DIR=examples/embed -DWORK_DIR=/tmp/w
#         -DVERSION=x.y.z [-DGENERATOR=... -DCXX=... -DCXX_FLAGS=... -DBUILD_TYPE=... -DIPO=ON]
#         -P tools/check_embed.cmake
cmake_minimum_required(VERSION 3.25)
foreach(var BUILD_DIR EXAMPLE_DIR WORK_DIR VERSION)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_embed.cmake: -D${var}=... is needed")
  endif()
endforeach()

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out
                  ERROR_VARIABLE out)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${what} failed (${status}):\n${out}")
  endif()
endfunction()

set(prefix ${WORK_DIR}/prefix)
set(build ${WORK_DIR}/build)
file(REMOVE_RECURSE ${WORK_DIR})

run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(file include/heliotrope/version.h include/heliotrope/sim/simulation.h
             lib/cmake/heliotrope/heliotropeConfig.cmake
             lib/cmake/heliotrope/heliotropeConfigVersion.cmake bin/heliotrope)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "the install has no ${file}")
  endif()
endforeach()
if(EXISTS ${prefix}/include/heliotrope/testing OR EXISTS ${prefix}/include/apps)
  message(FATAL_ERROR "the install has test or CLI headers under ${prefix}/include")
endif()

set(configure ${CMAKE_COMMAND} -S ${EXAMPLE_DIR} -B ${build} -DCMAKE_PREFIX_PATH=${prefix})
foreach(pair "GENERATOR;-G" "CXX;-DCMAKE_CXX_COMPILER=" "CXX_FLAGS;-DCMAKE_CXX_FLAGS="
             "BUILD_TYPE;-DCMAKE_BUILD_TYPE=" "IPO;-DCMAKE_INTERPROCEDURAL_OPTIMIZATION=")
  list(GET pair 0 var)
  list(GET pair 1 option)
  if(NOT "${${var}}" STREQUAL "")
    list(APPEND configure "${option}${${var}}")
  endif()
endforeach()
run("configuring examples/embed" ${configure})
run("building examples/embed" ${CMAKE_COMMAND} --build ${build})

execute_process(COMMAND ${build}/embed RESULT_VARIABLE status OUTPUT_VARIABLE embed
                ERROR_VARIABLE embed_err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "embed exited with ${status}:\n${embed}${embed_err}")
endif()
execute_process(COMMAND ${prefix}/bin/heliotrope simulate --json RESULT_VARIABLE status
                OUTPUT_VARIABLE cli ERROR_VARIABLE cli_err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "heliotrope simulate --json exited with ${status}:\n${cli}${cli_err}")
endif()
message(STATUS "embed:    ${embed}")
message(STATUS "simulate: ${cli}")

# Each figure read as JSON from both (a number as its text: both print the shortest
# round-trip form, so equal doubles give equal text).
foreach(key success acquisition_time_s fuel_kg pulses)
  string(JSON a ERROR_VARIABLE error GET "${embed}" ${key})
  if(error)
    message(FATAL_ERROR "embed's output has no ${key}: ${error}")
  endif()
  string(JSON b ERROR_VARIABLE error GET "${cli}" ${key})
  if(error)
    message(FATAL_ERROR "simulate --json has no ${key}: ${error}")
  endif()
  if(NOT a STREQUAL b)
    message(FATAL_ERROR "${key}: embed gives ${a}, heliotrope simulate --json ${b}")
  endif()
endforeach()
string(JSON members LENGTH "${embed}")
if(NOT members EQUAL 4)
  message(FATAL_ERROR "embed prints ${members} figures, not 4")
endif()

execute_process(COMMAND ${prefix}/bin/heliotrope --version OUTPUT_VARIABLE version
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT version STREQUAL "heliotrope ${VERSION}")
  message(FATAL_ERROR "heliotrope --version says '${version}', the project is ${VERSION}")
endif()
message(STATUS "the installed package gives simulate's figures; ${version}")
