# The processes' shells over LCM: subscribe, call the libraries, publish.
gk_module(NAME processes SOURCES planner_node.cpp arm_node.cpp
          DEPS gk::config gk::planner gk::arm gk::messages PkgConfig::LCM PRIVATE_DEPS spdlog::spdlog)
# The arm node is tested on the simulator's servo model.
gk_test(NAME processes_test SOURCES test/planner_node_test.cpp test/arm_node_test.cpp DEPS gk::processes gk::sim)
