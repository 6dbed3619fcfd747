# Debian's PCL finds VTK for its optional 2d/features parts, then links all of VTK and Qt
# into every user of pcl_segmentation (and fails to generate on VTK::mpi without MPI).
# Nothing here draws, so VTK is not looked for in vision (nor in vision/reference).
set(CMAKE_DISABLE_FIND_PACKAGE_VTK TRUE)

# The detector is hand-written: gk_vision links neither OpenCV nor PCL. The tests use them
# as references (differential tests), the benchmark uses neither.
gk_module(NAME vision
          SOURCES detection.cpp camera.cpp pixel_map.cpp morphology.cpp sphere_fit.cpp object_stage.cpp
                  pixel_stage.cpp detector.cpp calibration.cpp
          DEPS gk::common)

# Median time per frame of the fast and plain detector on synthetic 640x480 frames.
add_executable(detector_bench bench/detector_bench.cpp)
target_link_libraries(detector_bench PRIVATE gk::vision)
target_include_directories(detector_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gk_warnings(detector_bench)

if(GK_BUILD_TESTS)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc)
  gk_test(NAME vision_test
          SOURCES test/camera_test.cpp test/pixel_test.cpp test/morphology_test.cpp test/sphere_fit_test.cpp
                  test/detector_test.cpp test/calibration_test.cpp
          DEPS gk::vision opencv_core opencv_imgproc)
  target_include_directories(vision_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

  find_package(PCL 1.13 QUIET COMPONENTS common sample_consensus segmentation)
  if(PCL_FOUND)
    gk_test(NAME vision_pcl_test SOURCES test/pcl_sphere_test.cpp DEPS gk::vision ${PCL_LIBRARIES})
    target_include_directories(vision_pcl_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_include_directories(vision_pcl_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(vision_pcl_test PRIVATE ${PCL_DEFINITIONS})
  endif()
endif()

# Recorded frames: ROS bag 2.0 files, whose chunks the RealSense SDK compresses with lz4
# (Debian liblz4-dev). GLOBAL so that targets linking gk_vision elsewhere resolve it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET GLOBAL liblz4)
target_sources(gk_vision PRIVATE rosbag_source.cpp)
target_link_libraries(gk_vision PRIVATE PkgConfig::LZ4 fmt::fmt)
gk_test(NAME rosbag_test SOURCES test/rosbag_test.cpp DEPS gk::vision)

# The report's pipeline on PCL and OpenCV, for `goalkeeper bench vision` only.
add_subdirectory(reference)
