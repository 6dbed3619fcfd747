add_executable(goalkeeper main.cpp command_io.cpp sim_command.cpp bench_vision.cpp bench_camera_model.cpp bench_detection_model.cpp bench_planner.cpp bench_servo.cpp eval_prediction.cpp
               servo_command.cpp calibrate_command.cpp planner_command.cpp process_io.cpp lcm_commands.cpp)
target_include_directories(goalkeeper PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(goalkeeper PRIVATE gk::sim gk::config gk::dynamixel gk::processes CLI11::CLI11 spdlog::spdlog
                                         fmt::fmt yaml-cpp)
# The report's PCL/OpenCV pipeline for `bench vision`, where it was built (GK_HAVE_REFERENCE).
if(TARGET gk_vision_reference)
  target_link_libraries(goalkeeper PRIVATE gk_vision_reference)
endif()
gk_warnings(goalkeeper)
# One predictable place for the binary: build/<preset>/bin/goalkeeper.
set_target_properties(goalkeeper PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(GK_BUILD_TESTS)
  add_test(NAME cli_end_to_end COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.sh $<TARGET_FILE:goalkeeper>)
  set_tests_properties(cli_end_to_end PROPERTIES TIMEOUT 300)
  # `goalkeeper servo` against `goalkeeper servo emulate` on a pty.
  add_test(NAME servo_cli_end_to_end COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/servo_cli_test.sh $<TARGET_FILE:goalkeeper>)
  set_tests_properties(servo_cli_end_to_end PROPERTIES TIMEOUT 300 LABELS realtime)
  # `goalkeeper run` on the shared recording and the process commands' errors.
  add_test(NAME processes_cli_end_to_end
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/processes_cli_test.sh $<TARGET_FILE:goalkeeper>
                   ${PROJECT_SOURCE_DIR}/../shared)
  set_tests_properties(processes_cli_end_to_end PROPERTIES TIMEOUT 300 LABELS realtime)

  # `bench vision` runs and writes the JSON it promises (timings are not checked: they
  # depend on the machine). The reference's keys are there only where it was built.
  set(bench_keys detector median_ms p99_ms recall false_positives_per_frame center_rms_mm min_m max_m
                 sphere_fit centroid)
  if(TARGET gk_vision_reference)
    list(APPEND bench_keys reference speedup reference_sphere_fit)
  endif()
  add_test(NAME bench_vision_smoke
           COMMAND bash -c [[
set -eu
out=$(mktemp)
trap 'rm -f "$out"' EXIT
"$0" bench vision --frames 20 --repeats 1 --json "$out" >/dev/null
for key in "$@"; do grep -q "\"$key\":" "$out" || { echo "bench vision JSON lacks \"$key\""; exit 1; }; done
if command -v python3 >/dev/null; then python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$out"; fi
]] $<TARGET_FILE:goalkeeper> ${bench_keys})
  set_tests_properties(bench_vision_smoke PROPERTIES TIMEOUT 120)

  # `bench camera-model` on the real recording writes its table's JSON (skipped, exit 77,
  # when shared/data is absent); the figures themselves are CameraRealism's business.
  add_test(NAME bench_camera_model_smoke
           COMMAND bash -c [[
set -eu
bag="$1/data/realsense/single_depth_color_640x480.bag"
[ -f "$bag" ] || { echo "skipped: no real recording at $bag"; exit 77; }
out=$(mktemp)
trap 'rm -f "$out"' EXIT
"$0" bench camera-model --bag "$bag" --json "$out" | grep -q "checks,"
for key in real rendered checks statistic sigma_temporal_mm lag1_temporal sigma_patch_mm hole_fraction edges failed; do
  grep -q "\"$key\"" "$out" || { echo "bench camera-model JSON lacks \"$key\""; exit 1; }
done
if command -v python3 >/dev/null; then python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$out"; fi
]] $<TARGET_FILE:goalkeeper> ${PROJECT_SOURCE_DIR}/../shared)
  set_tests_properties(bench_camera_model_smoke PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)

  # `bench detection-model` scores both sensors on the same scenes and writes its JSON; bad
  # bins and sequence lengths are refused by option name.
  add_test(NAME bench_detection_model_smoke
           COMMAND bash -c [[
set -eu
out=$(mktemp)
err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT
"$0" bench detection-model --sequences 2 --frames 3 --json "$out" | grep -q "model against rendered"
for key in rendered model bins recall range_rms_mm along_bias_mm across_rms_mm nis_ratio miss_lag1 pairs; do
  grep -q "\"$key\"" "$out" || { echo "bench detection-model JSON lacks \"$key\""; exit 1; }
done
if command -v python3 >/dev/null; then python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$out"; fi
"$0" bench detection-model --model-only --frames 1 2>"$err" && { echo "--frames 1 was accepted"; exit 1; }
grep -q -- "--frames" "$err" || { echo "--frames 1: the error does not name the option"; exit 1; }
"$0" bench detection-model --model-only --range-edges 2 1 2>"$err" && { echo "descending --range-edges accepted"; exit 1; }
grep -q -- "--range-edges" "$err" || { echo "--range-edges: the error does not name the option"; exit 1; }
]] $<TARGET_FILE:goalkeeper>)
  set_tests_properties(bench_detection_model_smoke PROPERTIES TIMEOUT 120)

  # `bench planner` runs and writes the JSON the issue asks for; `eval-prediction` scores a
  # generated track and names a malformed one by file and line.
  add_test(NAME bench_planner_smoke COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/planner_cli_test.sh $<TARGET_FILE:goalkeeper>)
  set_tests_properties(bench_planner_smoke PROPERTIES TIMEOUT 300)
  add_test(NAME calibrate_cli_end_to_end COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/calibrate_cli_test.sh $<TARGET_FILE:goalkeeper>)
  set_tests_properties(calibrate_cli_end_to_end PROPERTIES TIMEOUT 300)
  # scripts/tracks' converters on tiny synthetic inputs (no recorded data, no network);
  # skipped (77) without python3.
  add_test(NAME tracks_converters COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/tracks/selftest.sh)
  set_tests_properties(tracks_converters PROPERTIES TIMEOUT 120 LABELS tracks SKIP_RETURN_CODE 77)
endif()
