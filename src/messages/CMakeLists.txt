# The LCM message types (lcm/*.lcm), generated with Debian's lcm-gen at build time, and
# their checked conversions to and from the core structs. The transport (liblcm) is for
# the processes; encoding and decoding need only the generated headers.
find_program(LCM_GEN lcm-gen REQUIRED)
file(GLOB GK_LCM_TYPES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lcm/*.lcm)
set(GK_LCM_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(GK_LCM_HEADERS)
foreach(type ${GK_LCM_TYPES})
  get_filename_component(name ${type} NAME_WE)
  list(APPEND GK_LCM_HEADERS ${GK_LCM_OUT}/gklcm/${name}.hpp)
endforeach()
add_custom_command(
  OUTPUT ${GK_LCM_HEADERS}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${GK_LCM_OUT} ${GK_LCM_TYPES}
  DEPENDS ${GK_LCM_TYPES}
  COMMENT "lcm-gen: C++ message types"
  VERBATIM)
add_custom_target(gk_lcm_types DEPENDS ${GK_LCM_HEADERS})

find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET GLOBAL lcm)

gk_module(NAME messages SOURCES convert.cpp DEPS gk::common gk::vision gk::planner gk::arm)
add_dependencies(gk_messages gk_lcm_types)
# Generated code is not ours to warn about: a system include directory.
target_include_directories(gk_messages SYSTEM PUBLIC ${GK_LCM_OUT})
target_include_directories(gk_messages SYSTEM PUBLIC ${LCM_INCLUDE_DIRS})

gk_test(NAME messages_test SOURCES test/convert_test.cpp DEPS gk::messages)

# The decoders' fuzz target: messages_fuzz_replay runs it on mutated messages in every
# build; the `fuzz` preset (GK_FUZZ) builds it with libFuzzer for a coverage-guided run.
if(GK_BUILD_TESTS)
  add_executable(messages_fuzz_replay fuzz/decode_fuzz.cpp fuzz/fuzz_replay.cpp)
  target_link_libraries(messages_fuzz_replay PRIVATE gk::messages)
  gk_warnings(messages_fuzz_replay)
  add_test(NAME messages_fuzz_replay COMMAND messages_fuzz_replay --random 20000)
endif()
if(GK_FUZZ)
  target_compile_options(gk_messages PRIVATE -fsanitize=fuzzer-no-link)
  add_executable(messages_decode_fuzz fuzz/decode_fuzz.cpp)
  target_link_libraries(messages_decode_fuzz PRIVATE gk::messages)
  target_compile_options(messages_decode_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(messages_decode_fuzz PRIVATE -fsanitize=fuzzer)
  gk_warnings(messages_decode_fuzz)
  if(GK_BUILD_TESTS)
    add_test(NAME messages_decode_fuzz_smoke COMMAND messages_decode_fuzz -seed=1 -runs=300000 -max_total_time=15 -max_len=4096)
    set_tests_properties(messages_decode_fuzz_smoke PROPERTIES TIMEOUT 600)
  endif()
endif()

# lcm-spy decodes our types once their Java classes are on its classpath: the jar is built
# when a JDK and Debian's lcm.jar (liblcm-java) are installed (scripts/lcm-spy.sh runs it).
find_package(Java COMPONENTS Runtime Development QUIET)
find_file(GK_LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)
if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND GK_LCM_JAR)
  set(GK_JAVA_OUT ${CMAKE_CURRENT_BINARY_DIR}/java)
  set(GK_TYPES_JAR ${CMAKE_BINARY_DIR}/java/goalkeeper-lcm.jar)
  set(GK_JAVA_SOURCES)
  foreach(type ${GK_LCM_TYPES})
    get_filename_component(name ${type} NAME_WE)
    list(APPEND GK_JAVA_SOURCES ${GK_JAVA_OUT}/src/gklcm/${name}.java)
  endforeach()
  add_custom_command(
    OUTPUT ${GK_TYPES_JAR}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${GK_JAVA_OUT}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${GK_JAVA_OUT}/src ${GK_JAVA_OUT}/classes ${CMAKE_BINARY_DIR}/java
    COMMAND ${LCM_GEN} --java --jpath ${GK_JAVA_OUT}/src ${GK_LCM_TYPES}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${GK_LCM_JAR} -d ${GK_JAVA_OUT}/classes ${GK_JAVA_SOURCES}
    COMMAND ${Java_JAR_EXECUTABLE} cf ${GK_TYPES_JAR} -C ${GK_JAVA_OUT}/classes .
    DEPENDS ${GK_LCM_TYPES}
    COMMENT "lcm-gen --java and javac: the message types' jar for lcm-spy"
    VERBATIM)
  add_custom_target(gk_lcm_jar ALL DEPENDS ${GK_TYPES_JAR})
  if(GK_BUILD_TESTS)
    add_executable(lcm_sample_log test/sample_log.cpp)
    target_link_libraries(lcm_sample_log PRIVATE gk::messages PkgConfig::LCM)
    gk_warnings(lcm_sample_log)
    # Messages the C++ side encodes decode with the jar's classes (fingerprints included).
    add_test(NAME lcm_java_types
             COMMAND bash -c [[
set -eu
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$1" "$tmp/sample.log"
"$2" -nowarn -cp "$4:$5" -d "$tmp" "$6"
out=$("$3" -cp "$4:$5:$tmp" DecodeLog "$tmp/sample.log")
echo "$out"
grep -q "^decoded 6 messages, 6 found by lcm-spy" <<<"$out"
grep -q "^lcm-spy sees GK_ARM_STATUS as gklcm.arm_status_t$" <<<"$out"
grep -q "^GK_FRAMES 64x48$" <<<"$out"
grep -q "^GK_WORLD balls 3$" <<<"$out"
]] _ $<TARGET_FILE:lcm_sample_log> ${Java_JAVAC_EXECUTABLE} ${Java_JAVA_EXECUTABLE} ${GK_LCM_JAR} ${GK_TYPES_JAR}
                     ${CMAKE_CURRENT_SOURCE_DIR}/test/DecodeLog.java)
  endif()
else()
  message(STATUS "goalkeeper: no JDK or no /usr/share/java/lcm.jar (liblcm-java): the lcm-spy jar is not built")
endif()
