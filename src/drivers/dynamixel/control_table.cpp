#include "gk/drivers/dynamixel/control_table.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gk::dxl {
namespace {

constexpr Access R = Access::R;
constexpr Access RW = Access::RW;

// Columns: name, address, size, access, eeprom, signed, initial, min, max, unit.
// Initial values and ranges are the e-manual's; firmware versions and the live values
// of read-only items (voltage 12.0 V, 32 deg C, centred) are what the emulator starts
// with, not datasheet figures.

// AX-12A (e-manual docs/en/dxl/ax/ax-12a). Baud 0 (2 Mbps) is beyond its 1 Mbps.
constexpr ControlItem kAx12a[] = {
    {"model_number", 0, 2, R, true, false, 12, 0, 65535, ""},
    {"firmware_version", 2, 1, R, true, false, 24, 0, 255, ""},
    {"id", 3, 1, RW, true, false, 1, 0, 253, ""},
    {"baud_rate", 4, 1, RW, true, false, 1, 1, 254, "2 Mbps / (value + 1)"},
    {"return_delay_time", 5, 1, RW, true, false, 250, 0, 254, "2 us"},
    {"cw_angle_limit", 6, 2, RW, true, false, 0, 0, 1023, "0.293 deg"},
    {"ccw_angle_limit", 8, 2, RW, true, false, 1023, 0, 1023, "0.293 deg"},
    {"temperature_limit", 11, 1, RW, true, false, 70, 0, 150, "deg C"},
    {"min_voltage_limit", 12, 1, RW, true, false, 60, 50, 250, "0.1 V"},
    {"max_voltage_limit", 13, 1, RW, true, false, 140, 50, 250, "0.1 V"},
    {"max_torque", 14, 2, RW, true, false, 1023, 0, 1023, "0.1 %"},
    {"status_return_level", 16, 1, RW, true, false, 2, 0, 2, "0 ping only, 1 + read, 2 all"},
    {"alarm_led", 17, 1, RW, true, false, 36, 0, 127, "error bits"},
    {"shutdown", 18, 1, RW, true, false, 36, 0, 127, "error bits"},
    {"torque_enable", 24, 1, RW, false, false, 0, 0, 1, ""},
    {"led", 25, 1, RW, false, false, 0, 0, 1, ""},
    {"cw_compliance_margin", 26, 1, RW, false, false, 1, 0, 255, "0.293 deg"},
    {"ccw_compliance_margin", 27, 1, RW, false, false, 1, 0, 255, "0.293 deg"},
    {"cw_compliance_slope", 28, 1, RW, false, false, 32, 1, 254, "0.293 deg"},
    {"ccw_compliance_slope", 29, 1, RW, false, false, 32, 1, 254, "0.293 deg"},
    {"goal_position", 30, 2, RW, false, false, 512, 0, 1023, "0.293 deg"},
    {"moving_speed", 32, 2, RW, false, false, 0, 0, 2047, "0.111 rpm, 0 = no limit"},
    {"torque_limit", 34, 2, RW, false, false, 1023, 0, 1023, "0.1 %"},
    {"present_position", 36, 2, R, false, false, 512, 0, 1023, "0.293 deg"},
    {"present_speed", 38, 2, R, false, false, 0, 0, 2047, "0.111 rpm, bit 10 = clockwise"},
    {"present_load", 40, 2, R, false, false, 0, 0, 2047, "0.1 %, bit 10 = clockwise"},
    {"present_voltage", 42, 1, R, false, false, 120, 0, 255, "0.1 V"},
    {"present_temperature", 43, 1, R, false, false, 32, 0, 255, "deg C"},
    {"registered", 44, 1, R, false, false, 0, 0, 1, ""},
    {"moving", 46, 1, R, false, false, 0, 0, 1, ""},
    {"lock", 47, 1, RW, false, false, 0, 0, 1, ""},
    {"punch", 48, 2, RW, false, false, 32, 32, 1023, "0.1 %"},
};

// MX-28 with Protocol 1.0 firmware (e-manual docs/en/dxl/mx/mx-28). Joint mode only:
// multi-turn goals (-28672 .. 28672) are outside what the arm uses.
constexpr ControlItem kMx28[] = {
    {"model_number", 0, 2, R, true, false, 29, 0, 65535, ""},
    {"firmware_version", 2, 1, R, true, false, 36, 0, 255, ""},
    {"id", 3, 1, RW, true, false, 1, 0, 253, ""},
    {"baud_rate", 4, 1, RW, true, false, 34, 0, 252, "2 Mbps / (value + 1); 250-252: 2.25/2.5/3 Mbps"},
    {"return_delay_time", 5, 1, RW, true, false, 250, 0, 254, "2 us"},
    {"cw_angle_limit", 6, 2, RW, true, false, 0, 0, 4095, "0.088 deg"},
    {"ccw_angle_limit", 8, 2, RW, true, false, 4095, 0, 4095, "0.088 deg"},
    {"temperature_limit", 11, 1, RW, true, false, 80, 0, 150, "deg C"},
    {"min_voltage_limit", 12, 1, RW, true, false, 60, 50, 250, "0.1 V"},
    {"max_voltage_limit", 13, 1, RW, true, false, 160, 50, 250, "0.1 V"},
    {"max_torque", 14, 2, RW, true, false, 1023, 0, 1023, "0.1 %"},
    {"status_return_level", 16, 1, RW, true, false, 2, 0, 2, "0 ping only, 1 + read, 2 all"},
    {"alarm_led", 17, 1, RW, true, false, 36, 0, 127, "error bits"},
    {"shutdown", 18, 1, RW, true, false, 36, 0, 127, "error bits"},
    {"multi_turn_offset", 20, 2, RW, true, true, 0, -24576, 24576, "0.088 deg"},
    {"resolution_divider", 22, 1, RW, true, false, 1, 1, 4, ""},
    {"torque_enable", 24, 1, RW, false, false, 0, 0, 1, ""},
    {"led", 25, 1, RW, false, false, 0, 0, 1, ""},
    {"d_gain", 26, 1, RW, false, false, 0, 0, 254, "Kd = value * 4 / 1000"},
    {"i_gain", 27, 1, RW, false, false, 0, 0, 254, "Ki = value * 1000 / 2048"},
    {"p_gain", 28, 1, RW, false, false, 32, 0, 254, "Kp = value / 8"},
    {"goal_position", 30, 2, RW, false, false, 2048, 0, 4095, "0.088 deg"},
    {"moving_speed", 32, 2, RW, false, false, 0, 0, 2047, "0.114 rpm, 0 = no limit"},
    {"torque_limit", 34, 2, RW, false, false, 1023, 0, 1023, "0.1 %"},
    {"present_position", 36, 2, R, false, false, 2048, 0, 4095, "0.088 deg"},
    {"present_speed", 38, 2, R, false, false, 0, 0, 2047, "0.114 rpm, bit 10 = clockwise"},
    {"present_load", 40, 2, R, false, false, 0, 0, 2047, "0.1 %, bit 10 = clockwise"},
    {"present_voltage", 42, 1, R, false, false, 120, 0, 255, "0.1 V"},
    {"present_temperature", 43, 1, R, false, false, 32, 0, 255, "deg C"},
    {"registered", 44, 1, R, false, false, 0, 0, 1, ""},
    {"moving", 46, 1, R, false, false, 0, 0, 1, ""},
    {"lock", 47, 1, RW, false, false, 0, 0, 1, ""},
    {"punch", 48, 2, RW, false, false, 0, 0, 1023, "0.1 %"},
    {"realtime_tick", 50, 2, R, false, false, 0, 0, 32767, "1 ms"},
    {"goal_acceleration", 73, 1, RW, false, false, 0, 0, 254, "8.583 deg/s^2, 0 = no limit"},
};

// MX-28 with Protocol 2.0 firmware (e-manual docs/en/dxl/mx/mx-28-2). The indirect
// address and data items (168 ..) are left out.
constexpr ControlItem kMx28V2[] = {
    {"model_number", 0, 2, R, true, false, 30, 0, 65535, ""},
    {"model_information", 2, 4, R, true, false, 0, 0, 0x7FFFFFFF, ""},
    {"firmware_version", 6, 1, R, true, false, 45, 0, 255, ""},
    {"id", 7, 1, RW, true, false, 1, 0, 252, ""},
    {"baud_rate", 8, 1, RW, true, false, 1, 0, 7, "0: 9600, 1: 57600, 2: 115200, 3: 1M, 4: 2M, 5: 3M, 6: 4M, 7: 4.5M"},
    {"return_delay_time", 9, 1, RW, true, false, 250, 0, 254, "2 us"},
    {"drive_mode", 10, 1, RW, true, false, 0, 0, 5, "bit 0 reverse, bit 2 time-based profile"},
    {"operating_mode", 11, 1, RW, true, false, 3, 1, 16, "1 velocity, 3 position, 4 extended, 16 PWM"},
    {"secondary_id", 12, 1, RW, true, false, 255, 0, 255, "255 = off"},
    {"protocol_type", 13, 1, RW, true, false, 2, 1, 2, ""},
    {"homing_offset", 20, 4, RW, true, true, 0, -1044479, 1044479, "0.088 deg"},
    {"moving_threshold", 24, 4, RW, true, false, 10, 0, 1023, "0.229 rpm"},
    {"temperature_limit", 31, 1, RW, true, false, 80, 0, 100, "deg C"},
    {"max_voltage_limit", 32, 2, RW, true, false, 160, 95, 160, "0.1 V"},
    {"min_voltage_limit", 34, 2, RW, true, false, 95, 95, 160, "0.1 V"},
    {"pwm_limit", 36, 2, RW, true, false, 885, 0, 885, "0.113 %"},
    {"acceleration_limit", 40, 4, RW, true, false, 32767, 0, 32767, "214.577 rev/min^2"},
    {"velocity_limit", 44, 4, RW, true, false, 380, 0, 1023, "0.229 rpm"},
    {"max_position_limit", 48, 4, RW, true, false, 4095, 0, 4095, "0.088 deg"},
    {"min_position_limit", 52, 4, RW, true, false, 0, 0, 4095, "0.088 deg"},
    {"shutdown", 63, 1, RW, true, false, 52, 0, 255, "hardware error bits"},
    {"torque_enable", 64, 1, RW, false, false, 0, 0, 1, ""},
    {"led", 65, 1, RW, false, false, 0, 0, 1, ""},
    {"status_return_level", 68, 1, RW, false, false, 2, 0, 2, "0 ping only, 1 + read, 2 all"},
    {"registered_instruction", 69, 1, R, false, false, 0, 0, 1, ""},
    {"hardware_error_status", 70, 1, R, false, false, 0, 0, 255, "hardware error bits"},
    {"velocity_i_gain", 76, 2, RW, false, false, 1920, 0, 16383, "KvI = value / 65536"},
    {"velocity_p_gain", 78, 2, RW, false, false, 100, 0, 16383, "KvP = value / 128"},
    {"position_d_gain", 80, 2, RW, false, false, 0, 0, 16383, "KpD = value / 16"},
    {"position_i_gain", 82, 2, RW, false, false, 0, 0, 16383, "KpI = value / 65536"},
    {"position_p_gain", 84, 2, RW, false, false, 850, 0, 16383, "KpP = value / 128"},
    {"feedforward_2nd_gain", 88, 2, RW, false, false, 0, 0, 16383, "value / 4"},
    {"feedforward_1st_gain", 90, 2, RW, false, false, 0, 0, 16383, "value / 4"},
    // Signed: the servo sets -1 when it trips (a client may write 0..127 only).
    {"bus_watchdog", 98, 1, RW, false, true, 0, 0, 127, "20 ms"},
    {"goal_pwm", 100, 2, RW, false, true, 885, -885, 885, "0.113 %"},
    {"goal_velocity", 104, 4, RW, false, true, 0, -1023, 1023, "0.229 rpm"},
    {"profile_acceleration", 108, 4, RW, false, false, 0, 0, 32767, "214.577 rev/min^2, 0 = no limit"},
    {"profile_velocity", 112, 4, RW, false, false, 0, 0, 32767, "0.229 rpm, 0 = no limit"},
    {"goal_position", 116, 4, RW, false, true, 2048, 0, 4095, "0.088 deg"},
    {"realtime_tick", 120, 2, R, false, false, 0, 0, 32767, "1 ms"},
    {"moving", 122, 1, R, false, false, 0, 0, 1, ""},
    {"moving_status", 123, 1, R, false, false, 0, 0, 255, ""},
    {"present_pwm", 124, 2, R, false, true, 0, -885, 885, "0.113 %"},
    {"present_load", 126, 2, R, false, true, 0, -1000, 1000, "0.1 %"},
    {"present_velocity", 128, 4, R, false, true, 0, -1023, 1023, "0.229 rpm"},
    {"present_position", 132, 4, R, false, true, 2048, -2147483647, 2147483647, "0.088 deg"},
    {"velocity_trajectory", 136, 4, R, false, true, 0, -1023, 1023, "0.229 rpm"},
    {"position_trajectory", 140, 4, R, false, true, 2048, -2147483647, 2147483647, "0.088 deg"},
    {"present_input_voltage", 144, 2, R, false, false, 120, 0, 255, "0.1 V"},
    {"present_temperature", 146, 1, R, false, false, 32, 0, 255, "deg C"},
};

// No-load speed at 12 V is 59 rpm (AX) and 55 rpm (MX); moving speed units are
// 0.111 and 0.114 rpm (1.0), velocity units 0.229 rpm (2.0).
constexpr ModelInfo kModels[] = {
    {ModelKind::AX12A, "AX-12A", "ax12", 12, Protocol::V1, ServoModelId::AX12A, 0.111, false, 1'000'000, 50, kAx12a},
    {ModelKind::MX28, "MX-28", "mx28", 29, Protocol::V1, ServoModelId::MX28, 0.114, true, 3'000'000, 74, kMx28},
    {ModelKind::MX28V2, "MX-28(2.0)", "mx28v2", 30, Protocol::V2, ServoModelId::MX28, 0.229, true, 4'500'000, 147,
     kMx28V2},
};

constexpr double kRpmToRadPerSec = 2.0 * 3.14159265358979323846 / 60.0;

/// Largest magnitude of a speed register (1.0 moving speed in joint mode; 2.0 profile velocity).
std::int32_t maxSpeedRegister(const ModelInfo& m) { return m.protocol == Protocol::V1 ? 1023 : 32767; }

}  // namespace

const ControlItem* ModelInfo::find(std::string_view item_name) const {
  for (const ControlItem& c : items) {
    if (c.name == item_name) return &c;
  }
  return nullptr;
}

const ControlItem* ModelInfo::at(std::uint16_t address) const {
  for (const ControlItem& c : items) {
    if (c.address == address) return &c;
  }
  return nullptr;
}

const ControlItem& ModelInfo::item(std::string_view item_name) const {
  if (const ControlItem* c = find(item_name)) return *c;
  throw std::logic_error("control table of " + std::string(name) + " has no item " + std::string(item_name));
}

const ModelInfo& modelInfo(ModelKind kind) {
  for (const ModelInfo& m : kModels) {
    if (m.kind == kind) return m;
  }
  throw std::logic_error("modelInfo: unknown ModelKind");
}

std::span<const ModelInfo> allModels() { return kModels; }

const ModelInfo* findModel(std::uint16_t model_number, Protocol p) {
  for (const ModelInfo& m : kModels) {
    if (m.model_number == model_number && m.protocol == p) return &m;
  }
  return nullptr;
}

const ModelInfo* findModelByKey(std::string_view key) {
  if (key == "ax12a") key = "ax12";
  if (key == "mx28-2") key = "mx28v2";
  for (const ModelInfo& m : kModels) {
    if (m.key == key) return &m;
  }
  return nullptr;
}

ModelKind modelKindFor(ServoModelId servo, Protocol mx_protocol) {
  if (servo == ServoModelId::AX12A) return ModelKind::AX12A;
  return mx_protocol == Protocol::V1 ? ModelKind::MX28 : ModelKind::MX28V2;
}

double ticksToRad(const ModelInfo& m, std::int64_t ticks) { return static_cast<double>(ticks) * m.data().radPerTick(); }

std::int32_t radToTicks(const ModelInfo& m, double rad) {
  if (!std::isfinite(rad)) return 0;
  const double t = std::round(rad / m.data().radPerTick());
  return static_cast<std::int32_t>(std::clamp(t, 0.0, static_cast<double>(m.ticks() - 1)));
}

double speedToRadPerSec(const ModelInfo& m, std::int64_t units) {
  return static_cast<double>(units) * m.speed_unit_rpm * kRpmToRadPerSec;
}

std::int32_t radPerSecToSpeed(const ModelInfo& m, double rad_per_s) {
  if (!std::isfinite(rad_per_s)) return 0;
  const double u = std::round(rad_per_s / (m.speed_unit_rpm * kRpmToRadPerSec));
  return static_cast<std::int32_t>(std::clamp(u, 0.0, static_cast<double>(maxSpeedRegister(m))));
}

double presentSpeedToRadPerSec(const ModelInfo& m, std::uint32_t raw) {
  if (m.protocol == Protocol::V1) {
    const double mag = speedToRadPerSec(m, static_cast<std::int64_t>(raw & 0x3FFU));
    return (raw & 0x400U) ? -mag : mag;
  }
  return speedToRadPerSec(m, static_cast<std::int32_t>(raw));
}

std::uint32_t radPerSecToPresentSpeed(const ModelInfo& m, double rad_per_s) {
  if (!std::isfinite(rad_per_s)) return 0;
  const double u = std::round(std::abs(rad_per_s) / (m.speed_unit_rpm * kRpmToRadPerSec));
  if (m.protocol == Protocol::V1) {
    const auto mag = static_cast<std::uint32_t>(std::min(u, 1023.0));
    return rad_per_s < 0.0 && mag != 0 ? (mag | 0x400U) : mag;
  }
  const auto mag = static_cast<std::int32_t>(std::min(u, 1023.0));
  return static_cast<std::uint32_t>(rad_per_s < 0.0 ? -mag : mag);
}

std::optional<int> baudFromRegister(const ModelInfo& m, int value) {
  if (m.protocol == Protocol::V2) {
    static constexpr int kTable[] = {9'600, 57'600, 115'200, 1'000'000, 2'000'000, 3'000'000, 4'000'000, 4'500'000};
    if (value < 0 || value > 7) return std::nullopt;
    return kTable[value];
  }
  const ControlItem& item = m.item("baud_rate");
  if (value < item.min || value > item.max) return std::nullopt;
  if (value <= 249) return static_cast<int>(std::lround(2'000'000.0 / (value + 1)));
  if (m.kind != ModelKind::MX28) return static_cast<int>(std::lround(2'000'000.0 / (value + 1)));
  static constexpr int kHigh[] = {2'250'000, 2'500'000, 3'000'000};  // MX values 250..252
  return kHigh[value - 250];
}

std::optional<int> baudRegisterFor(const ModelInfo& m, int bps) {
  if (bps <= 0) return std::nullopt;
  const ControlItem& item = m.item("baud_rate");
  std::optional<int> best;
  double best_err = 0.03;  // UART tolerance the e-manual quotes
  for (int v = item.min; v <= item.max; ++v) {
    const std::optional<int> b = baudFromRegister(m, v);
    if (!b) continue;
    const double err = std::abs(static_cast<double>(*b - bps)) / static_cast<double>(bps);
    if (err < best_err) {
      best_err = err;
      best = v;
    }
  }
  return best;
}

std::int64_t decodeValue(const ControlItem& item, std::span<const std::uint8_t> bytes) {
  const std::uint32_t raw = getLe(bytes.first(std::min<std::size_t>(bytes.size(), item.size)));
  if (!item.is_signed) return raw;
  switch (item.size) {
    case 1: return static_cast<std::int8_t>(raw & 0xFFU);
    case 2: return static_cast<std::int16_t>(raw & 0xFFFFU);
    default: return static_cast<std::int32_t>(raw);
  }
}

}  // namespace gk::dxl
