# The processes' shells over LCM: subscribe, call the libraries, publish.
gk_module(NAME processes SOURCES planner_node.cpp
          DEPS gk::config gk::planner gk::messages PkgConfig::LCM PRIVATE_DEPS spdlog::spdlog)
gk_test(NAME processes_test SOURCES test/planner_node_test.cpp DEPS gk::processes)
