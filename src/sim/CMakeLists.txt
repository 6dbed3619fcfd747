gk_module(NAME sim SOURCES world.cpp camera_model.cpp shots.cpp sim_servo_bus.cpp match.cpp scoreboard.cpp
          rgbd_camera.cpp timing.cpp model_error.cpp depth_stats.cpp detection_stats.cpp
          DEPS gk::common gk::vision gk::arm gk::planner gk::config gk::dynamixel PRIVATE_DEPS box2d::box2d fmt::fmt)
gk_test(NAME sim_test SOURCES test/world_test.cpp test/camera_model_test.cpp test/shots_test.cpp
        test/match_test.cpp test/calibration_sim_test.cpp test/timing_test.cpp test/model_error_test.cpp
        test/scoreboard_test.cpp DEPS gk::sim REALTIME "Match.RealTime*")
# The renderer's per-pixel loops select between values they compute whatever the selection
# (so that they vectorise), take square roots and divide: with neither errno nor the
# floating-point exception flags to keep, GCC and Clang vectorise them. The values are the
# same (IEEE operations, no contraction); nothing in the project reads errno or the flags.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(rgbd_camera.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
endif()
# The rendered D435, apart from sim_test so that it builds on its own.
gk_test(NAME rgbd_test SOURCES test/rgbd_camera_test.cpp test/rgbd_pipeline_test.cpp test/depth_stats_test.cpp
        test/rgbd_golden_test.cpp test/rgbd_colour_test.cpp
        test/camera_realism_test.cpp test/detection_model_fit_test.cpp DEPS gk::sim)

# Milliseconds per rendered frame (median of 200); not a test: timings do not belong in CI.
add_executable(render_bench bench/render_bench.cpp)
target_link_libraries(render_bench PRIVATE gk::sim)
gk_warnings(render_bench)
