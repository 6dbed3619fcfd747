#include "gk/drivers/dynamixel/servo_bus.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "gk/drivers/dynamixel/protocol1.hpp"
#include "gk/drivers/dynamixel/protocol2.hpp"

namespace gk::dxl {
namespace {

double servoAngle(const JointConfig& j, double q) {
  return static_cast<double>(j.direction) * q + degToRad(j.zero_offset_deg);
}

BusStatus busStatus(Errc e) {
  switch (e) {
    case Errc::Ok: return BusStatus::Ok;
    case Errc::NoReply: return BusStatus::NoReply;
    case Errc::Io: return BusStatus::NoReply;  // the link is down: nothing answers
    case Errc::CorruptReply: return BusStatus::CorruptReply;
    default: return BusStatus::ServoError;
  }
}

}  // namespace

DynamixelServoBus::DynamixelServoBus(Transport& link, const ArmConfig& arm, DynamixelBusOptions options)
    : options_(options),
      client1_(link, Protocol::V1, options.client),
      client2_(link, Protocol::V2, options.client),
      joints_{Joint{"shoulder", arm.shoulder, nullptr, 0, 0}, Joint{"elbow", arm.elbow, nullptr, 0, 0},
              Joint{"wrist", arm.wrist, nullptr, 0, 0}},
      bus_watchdog_(arm.bus_watchdog_ms * 1e-3) {
  for (Joint& j : joints_) {
    j.model = &modelInfo(modelKindFor(j.config.model, options.mx28_protocol));
    if (j.config.direction != 1 && j.config.direction != -1) {
      throw std::invalid_argument(std::string("DynamixelServoBus: ") + j.name + " direction is not +1 or -1");
    }
    // The ticks inside the joint limits, as gk::ServoMotion::quantise finds them.
    const auto [lo, hi] = limitTicks(j.model->data(), j.config);
    if (lo < 0.0 || hi > static_cast<double>(j.model->ticks() - 1) || lo > hi) {
      throw std::invalid_argument(std::string("DynamixelServoBus: ") + j.name + " limits " +
                                  std::to_string(j.config.min_deg) + " .. " + std::to_string(j.config.max_deg) +
                                  " deg with zero offset " + std::to_string(j.config.zero_offset_deg) +
                                  " deg fall outside the " + std::string(j.model->name) + "'s range");
    }
    j.lo_tick = static_cast<std::int32_t>(lo);
    j.hi_tick = static_cast<std::int32_t>(hi);
    // A 2.0 servo's watchdog must outlast a few control cycles, or a healthy loop trips it
    // (only here is the protocol known: the 1.0 servos have no watchdog to mind).
    if (j.model->protocol == Protocol::V2 && bus_watchdog_ > 0.0 && bus_watchdog_ < 3.0 / arm.control_rate) {
      throw std::invalid_argument(std::string("DynamixelServoBus: arm.bus_watchdog_ms ") +
                                  std::to_string(std::lround(1e3 * bus_watchdog_)) + " is under three control cycles at " +
                                  std::to_string(arm.control_rate) + " Hz (arm.control_rate): a loop that misses one "
                                  "would trip it; raise it or set 0 to leave the watchdog off");
    }
  }
  for (std::size_t a = 0; a < 3; ++a) {
    for (std::size_t b = a + 1; b < 3; ++b) {
      if (joints_[a].config.id == joints_[b].config.id) {
        throw std::invalid_argument(std::string("DynamixelServoBus: ") + joints_[a].name + " and " + joints_[b].name +
                                    " share id " + std::to_string(joints_[a].config.id));
      }
    }
  }
  for (Protocol p : {Protocol::V1, Protocol::V2}) {
    Group g{p, {}, p == Protocol::V1};
    for (int i = 0; i < 3; ++i) {
      if (joint(i).model->protocol != p) continue;
      g.joints.push_back(i);
      g.bulk_read = g.bulk_read && joint(i).model->has_bulk_read;
    }
    if (g.joints.empty()) continue;
    g.bulk_read = g.bulk_read && g.joints.size() >= 2;  // 1.0 BULK_READ "cannot be used to read a single module"
    groups_.push_back(std::move(g));
  }
}

std::string DynamixelServoBus::who(int i) const {
  const Joint& j = joint(i);
  return std::string(j.name) + " (id " + std::to_string(j.config.id) + ", " + std::string(j.model->name) + ")";
}

BusResult DynamixelServoBus::fail(int i, const Reply& r, const std::string& doing) {
  std::string why = r.detail;
  if (r.code == Errc::ServoError && r.error.has(ServoFault::Alert)) {
    // 2.0 says only that something is wrong; Hardware Error Status says what.
    std::int64_t bits = 0;
    const Reply hw = clientOf(i).readItem(static_cast<std::uint8_t>(joint(i).config.id),
                                          joint(i).model->item("hardware_error_status"), bits);
    if (hw.answered()) {
      why = "hardware error: " + describeFaults(hardwareErrorFaults(static_cast<std::uint8_t>(bits)));
    }
  } else if (r.code == Errc::ServoError) {
    why = r.error.describe();
  }
  return {busStatus(r.code), who(i) + ": " + doing + ": " + std::string(errcName(r.code)) + ": " + why};
}

std::int32_t DynamixelServoBus::goalTicks(int i, double q) const {
  const Joint& j = joint(i);
  const double res = j.model->data().radPerTick();
  q = std::clamp(q, degToRad(j.config.min_deg), degToRad(j.config.max_deg));
  const double nearest =
      std::clamp(std::round(servoAngle(j.config, q) / res), 0.0, static_cast<double>(j.model->ticks() - 1));
  return static_cast<std::int32_t>(std::clamp(nearest, static_cast<double>(j.lo_tick), static_cast<double>(j.hi_tick)));
}

double DynamixelServoBus::jointAngle(int i, std::int64_t ticks) const {
  const Joint& j = joint(i);
  // The same arithmetic as gk::ServoMotion::presentPosition, so that an emulated arm
  // reads back exactly what the simulator's direct bus does.
  return static_cast<double>(j.config.direction) * (ticksToRad(*j.model, ticks) - degToRad(j.config.zero_offset_deg));
}

std::pair<std::int32_t, std::int32_t> DynamixelServoBus::tickLimits(int i) const {
  return {joint(i).lo_tick, joint(i).hi_tick};
}

BusResult DynamixelServoBus::configure(int i) {
  const Joint& j = joint(i);
  const ModelInfo& m = *j.model;
  Client& c = clientOf(i);
  const auto id = static_cast<std::uint8_t>(j.config.id);
  const bool v1 = m.protocol == Protocol::V1;

  const auto set = [&](std::string_view item, std::int64_t value) -> BusResult {
    const Reply r = c.writeItem(id, m.item(item), value);
    if (!r.ok()) return fail(i, r, "writing " + std::string(item) + " = " + std::to_string(value));
    return {};
  };

  // EEPROM items (limits, return delay) can only be written with the torque off (2.0).
  BusResult r = set("torque_enable", 0);
  if (r.ok()) r = set("return_delay_time", options_.return_delay_register);
  if (r.ok()) r = set(v1 ? "cw_angle_limit" : "min_position_limit", j.lo_tick);
  if (r.ok()) r = set(v1 ? "ccw_angle_limit" : "max_position_limit", j.hi_tick);
  // 2.0 keeps its mode in EEPROM: a servo left in velocity mode would ignore goals.
  if (r.ok() && !v1) r = set("operating_mode", 3);
  // No speed limit: the motion model is the motor's own torque-speed line.
  if (r.ok()) r = set(v1 ? "moving_speed" : "profile_velocity", 0);
  if (!r.ok()) return r;

  // The drive saturates proportional_band_deg from the goal (docs/physics-servo.md).
  const double band_ticks = j.config.proportional_band_deg / radToDeg(m.data().radPerTick());
  if (m.kind == ModelKind::AX12A) {
    // Compliance slope in ticks of ramp (default 32 = 9.4 deg).
    const auto slope = static_cast<std::int64_t>(std::clamp(std::round(band_ticks), 1.0, 254.0));
    r = set("cw_compliance_slope", slope);
    if (r.ok()) r = set("ccw_compliance_slope", slope);
  } else if (m.kind == ModelKind::MX28) {
    // Kp = P / 8 and the output saturates at 1023: band = 1023 / (P / 8) ticks (default P 32 = 22.5 deg).
    r = set("p_gain", static_cast<std::int64_t>(std::clamp(std::round(8.0 * 1023.0 / band_ticks), 1.0, 254.0)));
  } else {
    // KpP = P / 128 with the PWM saturating at its limit, 885: band = 885 / (P / 128)
    // ticks. An estimate: the 2.0 firmware's controller differs from 1.0's in ways
    // the e-manual does not state, so step responses on the bench should confirm it.
    r = set("position_p_gain",
            static_cast<std::int64_t>(std::clamp(std::round(128.0 * 885.0 / band_ticks), 1.0, 16383.0)));
  }
  if (!r.ok()) return r;

  std::int64_t present = 0;
  const Reply pos = c.readItem(id, m.item("present_position"), present);
  if (!pos.ok()) return fail(i, pos, "reading present_position");
  if (present < j.lo_tick || present > j.hi_tick) {
    return {BusStatus::ServoError, who(i) + ": at " + std::to_string(radToDeg(jointAngle(i, present))) +
                                       " deg, outside its limits " + std::to_string(j.config.min_deg) + " .. " +
                                       std::to_string(j.config.max_deg) +
                                       " deg; move it inside by hand before enabling torque"};
  }
  return {};
}

BusResult DynamixelServoBus::connect() {
  for (int i = 0; i < 3; ++i) {
    const Joint& j = joint(i);
    Client& c = clientOf(i);
    const auto id = static_cast<std::uint8_t>(j.config.id);
    const Reply ping = c.ping(id);
    if (!ping.answered()) {
      return {busStatus(ping.code), who(i) + ": no servo answers a protocol " +
                                        std::string(protocolName(j.model->protocol)) + " PING at " +
                                        std::to_string(c.link().baud()) + " bps (" + ping.detail +
                                        "); check power, wiring, id and baud with `goalkeeper servo scan`"};
    }
    std::int64_t number = 0;
    const Reply model = c.readItem(id, j.model->item("model_number"), number);
    if (!model.answered()) return fail(i, model, "reading model_number");
    if (number != j.model->model_number) {
      const ModelInfo* found = findModel(static_cast<std::uint16_t>(number), j.model->protocol);
      return {BusStatus::ServoError, who(i) + ": id " + std::to_string(j.config.id) + " is model number " +
                                         std::to_string(number) + (found ? " (" + std::string(found->name) + ")" : "") +
                                         ", the configuration says " + std::string(j.model->name)};
    }
    if (ping.code == Errc::ServoError && ping.error.hardware()) return fail(i, ping, "bring-up");
  }
  for (int i = 0; i < 3; ++i) {
    const BusResult r = configure(i);
    if (!r.ok()) return r;
  }
  // Replies now come without the default 500 us wait, so timeouts can shrink.
  const double delay = options_.return_delay_register * 2e-6;
  client1_.options().return_delay = delay;
  client2_.options().return_delay = delay;
  const BusResult on = setTorque(true);
  if (!on.ok()) return on;
  return armWatchdog();
}

bool DynamixelServoBus::watched(int i) {
  const ModelInfo& m = *joint(i).model;
  if (m.protocol != Protocol::V2 || !m.find("bus_watchdog")) return false;
  // MX(2.0) firmware before 38 has no Bus Watchdog (e-manual): nothing to arm there.
  std::int64_t firmware = 0;
  const Reply r = clientOf(i).readItem(static_cast<std::uint8_t>(joint(i).config.id), m.item("firmware_version"), firmware);
  return r.ok() && firmware >= 38;
}

void DynamixelServoBus::disarmWatchdog() {
  for (int i = 0; i < 3; ++i) {
    if (!watchdog_[static_cast<std::size_t>(i)]) continue;
    (void)clientOf(i).writeItem(static_cast<std::uint8_t>(joint(i).config.id), joint(i).model->item("bus_watchdog"), 0);
  }
}

BusResult DynamixelServoBus::armWatchdog() {
  if (!(bus_watchdog_ > 0.0)) return {};
  const auto steps = static_cast<std::int64_t>(std::clamp(std::ceil(bus_watchdog_ / 0.020 - 1e-9), 1.0, 127.0));
  for (int i = 0; i < 3; ++i) {
    watchdog_[static_cast<std::size_t>(i)] = watched(i);
    if (!watchdog_[static_cast<std::size_t>(i)]) continue;
    const ControlItem* dog = joint(i).model->find("bus_watchdog");
    const auto id = static_cast<std::uint8_t>(joint(i).config.id);
    Reply r = clientOf(i).writeItem(id, *dog, 0);
    if (r.ok()) r = clientOf(i).writeItem(id, *dog, steps);
    if (!r.ok()) return fail(i, r, "arming the bus watchdog");
  }
  reads_since_check_ = 0;
  return {};
}

BusResult DynamixelServoBus::setTorque(bool on) {
  BusResult first;
  // Switching off is an orderly stop: the watchdog is disarmed first (it lives in RAM until a
  // power cycle), so that the next tool on this bus, pausing between packets, is not refused.
  if (!on) disarmWatchdog();
  for (int i = 0; i < 3; ++i) {
    const Reply r = clientOf(i).writeItem(static_cast<std::uint8_t>(joint(i).config.id),
                                          joint(i).model->item("torque_enable"), on ? 1 : 0);
    // Switching off goes on past a failure: every servo that hears it should go limp.
    if (!r.ok() && first.ok()) first = fail(i, r, on ? "enabling torque" : "disabling torque");
    if (!r.ok() && on) return first;
  }
  return first;
}

std::vector<std::uint8_t> DynamixelServoBus::torqueOffPackets() const {
  std::vector<std::uint8_t> out;
  for (const Group& g : groups_) {
    // One packet per Torque Enable address in the group (the AX-12A and the MX-28 share 24 on 1.0).
    std::vector<int> left = g.joints;
    while (!left.empty()) {
      const ControlItem& torque = joint(left.front()).model->item("torque_enable");
      std::vector<std::uint8_t> ids;
      std::vector<int> rest;
      for (int i : left) {
        if (joint(i).model->item("torque_enable").address == torque.address)
          ids.push_back(static_cast<std::uint8_t>(joint(i).config.id));
        else
          rest.push_back(i);
      }
      const std::vector<std::uint8_t> zeros(ids.size(), 0);
      const std::vector<std::uint8_t> p = g.protocol == Protocol::V1
                                              ? p1::syncWrite(torque.address, 1, ids, zeros)
                                              : p2::syncWrite(torque.address, 1, ids, zeros);
      out.insert(out.end(), p.begin(), p.end());
      left = std::move(rest);
    }
  }
  return out;
}

BusResult DynamixelServoBus::writeGoals(const JointAngles& q_goal) {
  for (const Group& g : groups_) {
    ids_.clear();
    data_.clear();
    const ControlItem& goal = joint(g.joints.front()).model->item("goal_position");
    for (int i : g.joints) {
      // A non-finite goal cannot be encoded; like gk::ServoMotion the servo never sees it.
      if (!std::isfinite(q_goal[i])) continue;
      ids_.push_back(static_cast<std::uint8_t>(joint(i).config.id));
      putLe(data_, static_cast<std::uint32_t>(goalTicks(i, q_goal[i])), goal.size);
    }
    if (ids_.empty()) continue;
    const Reply r = client(g.protocol).syncWrite(goal.address, goal.size, ids_, data_);
    if (!r.ok()) {
      // No servo answers a SYNC_WRITE, so only the link can fail it.
      return {busStatus(r.code), "writing goals (protocol " + std::string(protocolName(g.protocol)) +
                                     "): " + std::string(errcName(r.code)) + ": " + r.detail};
    }
  }
  return {};
}

BusResult DynamixelServoBus::readPositions(JointAngles& q_present) {
  BusResult first;
  const auto take = [&](int i, const Reply& r) {
    const ControlItem& item = joint(i).model->item("present_position");
    if (r.answered() && r.data.size() == item.size) q_present[i] = jointAngle(i, decodeValue(item, r.data));
    // Every servo error stops the arm: the hardware ones by definition, and an
    // instruction fault on a packet of ours is a driver bug.
    if (!r.ok() && first.ok()) first = fail(i, r, "reading present_position");
  };
  for (const Group& g : groups_) {
    Client& c = client(g.protocol);
    const ControlItem& item = joint(g.joints.front()).model->item("present_position");
    if (g.protocol == Protocol::V2 || g.bulk_read) {
      std::vector<ReadRequest> reqs;
      for (int i : g.joints) reqs.push_back({static_cast<std::uint8_t>(joint(i).config.id), item.address, item.size});
      std::vector<Reply> replies;
      if (g.protocol == Protocol::V2) {
        ids_.clear();
        for (const ReadRequest& q : reqs) ids_.push_back(q.id);
        replies = c.syncRead(item.address, item.size, ids_);
      } else {
        replies = c.bulkRead(reqs);
      }
      for (std::size_t k = 0; k < g.joints.size(); ++k) take(g.joints[k], replies[k]);
    } else {
      for (int i : g.joints) take(i, c.read(static_cast<std::uint8_t>(joint(i).config.id), item.address, item.size));
    }
  }
  if (first.ok() && bus_watchdog_ > 0.0 && ++reads_since_check_ >= std::max(1, options_.watchdog_check_cycles)) {
    reads_since_check_ = 0;
    for (int i = 0; i < 3; ++i) {
      if (!watchdog_[static_cast<std::size_t>(i)]) continue;
      const ControlItem* dog = joint(i).model->find("bus_watchdog");
      std::int64_t v = 0;
      const Reply r = clientOf(i).readItem(static_cast<std::uint8_t>(joint(i).config.id), *dog, v);
      if (!r.ok()) return fail(i, r, "reading bus_watchdog");
      if (v == -1) {
        // The servos stopped and ignore goals: the loop was silent longer than the watchdog.
        const BusResult re = armWatchdog();
        if (!re.ok()) return re;
        return {BusStatus::ServoError,
                who(i) + ": its bus watchdog tripped (no packet for over " +
                    std::to_string(std::lround(1e3 * bus_watchdog_)) + " ms: the control loop stalled) and stopped it; re-armed"};
      }
    }
  }
  return first;
}

}  // namespace gk::dxl
