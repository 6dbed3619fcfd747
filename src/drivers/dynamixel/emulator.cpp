#include "gk/drivers/dynamixel/emulator.hpp"

#include <algorithm>
#include <cmath>

#include "gk/drivers/dynamixel/protocol1.hpp"
#include "gk/drivers/dynamixel/protocol2.hpp"

namespace gk::dxl {
namespace {

/// A servo on its own: joint angle = servo angle from tick 0, free over the whole
/// range, motion parameters of the arm's defaults for the model, and no command delay
/// (that is host and USB latency, which a real link adds by itself).
JointConfig freeJoint(ModelKind kind, std::uint8_t id) {
  const ModelInfo& m = modelInfo(kind);
  const ArmConfig arm;
  JointConfig j = m.servo == ServoModelId::AX12A ? arm.wrist : arm.shoulder;
  j.id = id;
  j.model = m.servo;
  j.zero_offset_deg = 0.0;
  j.direction = 1;
  j.min_deg = 0.0;
  j.max_deg = radToDeg(ticksToRad(m, m.ticks() - 1));
  j.command_delay = 0.0;
  return j;
}

/// Instruction faults in protocol-neutral terms; error() turns them into the error byte.
enum class Bad { Range, Limit, Access, Length, Checksum, Instruction };

std::uint8_t errorByte(Protocol p, Bad b) {
  if (p == Protocol::V1) {
    switch (b) {
      case Bad::Range: return 0x08;
      case Bad::Limit: return 0x02;  // angle limit
      case Bad::Access: return 0x08;
      case Bad::Length: return 0x08;
      case Bad::Checksum: return 0x10;
      case Bad::Instruction: return 0x40;
    }
    return 0x08;
  }
  switch (b) {
    case Bad::Range: return 4;
    case Bad::Limit: return 6;
    case Bad::Access: return 7;
    case Bad::Length: return 5;
    case Bad::Checksum: return 3;
    case Bad::Instruction: return 2;
  }
  return 1;
}

/// The 1.0 error bits and the 2.0 Hardware Error Status bits of these faults agree.
constexpr std::uint8_t kHardwareBit[3] = {0x01, 0x04, 0x20};  // voltage, heat, load

struct Request {
  std::uint8_t id;
  std::uint16_t address;
  std::uint16_t length;
};

const ControlItem* itemContaining(const ModelInfo& m, std::size_t address) {
  for (const ControlItem& c : m.items) {
    if (address >= c.address && address < static_cast<std::size_t>(c.address) + c.size) return &c;
  }
  return nullptr;
}

}  // namespace

// ---------------------------------------------------------------------------------
// EmulatedServo

EmulatedServo::EmulatedServo(ModelKind model, std::uint8_t id) : EmulatedServo(model, id, freeJoint(model, id)) {
  // Centred, as a servo usually sits on the bench (MX tick 2048, AX 512).
  reset(ticksToRad(*model_, model_->ticks() / 2));
}

EmulatedServo::EmulatedServo(ModelKind model, std::uint8_t id, const JointConfig& joint)
    : model_(&modelInfo(model)),
      joint_(joint),
      motion_(servoModelData(model_->servo), joint),
      mem_(model_->table_size, 0),
      watchdog_(model_->find("bus_watchdog")) {
  loadDefaults(false, false);
  put(item("id"), id);
  reset(std::clamp(0.0, degToRad(joint_.min_deg), degToRad(joint_.max_deg)));
}

std::uint8_t EmulatedServo::id() const { return static_cast<std::uint8_t>(get(item("id"))); }

double EmulatedServo::returnDelay() const { return static_cast<double>(get(item("return_delay_time"))) * 2e-6; }

bool EmulatedServo::listensAt(int bps) const {
  const std::optional<int> own = baudFromRegister(*model_, static_cast<int>(get(item("baud_rate"))));
  return own && std::abs(*own - bps) <= 0.03 * bps;
}

std::int64_t EmulatedServo::value(std::string_view name) const { return get(item(name)); }

void EmulatedServo::setValue(std::string_view name, std::int64_t v) { put(item(name), v); }

std::int64_t EmulatedServo::get(const ControlItem& c) const {
  return decodeValue(c, std::span(mem_).subspan(c.address, c.size));
}

void EmulatedServo::put(const ControlItem& c, std::int64_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (std::size_t i = 0; i < c.size; ++i) mem_[c.address + i] = static_cast<std::uint8_t>((u >> (8 * i)) & 0xFFU);
}

void EmulatedServo::loadDefaults(bool keep_id, bool keep_baud) {
  const std::int64_t id_before = get(item("id"));
  const std::int64_t baud_before = get(item("baud_rate"));
  for (const ControlItem& c : model_->items) put(c, c.initial);
  if (keep_id) put(item("id"), id_before);
  if (keep_baud) put(item("baud_rate"), baud_before);
}

void EmulatedServo::injectReplyFault(ReplyFault f, int count) {
  reply_fault_ = f;
  reply_fault_count_ = count;
}

void EmulatedServo::setHardwareFault(HardwareFault f, bool on) {
  hw_[static_cast<int>(f)] = on;
  applyShutdown();
}

void EmulatedServo::clearFaults() {
  reply_fault_count_ = 0;
  for (bool& h : hw_) h = false;
}

std::uint8_t EmulatedServo::hardwareBits() const {
  std::uint8_t bits = 0;
  for (int i = 0; i < 3; ++i) {
    if (hw_[i]) bits = static_cast<std::uint8_t>(bits | kHardwareBit[i]);
  }
  return bits;
}

std::uint8_t EmulatedServo::withHardware(std::uint8_t instruction_error) const {
  const std::uint8_t hw = hardwareBits();
  if (protocol() == Protocol::V1) return static_cast<std::uint8_t>(instruction_error | hw);
  return static_cast<std::uint8_t>(instruction_error | (hw ? 0x80 : 0x00));
}

void EmulatedServo::applyShutdown() {
  // A fault the Shutdown register selects cuts the torque (e-manual, Alarm Shutdown /
  // Shutdown): 1.0 sets Torque Limit (34) to 0, and writing it non-zero again brings the
  // torque back; 2.0 clears Torque Enable (64).
  if (!(hardwareBits() & static_cast<std::uint8_t>(get(item("shutdown"))))) return;
  if (protocol() == Protocol::V1) put(item("torque_limit"), 0);
  else put(item("torque_enable"), 0);
}

bool EmulatedServo::driving() const {
  if (get(item("torque_enable")) == 0) return false;
  return protocol() != Protocol::V1 || get(item("torque_limit")) > 0;
}

void EmulatedServo::reset(double q) {
  motion_.reset(q);
  put(item("goal_position"), presentTicks());
  registered_.reset();
  refresh(0.0);
}

std::int64_t EmulatedServo::presentTicks() const {
  // As gk::ServoMotion::presentPosition rounds: the nearest tick to the servo angle.
  const double servo = static_cast<double>(joint_.direction) * motion_.position() + degToRad(joint_.zero_offset_deg);
  return radToTicks(*model_, servo);
}

double EmulatedServo::jointAngleOfTicks(std::int64_t ticks) const {
  return static_cast<double>(joint_.direction) * (ticksToRad(*model_, ticks) - degToRad(joint_.zero_offset_deg));
}

void EmulatedServo::refresh(double t) {
  const bool v1 = protocol() == Protocol::V1;
  put(item("present_position"), presentTicks());
  // The sensor is on the output shaft: through gear play it reports the link's speed.
  const double servo_speed = static_cast<double>(joint_.direction) * motion_.outputVelocity();
  put(item(v1 ? "present_speed" : "present_velocity"), static_cast<std::int32_t>(radPerSecToPresentSpeed(*model_, servo_speed)));
  const double res = model_->data().radPerTick();
  const bool moving = std::abs(motion_.outputVelocity()) > 0.5 * res || std::abs(motion_.activeGoal() - motion_.position()) > 0.5 * res;
  put(item("moving"), moving ? 1 : 0);
  const ControlItem& temp = item("present_temperature");
  put(temp, hw_[1] ? get(item("temperature_limit")) + 1 : temp.initial);
  const ControlItem& volt = item(v1 ? "present_voltage" : "present_input_voltage");
  put(volt, hw_[0] ? std::max<std::int64_t>(0, get(item("min_voltage_limit")) - 5) : volt.initial);
  put(item(v1 ? "registered" : "registered_instruction"), registered_ ? 1 : 0);
  if (!v1) put(item("hardware_error_status"), hardwareBits());
  if (const ControlItem* tick = model_->find("realtime_tick")) {
    put(*tick, static_cast<std::int64_t>(std::fmod(std::max(t, 0.0) * 1e3, 32768.0)));
  }
}

void EmulatedServo::commandGoal(double t) { motion_.command(t, jointAngleOfTicks(get(item("goal_position")))); }

void EmulatedServo::heard(double t) { heard_ = std::max(heard_, t); }

void EmulatedServo::watch(double t) {
  if (!watchdog_) return;
  const std::int64_t period = get(*watchdog_);
  if (period < 1 || get(item("torque_enable")) == 0) return;
  if (t - heard_ <= static_cast<double>(period) * 0.020) return;
  // It stops: the goal becomes where it is (Profile Velocity and Acceleration act as 0,
  // i.e. no profile: the drive holds the position it reached).
  refresh(t);
  put(item("goal_position"), presentTicks());
  commandGoal(t);
  put(*watchdog_, -1);
}

std::uint8_t EmulatedServo::unknownInstruction() const { return withHardware(errorByte(protocol(), Bad::Instruction)); }

std::uint8_t EmulatedServo::checksumError() const { return withHardware(errorByte(protocol(), Bad::Checksum)); }

bool EmulatedServo::replies(std::uint8_t instruction) const {
  const std::int64_t level = get(item("status_return_level"));
  if (instruction == inst::kPing) return true;
  if (instruction == inst::kRead || instruction == inst::kSyncRead || instruction == inst::kBulkRead) return level >= 1;
  return level >= 2;
}

std::uint8_t EmulatedServo::doPing() { return withHardware(0); }

std::uint8_t EmulatedServo::doRead(std::uint16_t address, std::uint16_t length, std::vector<std::uint8_t>& data,
                                   double t) {
  data.clear();
  if (length == 0 || static_cast<std::size_t>(address) + length > mem_.size()) {
    return withHardware(errorByte(protocol(), Bad::Access));
  }
  refresh(t);
  data.assign(mem_.begin() + address, mem_.begin() + address + length);
  return withHardware(0);
}

std::uint8_t EmulatedServo::doWrite(std::uint16_t address, std::span<const std::uint8_t> data, double t) {
  const Protocol p = protocol();
  const std::size_t end = static_cast<std::size_t>(address) + data.size();
  if (data.empty() || end > mem_.size()) return withHardware(errorByte(p, Bad::Access));

  // Every byte must belong to a writable item; 2.0 also refuses to write part of one.
  std::vector<const ControlItem*> touched;
  for (std::size_t a = address; a < end; ++a) {
    const ControlItem* c = itemContaining(*model_, a);
    if (!c || !c->writable()) return withHardware(errorByte(p, Bad::Access));
    if (touched.empty() || touched.back() != c) touched.push_back(c);
  }
  const bool torque_on = get(item("torque_enable")) != 0;
  // A tripped Bus Watchdog makes the goal values read-only until it is written 0.
  if (watchdog_ && get(*watchdog_) == -1) {
    for (const ControlItem* c : touched) {
      const std::string_view n = c->name;
      if (n == "goal_position" || n == "goal_velocity" || n == "goal_pwm" || n == "goal_current")
        return withHardware(errorByte(p, Bad::Range));
    }
  }
  for (const ControlItem* c : touched) {
    const bool partial = c->address < address || static_cast<std::size_t>(c->address) + c->size > end;
    if (p == Protocol::V2 && partial) return withHardware(errorByte(p, Bad::Length));
    if (c->eeprom && p == Protocol::V2 && torque_on) return withHardware(errorByte(p, Bad::Access));
    // 1.0 Lock (47): once set, only 24..35 (torque, LED, compliance or gains, goal, speed,
    // torque limit) can be written, Lock itself included, until the power is cycled.
    if (p == Protocol::V1 && get(item("lock")) != 0 && (c->address < 24 || c->address + c->size > 36))
      return withHardware(errorByte(p, Bad::Range));
  }

  // Check the values as they would be, then commit all or nothing.
  std::vector<std::uint8_t> next = mem_;
  std::copy(data.begin(), data.end(), next.begin() + address);
  const ControlItem& goal = item("goal_position");
  bool goal_written = false;
  for (const ControlItem* c : touched) {
    const std::int64_t v = decodeValue(*c, std::span(next).subspan(c->address, c->size));
    if (v < c->min || v > c->max) return withHardware(errorByte(p, Bad::Range));
    if (c == &goal) {
      goal_written = true;
      const std::int64_t lo = get(item(p == Protocol::V1 ? "cw_angle_limit" : "min_position_limit"));
      const std::int64_t hi = get(item(p == Protocol::V1 ? "ccw_angle_limit" : "max_position_limit"));
      const bool wheel = p == Protocol::V1 && lo == 0 && hi == 0;
      if (!wheel && (v < lo || v > hi)) return withHardware(errorByte(p, Bad::Limit));
    }
  }
  mem_ = std::move(next);

  const ControlItem& torque = item("torque_enable");
  const ControlItem* limit = model_->find("torque_limit");
  const bool limit_written = p == Protocol::V1 && limit && std::find(touched.begin(), touched.end(), limit) != touched.end();
  if (limit_written) applyShutdown();  // the torque comes back only once the fault has cleared
  if (std::find(touched.begin(), touched.end(), &torque) != touched.end()) {
    applyShutdown();  // a shut-down servo stays off until the fault clears
    if (!torque_on && get(torque) != 0) {
      // Torque on holds where the joint is: Goal Position takes Present Position. The
      // motion model already holds at rest, so it is not commanded.
      put(goal, presentTicks());
      goal_written = false;
    }
  }
  if (goal_written && driving()) commandGoal(t);
  return withHardware(0);
}

std::uint8_t EmulatedServo::doRegWrite(std::uint16_t address, std::span<const std::uint8_t> data) {
  if (data.empty() || static_cast<std::size_t>(address) + data.size() > mem_.size()) {
    return withHardware(errorByte(protocol(), Bad::Access));
  }
  registered_.emplace(address, std::vector<std::uint8_t>(data.begin(), data.end()));
  return withHardware(0);
}

std::uint8_t EmulatedServo::doAction(double t) {
  if (!registered_) return withHardware(errorByte(protocol(), Bad::Instruction));
  const auto reg = std::move(*registered_);
  registered_.reset();
  return doWrite(reg.first, reg.second, t);
}

std::uint8_t EmulatedServo::doFactoryReset(std::uint8_t option) {
  // 1.0 resets everything; 2.0: 0xFF all, 0x01 all but the id, 0x02 all but id and baud.
  if (protocol() == Protocol::V1) loadDefaults(false, false);
  else if (option == 0xFF) loadDefaults(false, false);
  else if (option == 0x01) loadDefaults(true, false);
  else if (option == 0x02) loadDefaults(true, true);
  else return withHardware(errorByte(protocol(), Bad::Range));
  put(item("goal_position"), presentTicks());
  registered_.reset();
  return withHardware(0);
}

std::uint8_t EmulatedServo::doReboot() {
  // RAM comes back at its defaults; EEPROM stays.
  for (const ControlItem& c : model_->items) {
    if (!c.eeprom) put(c, c.initial);
  }
  put(item("goal_position"), presentTicks());
  registered_.reset();
  return withHardware(0);
}

std::vector<std::uint8_t> EmulatedServo::status(std::uint8_t reply_id, std::uint8_t error_byte,
                                                std::span<const std::uint8_t> params) {
  std::vector<std::uint8_t> bytes = protocol() == Protocol::V1 ? p1::status(reply_id, error_byte, params)
                                                               : p2::status(reply_id, error_byte, params);
  if (reply_fault_count_ == 0 || bytes.empty()) return bytes;
  if (reply_fault_count_ > 0) --reply_fault_count_;
  switch (reply_fault_) {
    case ReplyFault::NoReply: bytes.clear(); break;
    case ReplyFault::BadChecksum: bytes.back() = static_cast<std::uint8_t>(bytes.back() ^ 0x5AU); break;
    case ReplyFault::DropByte: bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(bytes.size() / 2)); break;
  }
  return bytes;
}

// ---------------------------------------------------------------------------------
// EmulatedBus

EmulatedBus::EmulatedBus(int baud) : baud_(baud) {}

EmulatedServo& EmulatedBus::add(ModelKind model, std::uint8_t id) { return servos_.emplace_back(model, id); }

EmulatedServo& EmulatedBus::add(ModelKind model, std::uint8_t id, const JointConfig& joint) {
  return servos_.emplace_back(model, id, joint);
}

EmulatedServo* EmulatedBus::servo(std::uint8_t id) {
  for (EmulatedServo& s : servos_) {
    if (s.id() == id) return &s;
  }
  return nullptr;
}

std::vector<EmulatedServo*> EmulatedBus::listeners(Protocol p) {
  std::vector<EmulatedServo*> out;
  for (EmulatedServo& s : servos_) {
    if (s.protocol() == p && s.listensAt(baud_)) out.push_back(&s);
  }
  return out;
}

void EmulatedBus::step(double t, double dt) {
  for (EmulatedServo& s : servos_) {
    s.watch(t);
    s.step(t, dt);
  }
  motion_time_ = t + dt;
}

void EmulatedBus::advanceTo(double t) {
  if (t > motion_time_) step(motion_time_, t - motion_time_);
}

bool EmulatedBus::send(EmulatedServo& s, std::vector<std::uint8_t> bytes, double after, std::vector<ReplyChunk>& out) {
  if (bytes.empty()) return false;
  const double start = std::max(after + s.returnDelay(), bus_free_);
  bus_free_ = start + static_cast<double>(bytes.size()) * byteTime();
  stats_.tx_bytes += bytes.size();
  out.push_back({start, std::move(bytes)});
  return true;
}

std::vector<ReplyChunk> EmulatedBus::receive(std::span<const std::uint8_t> bytes, double t_end) {
  std::vector<ReplyChunk> out;
  bool any1 = false;
  bool any2 = false;
  for (const EmulatedServo& s : servos_) (s.protocol() == Protocol::V1 ? any1 : any2) = true;
  const double bt = byteTime();
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    // When this byte finished arriving: the bytes came back to back up to t_end.
    const double t = t_end - static_cast<double>(bytes.size() - 1 - i) * bt;
    ++stats_.rx_bytes;
    for (int k = 0; k < 2; ++k) {
      if (!(k == 0 ? any1 : any2)) continue;
      PacketParser& parser = k == 0 ? parser1_ : parser2_;
      const Protocol p = parser.protocol();
      parser.feed(bytes.subspan(i, 1));  // space() > 0 whenever next() has run dry
      while (const std::optional<ParseEvent> ev = parser.next()) {
        if (ev->kind == ParseEvent::Kind::Packet) {
          if (const auto ip = asInstruction(p, ev->frame)) {
            ++stats_.packets;
            // Every servo of the protocol hears it: its watchdog is checked up to now,
            // then restarted, before the packet acts.
            for (EmulatedServo* s : listeners(p)) {
              s->watch(t);
              s->heard(t);
            }
            execute(p, *ip, t, out);
          }
        } else if (ev->kind == ParseEvent::Kind::ChecksumError) {
          ++stats_.checksum_errors;
          checksumFailed(p, ev->frame.id, t, out);
        }
      }
    }
  }
  return out;
}

void EmulatedBus::checksumFailed(Protocol p, std::uint8_t id, double t, std::vector<ReplyChunk>& out) {
  if (id == kBroadcastId) return;
  for (EmulatedServo* s : listeners(p)) {
    if (s->id() == id) send(*s, s->status(id, s->checksumError(), {}), t, out);
  }
}

void EmulatedBus::execute(Protocol p, const InstructionPacket& packet, double t, std::vector<ReplyChunk>& out) {
  const double cmd_t = command_time_.value_or(t);
  const bool v1 = p == Protocol::V1;
  const bool broadcast = packet.id == kBroadcastId;
  const std::vector<std::uint8_t>& a = packet.params;
  const auto addr16 = [&](std::size_t i) { return static_cast<std::uint16_t>(a[i] | (a[i + 1] << 8)); };
  const std::size_t addr_bytes = v1 ? 1 : 2;
  const std::vector<EmulatedServo*> here = listeners(p);
  const auto byId = [&](std::uint8_t id) -> EmulatedServo* {
    for (EmulatedServo* s : here) {
      if (s->id() == id) return s;
    }
    return nullptr;
  };

  // An instruction to one servo (or all, silently, when broadcast).
  const auto unicast = [&](auto&& run) {
    for (EmulatedServo* s : here) {
      if (!broadcast && s->id() != packet.id) continue;
      // The reply follows the id and Status Return Level the packet found: a write to
      // either answers as before.
      const std::uint8_t reply_id = s->id();
      const bool answer = !broadcast && s->replies(packet.instruction);
      std::vector<std::uint8_t> data;
      const std::uint8_t err = run(*s, data);
      if (answer) send(*s, s->status(reply_id, err, data), t, out);
    }
  };
  // Replies one after another, each servo after the previous one's status; one that
  // stays silent stalls the ones after it, as the MX bulk read and 2.0 sync read do.
  const auto chain = [&](const std::vector<Request>& reqs) {
    double after = t;
    std::vector<std::uint8_t> answered;
    for (const Request& q : reqs) {
      // An id listed twice answers its first entry only.
      if (std::find(answered.begin(), answered.end(), q.id) != answered.end()) continue;
      answered.push_back(q.id);
      EmulatedServo* s = byId(q.id);
      if (!s || !s->replies(packet.instruction)) return;
      if (v1 && !s->model().has_bulk_read) return;
      std::vector<std::uint8_t> data;
      const std::uint8_t err = s->doRead(q.address, q.length, data, t);
      if (!send(*s, s->status(q.id, err, data), after, out)) return;
      after = bus_free_;
    }
  };

  switch (packet.instruction) {
    case inst::kPing:
      if (broadcast) {
        if (v1) return;  // 1.0: no reply to a broadcast
        // 2.0: every servo answers, in id order.
        std::vector<EmulatedServo*> sorted = here;
        std::sort(sorted.begin(), sorted.end(), [](auto* x, auto* y) { return x->id() < y->id(); });
        for (EmulatedServo* s : sorted) {
          std::vector<std::uint8_t> info;
          putLe(info, static_cast<std::uint32_t>(s->model().model_number), 2);
          info.push_back(static_cast<std::uint8_t>(s->value("firmware_version")));
          send(*s, s->status(s->id(), s->doPing(), info), t, out);
        }
        return;
      }
      unicast([&](EmulatedServo& s, std::vector<std::uint8_t>& data) {
        if (!v1) {
          putLe(data, static_cast<std::uint32_t>(s.model().model_number), 2);
          data.push_back(static_cast<std::uint8_t>(s.value("firmware_version")));
        }
        return s.doPing();
      });
      return;
    case inst::kRead:
      unicast([&](EmulatedServo& s, std::vector<std::uint8_t>& data) -> std::uint8_t {
        if (a.size() != 2 * addr_bytes) return s.unknownInstruction();
        const std::uint16_t address = v1 ? a[0] : addr16(0);
        const std::uint16_t length = v1 ? a[1] : addr16(2);
        return s.doRead(address, length, data, t);
      });
      return;
    case inst::kWrite:
    case inst::kRegWrite:
      unicast([&](EmulatedServo& s, std::vector<std::uint8_t>&) -> std::uint8_t {
        if (a.size() <= addr_bytes) return s.unknownInstruction();
        const std::uint16_t address = v1 ? a[0] : addr16(0);
        const auto data = std::span(a).subspan(addr_bytes);
        return packet.instruction == inst::kWrite ? s.doWrite(address, data, cmd_t) : s.doRegWrite(address, data);
      });
      return;
    case inst::kAction:
      unicast([&](EmulatedServo& s, std::vector<std::uint8_t>&) { return s.doAction(cmd_t); });
      return;
    case inst::kFactoryReset: {
      const std::uint8_t option = v1 || a.empty() ? std::uint8_t{0xFF} : a[0];
      // MX(2.0) firmware 42 and later refuse a broadcast reset of everything, ids and baud
      // included (e-manual, Protocol 2.0 Factory Reset): every servo would come back as id 1.
      if (!v1 && broadcast && option == 0xFF) {
        for (EmulatedServo* s : here)
          if (s->value("firmware_version") < 42) s->doFactoryReset(option);
        return;
      }
      unicast([&](EmulatedServo& s, std::vector<std::uint8_t>&) { return s.doFactoryReset(option); });
      return;
    }
    case inst::kSyncWrite: {
      if (!broadcast || a.size() < 2 * addr_bytes) return;
      const std::uint16_t address = v1 ? a[0] : addr16(0);
      const std::size_t length = v1 ? a[1] : addr16(2);
      const std::size_t head = 2 * addr_bytes;
      if (length == 0 || (a.size() - head) % (length + 1) != 0) return;
      for (std::size_t i = head; i < a.size(); i += length + 1) {
        if (EmulatedServo* s = byId(a[i])) s->doWrite(address, std::span(a).subspan(i + 1, length), cmd_t);
      }
      return;
    }
    case inst::kBulkRead: {
      if (!broadcast) return;
      std::vector<Request> reqs;
      if (v1) {
        if (a.empty() || a[0] != 0x00 || (a.size() - 1) % 3 != 0) return;
        for (std::size_t i = 1; i < a.size(); i += 3) reqs.push_back({a[i + 1], a[i + 2], a[i]});
      } else {
        if (a.empty() || a.size() % 5 != 0) return;
        for (std::size_t i = 0; i < a.size(); i += 5) reqs.push_back({a[i], addr16(i + 1), addr16(i + 3)});
      }
      chain(reqs);
      return;
    }
    default: break;
  }
  if (!v1 && packet.instruction == inst::kSyncRead) {
    if (!broadcast || a.size() < 5) return;
    std::vector<Request> reqs;
    for (std::size_t i = 4; i < a.size(); ++i) reqs.push_back({a[i], addr16(0), addr16(2)});
    chain(reqs);
    return;
  }
  if (!v1 && packet.instruction == inst::kBulkWrite) {
    // Broadcast only, never answered: for each servo its id, address, length and data; a
    // packet that does not parse to the end is dropped whole, as the firmware does not act
    // on part of one.
    if (!broadcast) return;
    struct Part {
      std::uint8_t id;
      std::uint16_t address;
      std::size_t offset;
      std::size_t length;
    };
    std::vector<Part> parts;
    for (std::size_t i = 0; i < a.size();) {
      if (a.size() - i < 5) return;
      const std::size_t length = addr16(i + 3);
      if (length == 0 || a.size() - i - 5 < length) return;
      for (const Part& q : parts)
        if (q.id == a[i]) return;  // "the same ID cannot be used multiple times"
      parts.push_back({a[i], addr16(i + 1), i + 5, length});
      i += 5 + length;
    }
    for (const Part& q : parts)
      if (EmulatedServo* s = byId(q.id)) s->doWrite(q.address, std::span(a).subspan(q.offset, q.length), cmd_t);
    return;
  }
  if (!v1 && packet.instruction == inst::kReboot) {
    unicast([&](EmulatedServo& s, std::vector<std::uint8_t>&) { return s.doReboot(); });
    return;
  }
  if (!broadcast) {
    unicast([&](EmulatedServo& s, std::vector<std::uint8_t>&) { return s.unknownInstruction(); });
  }
}

}  // namespace gk::dxl
