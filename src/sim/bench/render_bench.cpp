// Milliseconds per rendered D435 frame (640x480 colour + 640x480 depth by default), the
// median over 200 frames after a warm-up, on the report's scene: three balls rolling on the
// felt and the arm in front of the goal. A 60 fps simulation needs well under 16.7 ms.
// Prints wall-clock and thread CPU time: on a shared machine the CPU time, and its best
// frame, are the figures that other processes inflate least.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string_view>
#include <vector>

#include "gk/sim/rgbd_camera.hpp"

namespace {

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> x) {
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2), x.end());
  return x[x.size() / 2];
}

} // namespace

int main(int argc, char** argv) {
  using namespace gk;
  CameraConfig camera;
  // `render_bench 848`: the D435's preferred 848x480 depth mode (f ~ 424 px, reference.md).
  if (argc > 1 && std::string_view(argv[1]) == "848") camera.depth = Intrinsics{848, 480, 424.0, 424.0, 424.0, 240.0};
  const SimConfig sim;
  D435Renderer renderer(camera, sim);
  std::vector<BallState> balls(3);
  balls[0].color = BallColor::Green;
  balls[0].p = Vec2(0.8, 0.2);
  balls[1].color = BallColor::Blue;
  balls[1].p = Vec2(1.6, -0.3);
  balls[2].color = BallColor::Orange;
  balls[2].p = Vec2(2.4, 0.05);
  // Rolling towards the goal, so that the exposure's motion samples are paid for as in a match.
  balls[0].v = Vec2(-2.0, 0.3);
  balls[1].v = Vec2(-3.0, 0.5);
  balls[2].v = Vec2(-4.0, 0.0);
  Scene scene;
  scene.balls = &balls;
  scene.ball_radius = sim.ball.radius;
  // Upper arm, forearm, paddle and base, roughly where the ready pose puts them (metres).
  scene.arm = {{{0.06, 0.0}, 0.0, {0.07, 0.02}, 0.07, 0.02},
               {{0.18, 0.05}, 0.6, {0.07, 0.02}, 0.07, 0.02},
               {{0.26, 0.1}, 0.0, {0.005, 0.06}, 0.05, 0.0},
               {{0.0, 0.0}, 0.0, {0.025, 0.018}, 0.07, 0.0}};
  Rng rng(1);
  RgbdFrame frame;
  for (int i = 0; i < 10; ++i) renderer.render(scene, 0.0, i, rng, frame);
  std::vector<double> wall_ms, cpu_ms;
  for (int i = 0; i < 200; ++i) {
    balls[0].p.x() += 0.002;  // move a ball so that no frame is quite the same
    const double c0 = threadCpuMs();
    const auto t0 = std::chrono::steady_clock::now();
    renderer.render(scene, i / camera.rate, i, rng, frame);
    const auto t1 = std::chrono::steady_clock::now();
    cpu_ms.push_back(threadCpuMs() - c0);
    wall_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::printf("render_bench: colour %dx%d + depth %dx%d, ms per frame over 200: wall median %.2f, CPU median %.2f, "
              "CPU best %.2f\n",
              camera.color.width, camera.color.height, camera.depth.width, camera.depth.height, median(wall_ms),
              median(cpu_ms), *std::min_element(cpu_ms.begin(), cpu_ms.end()));
  return 0;
}
