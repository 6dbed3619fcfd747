# Hardware drivers. gk::dynamixel: Dynamixel Protocol 1.0 / 2.0, the servo models'
# control tables, the emulated servos, the Linux serial port and the arm's ServoBus.
find_package(Threads REQUIRED)

gk_module(NAME dynamixel
          SOURCES dynamixel/protocol.cpp dynamixel/protocol1.cpp dynamixel/protocol2.cpp
                  dynamixel/control_table.cpp dynamixel/client.cpp dynamixel/emulator.cpp
                  dynamixel/memory_transport.cpp dynamixel/servo_bus.cpp dynamixel/emulated_arm_bus.cpp
                  dynamixel/serial_port.cpp dynamixel/pty_emulator.cpp dynamixel/last_word.cpp
          DEPS gk::arm Threads::Threads)

gk_test(NAME dynamixel_test
        SOURCES dynamixel/test/protocol_test.cpp dynamixel/test/control_table_test.cpp
                dynamixel/test/emulator_test.cpp dynamixel/test/servo_bus_test.cpp
                dynamixel/test/pty_test.cpp dynamixel/test/last_word_test.cpp
        DEPS gk::dynamixel REALTIME "PtyEmulator.*")

# The parser's fuzz target. dynamixel_fuzz_replay runs it on random inputs in every
# build (a short run in CI, no clang needed); the `fuzz` preset builds it with
# libFuzzer for coverage-guided runs:
#   cmake --preset fuzz && cmake --build --preset fuzz && ctest --preset fuzz
#   build/fuzz/src/drivers/dynamixel_parser_fuzz -dict=src/drivers/dynamixel/fuzz/dynamixel.dict
option(GK_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(GK_BUILD_TESTS)
  add_executable(dynamixel_fuzz_replay dynamixel/fuzz/parser_fuzz.cpp dynamixel/fuzz/fuzz_replay.cpp)
  target_link_libraries(dynamixel_fuzz_replay PRIVATE gk::dynamixel)
  gk_warnings(dynamixel_fuzz_replay)
  add_test(NAME dynamixel_fuzz_replay COMMAND dynamixel_fuzz_replay --random 20000)
  set_tests_properties(dynamixel_fuzz_replay PROPERTIES TIMEOUT 300)
endif()
if(GK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GK_FUZZ needs clang (libFuzzer); configure with the `fuzz` preset")
  endif()
  # Coverage instrumentation for the code under test, libFuzzer's main for the target.
  target_compile_options(gk_dynamixel PRIVATE -fsanitize=fuzzer-no-link)
  add_executable(dynamixel_parser_fuzz dynamixel/fuzz/parser_fuzz.cpp)
  target_link_libraries(dynamixel_parser_fuzz PRIVATE gk::dynamixel)
  target_compile_options(dynamixel_parser_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(dynamixel_parser_fuzz PRIVATE -fsanitize=fuzzer)
  gk_warnings(dynamixel_parser_fuzz)
  if(GK_BUILD_TESTS)
    # A short coverage-guided run: no corpus directory, so nothing is written to the tree.
    # Bounded in time as well as runs (~30 s of fuzzing at most) so CI's cost stays fixed.
    add_test(NAME dynamixel_parser_fuzz_smoke
             COMMAND dynamixel_parser_fuzz -seed=1 -runs=300000 -max_total_time=30 -max_len=600
                     -dict=${CMAKE_CURRENT_SOURCE_DIR}/dynamixel/fuzz/dynamixel.dict)
    set_tests_properties(dynamixel_parser_fuzz_smoke PROPERTIES TIMEOUT 600)
  endif()
endif()
