gk_module(NAME planner SOURCES tracker.cpp line_fit.cpp zone.cpp seed_planner.cpp planner.cpp ball_model.cpp
          ball_filter.cpp kalman_tracker.cpp intercept.cpp kalman_planner.cpp
          DEPS gk::common gk::vision gk::arm)
gk_test(NAME planner_test SOURCES test/tracker_test.cpp test/line_fit_test.cpp test/zone_test.cpp
        test/seed_planner_test.cpp test/ball_filter_test.cpp
        test/kalman_tracker_test.cpp test/intercept_test.cpp DEPS gk::planner)
