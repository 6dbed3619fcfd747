# Helpers shared by every module's CMakeLists.

function(gk_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
  # GCC 12 at -O3 reports impossible std::string memcpy overlaps (GCC bug 105329).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(GK_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# gk_module(NAME <name> SOURCES ... DEPS ...): library gk_<name>, alias gk::<name>.
function(gk_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(t gk_${M_NAME})
  if(M_SOURCES)
    add_library(${t} STATIC ${M_SOURCES})
    target_include_directories(${t} PUBLIC ${PROJECT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${t} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
    gk_warnings(${t})
  else()
    add_library(${t} INTERFACE)
    target_include_directories(${t} INTERFACE ${PROJECT_SOURCE_DIR}/include)
    target_link_libraries(${t} INTERFACE ${M_DEPS})
  endif()
  add_library(gk::${M_NAME} ALIAS ${t})
endfunction()

# gk_test(NAME <name> SOURCES ... DEPS ... [REALTIME <gtest filter>]): one GoogleTest
# binary, registered with ctest. The tests REALTIME matches run on the wall clock and carry
# the CTest label `realtime` (`ctest -L realtime` runs them, `-LE realtime` leaves them out).
function(gk_test)
  if(NOT GK_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "NAME;REALTIME" "SOURCES;DEPS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE
    GK_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GK_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  gk_warnings(${T_NAME})
  # A hang is a failure, not a stuck CI run.
  if(T_REALTIME)
    gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${T_REALTIME}" PROPERTIES TIMEOUT 300)
    gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 TEST_FILTER "${T_REALTIME}"
                         PROPERTIES TIMEOUT 300 LABELS realtime)
  else()
    gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endif()
endfunction()
