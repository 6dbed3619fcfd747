# The processes' shells over LCM: subscribe, call the libraries, publish.
gk_module(NAME processes SOURCES planner_node.cpp arm_node.cpp vision_node.cpp sim_server.cpp lcm_log.cpp replay.cpp peer_watch.cpp lcm_guard.cpp
          DEPS gk::config gk::planner gk::arm gk::vision gk::sim gk::dynamixel gk::messages PkgConfig::LCM PRIVATE_DEPS spdlog::spdlog fmt::fmt)
# The arm node is tested on the simulator's servo model.
gk_test(NAME processes_test SOURCES test/planner_node_test.cpp test/arm_node_test.cpp test/replay_test.cpp test/vision_node_test.cpp test/peer_watch_test.cpp test/recording_pace_test.cpp test/lcm_guard_test.cpp
        DEPS gk::processes gk::sim)

if(GK_BUILD_TESTS)
  add_executable(lcm_inject test/lcm_inject.cpp)
  target_link_libraries(lcm_inject PRIVATE gk::messages PkgConfig::LCM)
  gk_warnings(lcm_inject)
  # Sim, vision, planner and arm as processes on loopback multicast, against the single
  # process run; the planner killed and restarted; bad messages injected. Real time, so it
  # runs alone. Under the sanitizers rendering is too slow for real time: detections, fewer shots.
  if(CMAKE_BUILD_TYPE STREQUAL "Debug")
    set(gk_mp_args 6 detections)
  else()
    set(gk_mp_args 20 rgbd)
  endif()
  add_test(NAME processes_end_to_end
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/processes_test.sh $<TARGET_FILE:goalkeeper>
                   $<TARGET_FILE:lcm_inject> ${gk_mp_args})
  set_tests_properties(processes_end_to_end PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE SKIP_RETURN_CODE 77 LABELS realtime)
  # The arm process killed (SIGKILL, SIGSEGV) or sent the hostile LCM datagram while it holds
  # the ready pose on emulated servos: every servo's torque must go off (issue 18 item 1).
  add_test(NAME arm_last_word
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/arm_last_word_test.sh $<TARGET_FILE:goalkeeper>
                   $<TARGET_FILE:lcm_inject>)
  set_tests_properties(arm_last_word PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS realtime)
endif()
