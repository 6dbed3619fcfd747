gk_module(NAME common SOURCES geometry.cpp rng.cpp json.cpp DEPS Eigen3::Eigen PRIVATE_DEPS nlohmann_json::nlohmann_json)
gk_test(NAME common_test SOURCES test/rng_test.cpp test/geometry_test.cpp test/json_test.cpp DEPS gk::common)
