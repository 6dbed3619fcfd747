#include "gk/sim/model_error.hpp"

#include "gk/common/rng.hpp"

namespace gk {
namespace {

// A stream of its own, apart from every shot's (shotRng puts the shot index above bit 8
// and a purpose below it; this one is above every shot's).
constexpr std::uint64_t kModelErrorStream = 0xfeedULL << 40;

// Datasheet speed and stall torque against supply voltage (reference.md: MX-28 55 rpm and
// 2.5 N m at 12 V, 50 rpm and 2.3 N m at 11.1 V), linear in volts.
double speedAtVoltage(double volts) { return 1.0 - (12.0 - volts) * (1.0 - 50.0 / 55.0) / 0.9; }
double torqueAtVoltage(double volts) { return 1.0 - (12.0 - volts) * (1.0 - 2.3 / 2.5) / 0.9; }

} // namespace

TruePlant drawTruePlant(const Config& config) {
  const ModelErrorConfig& m = config.sim.model_error;
  Rng rng = Rng::stream(static_cast<std::uint64_t>(config.sim.seed), kModelErrorStream);
  TruePlant plant;
  // Every draw is made whatever the settings, so that one setting never shifts another's numbers.
  for (std::size_t i = 0; i < 3; ++i) {
    const double u_speed = rng.uniform(-1.0, 1.0);
    const double u_accel = rng.uniform(-1.0, 1.0);
    plant.servos[i].speed_scale = (1.0 + m.servo_speed * u_speed) * speedAtVoltage(m.supply_voltage);
    plant.servos[i].acceleration_scale = (1.0 + m.servo_acceleration * u_accel) * torqueAtVoltage(m.supply_voltage);
    plant.servos[i].backlash = degToRad(m.backlash_deg);
  }
  std::vector<const CameraConfig*> configs{&config.camera};
  for (const CameraConfig& extra : config.extra_cameras) configs.push_back(&extra);
  for (const CameraConfig* c : configs) {
    CameraConfig truth = *c;
    for (double& x : truth.position) x += m.camera_position * rng.normal();
    truth.roll_deg += m.camera_angle_deg * rng.normal();
    truth.pitch_deg += m.camera_angle_deg * rng.normal();
    truth.yaw_deg += m.camera_angle_deg * rng.normal();
    plant.cameras.push_back(truth);
  }
  return plant;
}

} // namespace gk
