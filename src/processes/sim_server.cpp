#include "gk/processes/sim_server.hpp"

#include <chrono>
#include <map>
#include <optional>
#include <thread>
#include <tuple>
#include <variant>

#include <lcm/lcm-cpp.hpp>
#include <spdlog/spdlog.h>

#include "gk/arm/controller.hpp"
#include "gk/drivers/dynamixel/control_table.hpp"
#include "gk/drivers/dynamixel/emulator.hpp"
#include "gk/drivers/dynamixel/pty_emulator.hpp"
#include "gk/messages/convert.hpp"
#include "gk/processes/peer_watch.hpp"
#include "gk/sim/camera_model.hpp"
#include "gk/sim/capture_worker.hpp"
#include "gk/sim/rgbd_camera.hpp"
#include "gk/sim/shots.hpp"
#include "gk/sim/sim_servo_bus.hpp"
#include "gk/sim/timing.hpp"
#include "gk/sim/world.hpp"

namespace gk {
namespace {

double epochNow() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

/// One camera for one shot: the rendered D435 (frames out) or the detection-level model.
struct Camera {
  const CameraConfig* config = nullptr;
  double period = 0.0;       ///< Seconds between exposures.
  double t_next = 0.0;       ///< Seconds (shot clock), next mid-exposure.
  std::int64_t frame_number = 0;
  Rng rng{0};
  std::unique_ptr<D435Renderer> renderer;
  /// Renders on a thread of its own, so that the world's 1 ms steps keep time.
  std::unique_ptr<CaptureWorker<RgbdFrame>> worker;
  std::unique_ptr<DetectionCamera> model;
  std::optional<FramePipeline> pipeline; ///< Latency, stalls, lost frames, timestamp errors (sim.timing).
  /// The pipeline's verdict on each frame its render thread is working on, by frame number.
  std::map<std::int64_t, FrameDelivery> pending;
};

} // namespace

SimServer::SimServer(const Config& config, lcm::LCM& lcm, lcm::LCM* frames)
    : config_(config), lcm_(lcm), frames_(frames), runner_(config),
      arm_watch_(msg::kArmStatusChannel, "arm status messages", "is `goalkeeper arm` still running? The world keeps running.",
                 config.lcm.peer_timeout) {
  if (config_.sim.sensor == SensorKind::Rgbd && !frames_)
    throw std::invalid_argument("sim --lcm: rendered frames (sim.sensor rgbd) need an LCM for lcm.frames_url");
  SimServoBus ideal(config_.arm);
  ArmController controller(config_.arm, ideal);
  const JointAngles q_ready = *controller.readyAngles();  // MatchRunner checked it exists
  bus_ = std::make_unique<dxl::EmulatedBus>(kServoBaud);
  const JointConfig* joints[3] = {&config_.arm.shoulder, &config_.arm.elbow, &config_.arm.wrist};
  for (int i = 0; i < 3; ++i) {
    const JointConfig& j = *joints[i];
    dxl::EmulatedServo& s =
        bus_->add(dxl::modelKindFor(j.model, dxl::Protocol::V1), static_cast<std::uint8_t>(j.id), j);
    // Set to the line's speed already, as a bench set-up with `servo set-baud` leaves them.
    const std::optional<int> reg = dxl::baudRegisterFor(s.model(), kServoBaud);
    if (!reg)
      throw std::invalid_argument("sim --lcm: the " + std::string(s.model().name) + " cannot run at " +
                                  std::to_string(kServoBaud) + " bps");
    s.setValue("baud_rate", *reg);
    s.reset(q_ready[i]);
    const auto k = static_cast<std::size_t>(i);
    s.setPlantError(runner_.plant().servos[k]);
  }
  // The servos move on the world's clock, not the wall clock: a world that falls behind
  // (a busy machine) must not give the arm extra time. The pty still times the packets.
  pty_ = std::make_unique<dxl::PtyEmulator>(*bus_, true);
  arm_sub_ = subscribeLcm<SimServer, &SimServer::onArmStatus>(lcm_, msg::kArmStatusChannel, this);
}

SimServer::~SimServer() {
  if (pty_) pty_->stop();
}

const std::string& SimServer::servoPort() const { return pty_->path(); }

void SimServer::onArmStatus(const void* data, std::size_t size, const std::string& channel) {
  const msg::Decoded<msg::TimedArmStatus> s = msg::decodeArmStatus(data, size);
  if (refused(s, channel, stats_.rejected)) return;
  ++stats_.arm_status;
  arm_watch_.heard(epochNow());
}

void SimServer::spin() {
  if (!spinLcm(lcm_, 0.0)) spdlog::error("lcm: the provider failed; the world keeps running");
  arm_watch_.check(epochNow());
}

bool SimServer::waitForArm(double timeout, const std::atomic<bool>& stop) {
  const double start = epochNow();
  while (stats_.arm_status == 0) {
    if (stop || (timeout > 0.0 && epochNow() - start > timeout)) return false;
    spinLcm(lcm_, 0.05);
  }
  return true;
}

ShotResult SimServer::runShot(int index, double lead, const std::atomic<bool>& stop) {
  const Config& c = config_;
  const Shot shot = makeShot(c.sim, c.camera, c.vision, c.sim.seed, index, lyingKeepClear(c.arm, c.sim.ball));
  const std::vector<BallFate> unguarded = runUnguarded(c, shot);
  ShotResult result;
  result.index = index;

  // The servos' clock at the shot clock's zero (set below, with the wall clock's).
  double t0_servos = 0.0;
  const auto servoAngles = [this, &t0_servos](double t) {
    return pty_->withBus([&](dxl::EmulatedBus& b) {
      b.advanceTo(t0_servos + t);
      JointAngles q;
      for (int i = 0; i < 3; ++i) q[i] = b.servos()[static_cast<std::size_t>(i)].motion().position();
      return q;
    });
  };
  World world(c.sim, c.arm, true);
  prepareWorld(world, shot);

  std::vector<const CameraConfig*> configs{&c.camera};
  for (const CameraConfig& extra : c.extra_cameras) configs.push_back(&extra);
  std::vector<Camera> cameras;
  for (std::size_t k = 0; k < configs.size(); ++k) {
    Camera cam;
    cam.config = configs[k];
    cam.rng = shotRng(c.sim.seed, index, ShotStream::FirstCamera, k);
    cam.period = 1.0 / cam.config->rate;
    cam.t_next = -lead + cam.rng.uniform(0.0, cam.period);
    cam.pipeline.emplace(c.sim.timing, cam.config->latency, shotRng(c.sim.seed, index, ShotStream::FirstPipeline, k));
    // Seen from where the camera truly is (sim.model_error); reported in its configured pose.
    const CameraConfig& truth = runner_.plant().cameras[k];
    if (c.sim.sensor == SensorKind::Rgbd) cam.renderer = std::make_unique<D435Renderer>(truth, c.sim);
    else cam.model = std::make_unique<DetectionCamera>(*cam.config, c.vision, c.sim, cam.rng, &truth);
    cameras.push_back(std::move(cam));
  }
  // What is on its way out, by delivery time (shot clock), camera and frame number.
  using Payload = std::variant<RgbdFrame, DetectionFrame>;
  std::map<std::tuple<double, std::size_t, std::int64_t>, Payload> in_flight;

  const double dt = c.sim.physics_dt;
  // The shot clock's zero on the wall clock (epoch seconds, what the messages carry) and
  // on the steady clock (what the loop sleeps on).
  const double t0_epoch = epochNow() + lead;
  const auto t0_steady = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                              std::chrono::duration<double>(lead));
  t0_servos = pty_->now() + lead;
  world.placeArm(servoAngles(-lead));
  for (Camera& cam : cameras) {
    if (!cam.renderer) continue;
    cam.worker = std::make_unique<CaptureWorker<RgbdFrame>>(
        [&cam](const Scene& scene, double t, std::int64_t n) {
          RgbdFrame frame;
          cam.renderer->render(scene, t, n, cam.rng, frame);
          frame.camera = cam.config->name;
          return frame;
        },
        t0_steady);
  }
  std::size_t released = 0;
  long step = 0;
  double t = -lead;
  while (t < c.sim.shots.max_duration && !stop) {
    ++step;
    const double t_next = -lead + static_cast<double>(step) * dt;
    const auto deadline = t0_steady + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                          std::chrono::duration<double>(t_next));
    std::this_thread::sleep_until(deadline);
    const double lag = std::chrono::duration<double>(std::chrono::steady_clock::now() - deadline).count();
    ++stats_.steps;
    if (lag > dt) ++stats_.late_steps;
    stats_.max_lag = std::max(stats_.max_lag, lag);
    // The servos move to where they are at the end of the step; the world follows them.
    world.moveArm(servoAngles(t_next));
    world.step(dt);
    t = t_next;
    spin();
    // Rendered frames leave when the pipeline delivers them (sim.timing), or when their
    // thread is done with them, whichever is later.
    for (std::size_t k = 0; k < cameras.size(); ++k) {
      if (!cameras[k].worker) continue;
      for (CaptureWorker<RgbdFrame>::Done& d : cameras[k].worker->collect()) {
        const std::int64_t n = d.frame.frame_number;
        const auto it = cameras[k].pending.find(n);
        if (it == cameras[k].pending.end()) continue;  // never submitted: cannot happen, and must not crash
        const FrameDelivery delivery = it->second;
        cameras[k].pending.erase(it);
        d.frame.t_exposure += delivery.timestamp_error;
        in_flight.emplace(std::tuple{std::max(delivery.t_deliver, d.t_done), k, n}, std::move(d.frame));
      }
    }
    while (released < shot.balls.size() && shot.balls[released].t_release <= t + 1e-12) {
      const BallRelease& b = shot.balls[released];
      throwBall(world, b);
      ++released;
    }
    while (!in_flight.empty() && std::get<0>(in_flight.begin()->first) <= t + 1e-9) {
      const Payload& p = in_flight.begin()->second;
      if (std::holds_alternative<RgbdFrame>(p)) {
        const std::vector<std::uint8_t> bytes = msg::encodeFrame(std::get<RgbdFrame>(p), msg::utimeNow());
        frames_->publish(msg::kFramesChannel, bytes.data(), static_cast<unsigned>(bytes.size()));
      } else {
        const std::vector<std::uint8_t> bytes = msg::encodeDetections(std::get<DetectionFrame>(p), msg::utimeNow());
        lcm_.publish(msg::kDetectionsChannel, bytes.data(), static_cast<unsigned>(bytes.size()));
      }
      ++stats_.frames;
      ++result.stats.frames;
      in_flight.erase(in_flight.begin());
    }
    for (std::size_t k = 0; k < cameras.size(); ++k) {
      Camera& cam = cameras[k];
      if (t + 1e-9 < cam.t_next) continue;
      cam.t_next += cam.period;
      const std::int64_t n = cam.frame_number++;
      const FrameDelivery delivery = cam.pipeline->next(t);
      if (delivery.lost) {
        ++stats_.frames_lost;
        ++result.stats.frames_lost;
        continue;
      }
      if (cam.worker) {
        if (!cam.worker->submit(world.balls(), world.sceneBoxes(), c.sim.ball.radius, t0_epoch + t, n))
          ++stats_.frames_dropped;
        else
          cam.pending.emplace(n, delivery);
        continue;
      }
      const Scene scene{&world.balls(), world.sceneBoxes(), c.sim.ball.radius};
      const auto key = std::tuple{delivery.t_deliver, k, n};
      {
        DetectionFrame frame = cam.model->capture(scene, t0_epoch + t, n);
        frame.t_exposure += delivery.timestamp_error;
        result.stats.detections += static_cast<int>(frame.balls.size());
        in_flight.emplace(key, std::move(frame));
      }
    }
    if (t >= 0.0 && released == shot.balls.size() && world.allSettled()) break;
  }
  result.stats.duration = std::max(0.0, t);
  result.balls = scoreShot(c, shot, unguarded, world);
  result.lying = lyingOutcomes(shot, world);
  return result;
}

} // namespace gk
