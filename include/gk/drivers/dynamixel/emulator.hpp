#pragma once
/// Emulated Dynamixel servos on an emulated bus: each servo keeps its model's control
/// table in memory and moves with gk::ServoMotion (the simulator's motion model); the
/// bus takes the master's bytes, answers the packets with status packets timed by the
/// wire (10 bits per byte at the baud rate, plus each servo's Return Delay Time), and
/// can be told to misbehave (lost, corrupt or short replies; overload, overheating,
/// input voltage errors).
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "gk/arm/config.hpp"
#include "gk/arm/servo.hpp"
#include "gk/drivers/dynamixel/control_table.hpp"
#include "gk/drivers/dynamixel/protocol.hpp"

namespace gk::dxl {

/// Faults of the reply path, for a number of replies.
enum class ReplyFault {
  NoReply,      ///< The servo acts on the packet but its reply is lost.
  BadChecksum,  ///< The reply's checksum / CRC byte is wrong.
  DropByte,     ///< One byte from the middle of the reply never arrives.
};

/// Faults of the servo itself, until cleared: reported in every status (1.0 error
/// bits; 2.0 alert bit and Hardware Error Status), and they switch the torque off when
/// the Shutdown register selects them, as the servos do.
enum class HardwareFault { InputVoltage, Overheating, Overload };

class EmulatedServo {
public:
  /// A servo of `model` answering to `id`, its joint angle equal to its servo angle
  /// (tick 0 = 0 rad) and free over its whole range; it starts centred.
  EmulatedServo(ModelKind model, std::uint8_t id);
  /// A servo mounted in `joint`: its limits, zero offset, direction and motion
  /// parameters drive gk::ServoMotion (joint.id and joint.model are not used).
  EmulatedServo(ModelKind model, std::uint8_t id, const JointConfig& joint);

  const ModelInfo& model() const { return *model_; }
  Protocol protocol() const { return model_->protocol; }
  std::uint8_t id() const;
  /// Seconds it waits before replying (Return Delay Time x 2 us).
  double returnDelay() const;
  /// Whether it hears a line at `bps` (its Baud Rate register within 3 %).
  bool listensAt(int bps) const;

  /// An item's value in memory (live values as last refreshed).
  std::int64_t value(std::string_view item) const;
  /// Sets an item's value directly, bypassing every check (test set-up).
  void setValue(std::string_view item, std::int64_t v);

  void injectReplyFault(ReplyFault f, int count = 1);  ///< count < 0: every reply until clearFaults().
  void setHardwareFault(HardwareFault f, bool on = true);
  void clearFaults();

  const ServoMotion& motion() const { return motion_; }
  /// The simulator's model error: this servo is not its datasheet (ServoMotion::setPlantError).
  void setPlantError(const ServoPlantError& error) { motion_.setPlantError(error); }
  /// Puts the joint at rest at q (radians) with Goal Position where it is.
  void reset(double q);
  void step(double t, double dt) { motion_.step(t, dt); }
  /// The joint angle (radians) a position in ticks stands for.
  double jointAngleOfTicks(std::int64_t ticks) const;

  // --- The bus's side. Each returns the status error byte; `data` gets READ bytes.
  std::uint8_t doPing();
  std::uint8_t doRead(std::uint16_t address, std::uint16_t length, std::vector<std::uint8_t>& data, double t);
  /// Goals written at t act from t + the joint's command delay.
  std::uint8_t doWrite(std::uint16_t address, std::span<const std::uint8_t> data, double t);
  std::uint8_t doRegWrite(std::uint16_t address, std::span<const std::uint8_t> data);
  std::uint8_t doAction(double t);
  std::uint8_t doFactoryReset(std::uint8_t option);
  std::uint8_t doReboot();
  /// The error byte for an instruction it does not know.
  std::uint8_t unknownInstruction() const;
  /// The error byte for a packet to it that failed its checksum.
  std::uint8_t checksumError() const;
  /// An instruction packet of its protocol went by at t (seconds, bus clock), to it or not:
  /// what the 2.0 Bus Watchdog (98) counts as communication.
  void heard(double t);
  /// The 2.0 Bus Watchdog (e-manual, MX(2.0) firmware 38 and later): with torque on and
  /// Bus Watchdog set to 1..127, a servo that has heard no instruction packet for that many
  /// 20 ms stops where it is, sets Bus Watchdog to -1, and refuses goal writes (Data Range
  /// Error) until Bus Watchdog is written 0. Checked at t (seconds, bus clock).
  void watch(double t);
  /// Whether a reply to `instruction` is due under Status Return Level.
  bool replies(std::uint8_t instruction) const;
  /// Encodes a status with the reply faults applied; empty if the reply is lost.
  std::vector<std::uint8_t> status(std::uint8_t reply_id, std::uint8_t error, std::span<const std::uint8_t> params);

private:
  const ControlItem& item(std::string_view name) const { return model_->item(name); }
  std::int64_t get(const ControlItem& c) const;
  void put(const ControlItem& c, std::int64_t v);
  void loadDefaults(bool keep_id, bool keep_baud);
  /// Brings Present Position, Speed, Moving, temperature, voltage and errors up to date.
  void refresh(double t);
  std::uint8_t hardwareBits() const;  ///< 2.0 Hardware Error Status bits of the active faults.
  std::uint8_t withHardware(std::uint8_t instruction_error) const;
  void applyShutdown();
  /// Torque on and, on 1.0, a Torque Limit above 0: goals are followed.
  bool driving() const;
  void commandGoal(double t);
  std::int64_t presentTicks() const;

  const ModelInfo* model_;
  JointConfig joint_;
  ServoMotion motion_;
  std::vector<std::uint8_t> mem_;
  std::optional<std::pair<std::uint16_t, std::vector<std::uint8_t>>> registered_;
  ReplyFault reply_fault_ = ReplyFault::NoReply;
  int reply_fault_count_ = 0;
  bool hw_[3] = {false, false, false};
  double heard_ = 0.0;  ///< Seconds, bus clock: the last instruction packet it heard.
  const ControlItem* watchdog_ = nullptr;  ///< Its Bus Watchdog (98); null on models without one.
};

/// A status packet going out: its bytes leave back to back from `start` (seconds, bus clock).
struct ReplyChunk {
  double start = 0.0;
  std::vector<std::uint8_t> bytes;
};

struct EmulatedBusStats {
  std::uint64_t rx_bytes = 0;
  std::uint64_t tx_bytes = 0;
  std::uint64_t packets = 0;          ///< Instruction packets taken.
  std::uint64_t checksum_errors = 0;  ///< Frames from the master that failed their checksum.
};

class EmulatedBus {
public:
  explicit EmulatedBus(int baud = 1'000'000);

  /// References stay valid as servos are added.
  EmulatedServo& add(ModelKind model, std::uint8_t id);
  EmulatedServo& add(ModelKind model, std::uint8_t id, const JointConfig& joint);
  /// The servo answering to id now (ids can be rewritten), or nullptr.
  EmulatedServo* servo(std::uint8_t id);
  std::deque<EmulatedServo>& servos() { return servos_; }

  int baud() const { return baud_; }
  /// The line's speed, bits/s; servos whose Baud Rate differs no longer hear it.
  void setBaud(int bps) { baud_ = bps; }
  double byteTime() const { return dxl::byteTime(baud_); }

  /// Bytes from the master, the last of which finished arriving at t_end (seconds,
  /// bus clock). Returns the status packets the servos send back, in order.
  std::vector<ReplyChunk> receive(std::span<const std::uint8_t> bytes, double t_end);
  /// Goals act as if written at t (the simulator's clock) rather than when their packet
  /// arrives; nullopt for on arrival.
  void setCommandTime(std::optional<double> t) { command_time_ = t; }
  /// Steps every servo's motion from t by dt seconds.
  void step(double t, double dt);
  /// Steps every servo's motion up to t from wherever it was last stepped (real time).
  void advanceTo(double t);
  const EmulatedBusStats& stats() const { return stats_; }
  /// The line is idle from t (seconds, bus clock): for a clock that has been moved.
  void idleFrom(double t) { bus_free_ = t; }

private:
  void execute(Protocol p, const InstructionPacket& packet, double t, std::vector<ReplyChunk>& out);
  void checksumFailed(Protocol p, std::uint8_t id, double t, std::vector<ReplyChunk>& out);
  /// Schedules one reply no earlier than `after` plus the servo's return delay; false if it was lost.
  bool send(EmulatedServo& s, std::vector<std::uint8_t> bytes, double after, std::vector<ReplyChunk>& out);
  std::vector<EmulatedServo*> listeners(Protocol p);

  int baud_;
  std::deque<EmulatedServo> servos_;
  PacketParser parser1_{Protocol::V1};
  PacketParser parser2_{Protocol::V2};
  std::optional<double> command_time_;
  double bus_free_ = 0.0;    ///< Seconds: when the last scheduled reply ends.
  double motion_time_ = 0.0; ///< Seconds: how far the motion has been stepped.
  EmulatedBusStats stats_;
};

}  // namespace gk::dxl
