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
