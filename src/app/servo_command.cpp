// `goalkeeper servo ...`: what a user needs on the bench to find, inspect and set up
// the arm's Dynamixels, and emulated servos to try it all without hardware.
#include "servo_command.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <signal.h>

#include <charconv>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <thread>

#include "commands.hpp"
#include "gk/arm/controller.hpp"
#include "gk/config/config.hpp"
#include "gk/drivers/dynamixel/client.hpp"
#include "gk/drivers/dynamixel/control_table.hpp"
#include "gk/drivers/dynamixel/emulator.hpp"
#include "gk/drivers/dynamixel/pty_emulator.hpp"
#include "gk/drivers/dynamixel/serial_port.hpp"
#include "gk/drivers/dynamixel/servo_bus.hpp"

namespace gk::app {
namespace {

using dxl::Client;
using dxl::ModelInfo;
using dxl::Protocol;
using dxl::Reply;

std::vector<Protocol> protocols(const std::string& p) {
  if (p == "1") return {Protocol::V1};
  if (p == "2") return {Protocol::V2};
  return {Protocol::V1, Protocol::V2};
}

std::unique_ptr<dxl::SerialPort> openPort(const ServoOptions& o) {
  auto port = std::make_unique<dxl::SerialPort>(o.port, o.baud);
  for (const std::string& w : port->warnings()) spdlog::warn("{}", w);
  return port;
}

dxl::ClientOptions clientOptions(const ServoOptions& o) {
  dxl::ClientOptions c;
  c.extra_timeout = o.timeout_ms * 1e-3;
  return c;
}

/// A servo found at an id: which protocol it answered and what it is.
struct Found {
  Protocol protocol;
  std::uint16_t model_number;
  const ModelInfo* model;  ///< nullptr for a model this tool has no table for.
};

std::string modelText(const Found& f) {
  return f.model ? std::string(f.model->name) : fmt::format("unknown model number {}", f.model_number);
}

/// Pings id on each protocol in turn and reads its model number.
/// `why`, if given, gets what the tries that found nothing got back: no reply at all, or a
/// reply that was garbled (a checksum error, a short packet), which is a wiring or noise
/// problem rather than a wrong id or baud.
std::optional<Found> identify(dxl::Transport& port, const ServoOptions& o, std::uint8_t id, std::string* why = nullptr) {
  for (Protocol p : protocols(o.protocol)) {
    Client c(port, p, clientOptions(o));
    const Reply ping = c.ping(id);
    if (why && !ping.ok() && ping.code != dxl::Errc::NoReply)
      *why += fmt::format("; protocol {} got {}: {}", dxl::protocolName(p), dxl::errcName(ping.code), ping.detail);
    if (!ping.answered()) continue;
    std::uint16_t number = 0;
    if (p == Protocol::V2) {
      if (ping.data.size() < 2) continue;
      number = static_cast<std::uint16_t>(dxl::getLe(std::span(ping.data).first(2)));
    } else {
      const Reply r = c.read(id, 0, 2);  // Model Number sits at 0 on every 1.0 model
      if (r.data.size() != 2) continue;
      number = static_cast<std::uint16_t>(dxl::getLe(r.data));
    }
    return Found{p, number, dxl::findModel(number, p)};
  }
  return std::nullopt;
}

/// "2048 (180.0 deg)" for items whose unit starts with a scale, e.g. "0.088 deg".
std::string valueText(const dxl::ControlItem& item, std::int64_t v) {
  std::string out = std::to_string(v);
  const std::string_view unit = item.unit;
  double scale = 0.0;
  const auto [end, ec] = std::from_chars(unit.data(), unit.data() + unit.size(), scale);
  if (ec != std::errc() || end == unit.data() + unit.size() || *end != ' ') return out;
  std::string_view name = unit.substr(static_cast<std::size_t>(end - unit.data()) + 1);
  name = name.substr(0, name.find(','));
  if (name.empty() || scale == 1.0) return out;
  // 1.0 speeds and loads keep their direction in bit 10.
  const bool dir_bit = item.unit.find("bit 10") != std::string_view::npos;
  double x = static_cast<double>(dir_bit ? (v & 0x3FF) : v) * scale;
  if (dir_bit && (v & 0x400)) x = -x;
  return out + fmt::format(" ({:.4g} {})", x, name);
}

const dxl::ControlItem* findItem(const ModelInfo& m, const std::string& name) {
  const dxl::ControlItem* item = m.find(name);
  if (!item) {
    std::string names;
    for (const dxl::ControlItem& c : m.items) names += (names.empty() ? "" : ", ") + std::string(c.name);
    spdlog::error("the {} has no item '{}'; it has: {}", m.name, name, names);
  }
  return item;
}

int failure(const Reply& r, const std::string& doing) {
  std::string hint;
  if (r.error.has(dxl::ServoFault::Access)) hint = " (EEPROM items can only be written with torque_enable = 0)";
  spdlog::error("{}: {}: {}{}", doing, dxl::errcName(r.code), r.detail, hint);
  return kExitFailure;
}

/// Finds the servo of --id and its model; logs why not.
std::optional<Found> target(dxl::Transport& port, const ServoOptions& o) {
  if (o.id < 0 || o.id > 252) {
    spdlog::error("--id {} is not a servo id (0 .. 252)", o.id);
    return std::nullopt;
  }
  std::string why;
  const std::optional<Found> f = identify(port, o, static_cast<std::uint8_t>(o.id), &why);
  if (!f) {
    spdlog::error("no servo answers at id {} on {} at {} bps{}; try `goalkeeper servo scan --port {} --baud B`", o.id,
                  o.port, o.baud, why, o.port);
  } else if (!f->model) {
    spdlog::error("id {} is model number {} (protocol {}), which this tool has no control table for", o.id,
                  f->model_number, dxl::protocolName(f->protocol));
    return std::nullopt;
  }
  return f;
}

int scan(const ServoOptions& o) {
  auto port = openPort(o);
  int found = 0;
  for (Protocol p : protocols(o.protocol)) {
    Client c(*port, p, clientOptions(o));
    std::vector<std::uint8_t> ids;
    if (p == Protocol::V1) {
      for (int id = 0; id <= std::min(o.max_id, 253); ++id) {
        if (c.ping(static_cast<std::uint8_t>(id)).answered()) ids.push_back(static_cast<std::uint8_t>(id));
      }
    } else {
      for (const Reply& r : c.broadcastPing()) ids.push_back(r.id);
    }
    for (std::uint8_t id : ids) {
      ServoOptions one = o;
      one.protocol = p == Protocol::V1 ? "1" : "2";
      if (const std::optional<Found> f = identify(*port, one, id)) {
        std::printf("id %d: %s, protocol %s\n", id, modelText(*f).c_str(), std::string(dxl::protocolName(p)).c_str());
        ++found;
      }
    }
  }
  std::fflush(stdout);
  if (found == 0) {
    spdlog::error("no servo answered on {} at {} bps (protocol {}); check power, wiring and baud", o.port, o.baud,
                  o.protocol);
    return kExitFailure;
  }
  return kExitOk;
}

int readItem(const ServoOptions& o) {
  auto port = openPort(o);
  const std::optional<Found> f = target(*port, o);
  if (!f) return kExitFailure;
  const dxl::ControlItem* item = findItem(*f->model, o.item);
  if (!item) return kExitUsage;
  Client c(*port, f->protocol, clientOptions(o));
  std::int64_t v = 0;
  const Reply r = c.readItem(static_cast<std::uint8_t>(o.id), *item, v);
  if (r.data.size() != item->size) return failure(r, fmt::format("reading {} of id {}", o.item, o.id));
  if (!r.ok()) spdlog::warn("id {} reports {}", o.id, r.error.describe());
  std::printf("%s = %s\n", item->name.data(), valueText(*item, v).c_str());
  return kExitOk;
}

std::optional<std::int64_t> parseInt(const std::string& s) {
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

int writeValue(dxl::Transport& port, const ServoOptions& o, const Found& f, const dxl::ControlItem& item,
               std::int64_t v) {
  Client c(port, f.protocol, clientOptions(o));
  const Reply r = c.writeItem(static_cast<std::uint8_t>(o.id), item, v);
  if (r.code == dxl::Errc::InvalidArgument) {
    spdlog::error("{}", r.detail);
    return kExitUsage;
  }
  if (!r.ok()) return failure(r, fmt::format("writing {} = {} to id {}", item.name, v, o.id));
  return kExitOk;
}

int writeItem(const ServoOptions& o) {
  auto port = openPort(o);
  const std::optional<Found> f = target(*port, o);
  if (!f) return kExitFailure;
  const dxl::ControlItem* item = findItem(*f->model, o.item);
  if (!item) return kExitUsage;
  const std::optional<std::int64_t> v = parseInt(o.value);
  if (!v) {
    spdlog::error("'{}' is not a whole number", o.value);
    return kExitUsage;
  }
  const int code = writeValue(*port, o, *f, *item, *v);
  if (code == kExitOk) std::printf("%s = %s\n", item->name.data(), valueText(*item, *v).c_str());
  return code;
}

int setId(const ServoOptions& o) {
  auto port = openPort(o);
  const std::optional<Found> f = target(*port, o);
  if (!f) return kExitFailure;
  if (o.new_id < 0 || o.new_id > f->model->item("id").max) {
    spdlog::error("{} is not an id the {} takes (0 .. {})", o.new_id, f->model->name, f->model->item("id").max);
    return kExitUsage;
  }
  if (o.new_id != o.id && identify(*port, o, static_cast<std::uint8_t>(o.new_id))) {
    spdlog::error("id {} is taken: two servos with one id garble each other's replies", o.new_id);
    return kExitFailure;
  }
  const int code = writeValue(*port, o, *f, f->model->item("id"), o.new_id);
  if (code != kExitOk) return code;
  if (!identify(*port, o, static_cast<std::uint8_t>(o.new_id))) {
    spdlog::error("id {} was written but nothing answers at id {}", o.id, o.new_id);
    return kExitFailure;
  }
  std::printf("id %d -> %d\n", o.id, o.new_id);
  return kExitOk;
}

int setBaud(const ServoOptions& o) {
  auto port = openPort(o);
  const std::optional<Found> f = target(*port, o);
  if (!f) return kExitFailure;
  const std::optional<int> reg = dxl::baudRegisterFor(*f->model, o.new_baud);
  if (!reg) {
    spdlog::error("the {} cannot run at {} bps (within 3 %)", f->model->name, o.new_baud);
    return kExitUsage;
  }
  const int code = writeValue(*port, o, *f, f->model->item("baud_rate"), *reg);
  if (code != kExitOk) return code;
  if (!port->setBaud(o.new_baud)) {
    spdlog::error("the servo now runs at {} bps but {} cannot: {}", o.new_baud, o.port, port->lastError());
    return kExitFailure;
  }
  if (!identify(*port, o, static_cast<std::uint8_t>(o.id))) {
    spdlog::error("baud_rate = {} was written but id {} does not answer at {} bps", *reg, o.id, o.new_baud);
    return kExitFailure;
  }
  std::printf("id %d: %d -> %d bps (baud_rate = %d)\n", o.id, o.baud, o.new_baud, *reg);
  return kExitOk;
}

int items(const ServoOptions& o) {
  const ModelInfo* m = dxl::findModelByKey(o.model);
  if (!m) {
    spdlog::error("unknown model '{}': ax12, mx28 or mx28v2", o.model);
    return kExitUsage;
  }
  std::printf("%s (model number %d, protocol %s)\n", m->name.data(), m->model_number,
              std::string(dxl::protocolName(m->protocol)).c_str());
  for (const dxl::ControlItem& c : m->items) {
    std::printf("  %3d  %d  %-2s  %-24s  %ld .. %ld  initial %ld  %s\n", c.address, c.size,
                c.writable() ? "RW" : "R", c.name.data(), static_cast<long>(c.min), static_cast<long>(c.max),
                static_cast<long>(c.initial), c.unit.data());
  }
  return kExitOk;
}

// --- servo home -------------------------------------------------------------

/// The stop signal taken (SIGINT, SIGTERM), 0 while none. The handler only stores it.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void onStopSignal(int sig) { g_stop_signal = sig; }

/// SIGINT and SIGTERM set g_stop_signal while this lives; the old handlers come back after.
class StopSignals {
public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: a sleep between cycles ends at the signal
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

const char* signalName(int sig) { return sig == SIGINT ? "SIGINT" : (sig == SIGTERM ? "SIGTERM" : "a signal"); }

/// Degrees, all three joints, for messages.
std::string degText(const JointAngles& q) {
  return fmt::format("({:.1f}, {:.1f}, {:.1f}) deg", radToDeg(q.shoulder), radToDeg(q.elbow), radToDeg(q.wrist));
}

/// Degrees: a joint this close to its goal has arrived (goals are whole ticks, 0.29 deg on the AX-12A).
constexpr double kArrivedDeg = 1.0;
/// Seconds a move to the ready or home pose may take before it counts as stuck (a blocked joint).
constexpr double kMoveTimeout = 5.0;

enum class MoveEnd { Reached, Interrupted, Failed };

using SteadyClock = std::chrono::steady_clock;

double secondsSince(SteadyClock::time_point t0) {
  return std::chrono::duration<double>(SteadyClock::now() - t0).count();
}

/// Sends the goals once through the controller (joint limits and keep-out zones checked),
/// then reads positions every control period until every joint is within kArrivedDeg. A
/// stop signal ends the wait when `interruptible`. Logs why it failed.
MoveEnd moveTo(ArmController& arm, const JointAngles& goal, const char* name, double period, bool interruptible) {
  spdlog::info("moving to the {} pose {}", name, degText(goal));
  ArmStatus s = arm.moveJoints(goal);
  if (s.code == ArmStatusCode::KeepOut) {
    spdlog::error("the move from {} to the {} pose is refused: {}; move the arm by hand", degText(s.q_present), name,
                  s.detail);
    return MoveEnd::Failed;
  }
  if (s.code == ArmStatusCode::JointLimit) {
    spdlog::error("the {} pose {} is beyond the joint limits", name, degText(goal));
    return MoveEnd::Failed;
  }
  const auto t0 = SteadyClock::now();
  for (;;) {
    if (s.code == ArmStatusCode::BusError) {
      spdlog::error("moving to the {} pose: {}", name, s.bus.detail);
      return MoveEnd::Failed;
    }
    double worst = 0.0;
    for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(radToDeg(s.q_present[i] - goal[i])));
    if (worst < kArrivedDeg) {
      spdlog::info("at the {} pose {}", name, degText(s.q_present));
      return MoveEnd::Reached;
    }
    if (interruptible && g_stop_signal != 0) return MoveEnd::Interrupted;
    if (secondsSince(t0) > kMoveTimeout) {
      spdlog::error("the arm did not reach the {} pose {} within {} s: it is at {}", name, degText(goal), kMoveTimeout,
                    degText(s.q_present));
      return MoveEnd::Failed;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(period));
    s = arm.cycle(std::nullopt);  // reads only: servo errors (overload, ...) come back in the status
  }
}

/// After a failure: every servo that hears it goes limp. Logs what it could not switch off.
void torqueOffAfterFailure(dxl::DynamixelServoBus& bus) {
  const BusResult r = bus.setTorque(false);
  if (r.ok()) {
    spdlog::warn("torque off on every joint; the arm is limp");
  } else {
    spdlog::error("switching torque off: {}; cut the servo power", r.detail);
  }
}

/// `servo home`: bring-up, the ready pose, hold until a stop signal or --seconds, then
/// the home pose and torque off.
int home(const ServoOptions& o) {
  Config config;
  try {
    config = loadConfig(o.config_path, o.sets);
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    return kExitUsage;
  }
  const ArmConfig& a = config.arm;
  const JointAngles home_q = homeAngles(a);
  if (!JointLimits::from(a).contains(home_q)) {
    spdlog::error("arm.home {} is beyond the joint limits", degText(home_q));
    return kExitUsage;
  }
  if (const std::optional<KeepOutViolation> v = keepOutViolation(a, home_q)) {
    spdlog::error("arm.home {} is in a keep-out zone: {}", degText(home_q), v->what);
    return kExitUsage;
  }
  if (o.seconds < 0.0) {
    spdlog::error("--seconds {} is negative", o.seconds);
    return kExitUsage;
  }

  auto port = openPort(o);
  dxl::DynamixelBusOptions bus_options;
  bus_options.mx28_protocol = o.protocol == "2" ? Protocol::V2 : Protocol::V1;
  bus_options.client = clientOptions(o);
  std::unique_ptr<dxl::DynamixelServoBus> bus;
  std::unique_ptr<ArmController> arm;
  try {
    bus = std::make_unique<dxl::DynamixelServoBus>(*port, a, bus_options);
    arm = std::make_unique<ArmController>(a, *bus);
  } catch (const std::invalid_argument& e) {
    spdlog::error("{}", e.what());
    return kExitUsage;
  }
  const std::optional<JointAngles> ready = arm->readyAngles();
  if (!ready) {
    spdlog::error("arm.ready ({}, {}) m facing {} deg is out of reach, beyond the joint limits or in a keep-out zone",
                  a.ready.x, a.ready.y, a.ready.heading_deg);
    return kExitUsage;
  }

  // Taken from here on, so that a Ctrl-C during bring-up still ends in the shutdown path.
  const StopSignals signals;
  const double period = 1.0 / a.control_rate;
  spdlog::info("bring-up on {} at {} bps", o.port, o.baud);
  if (const BusResult r = bus->connect(); !r.ok()) {
    spdlog::error("bring-up failed: {}", r.detail);
    torqueOffAfterFailure(*bus);
    return kExitFailure;
  }
  spdlog::info("torque on: shoulder, elbow and wrist");

  MoveEnd end = moveTo(*arm, *ready, "ready", period, true);
  if (end == MoveEnd::Failed) {
    torqueOffAfterFailure(*bus);
    return kExitFailure;
  }
  if (end == MoveEnd::Reached) {
    if (o.seconds > 0.0) {
      spdlog::info("holding the ready pose for {} s (Ctrl-C to stop sooner)", o.seconds);
    } else {
      spdlog::info("holding the ready pose; Ctrl-C to home and stop");
    }
    const auto t0 = SteadyClock::now();
    while (g_stop_signal == 0 && !(o.seconds > 0.0 && secondsSince(t0) >= o.seconds)) {
      std::this_thread::sleep_for(std::chrono::duration<double>(period));
      const ArmStatus s = arm->cycle(std::nullopt);
      if (s.code == ArmStatusCode::BusError) {
        spdlog::error("holding the ready pose: {}", s.bus.detail);
        torqueOffAfterFailure(*bus);
        return kExitFailure;
      }
    }
  }
  if (g_stop_signal != 0) {
    spdlog::info("{}: homing, then torque off (again to stop where it stands)", signalName(g_stop_signal));
  } else {
    spdlog::info("{} s up: homing, then torque off", o.seconds);
  }

  // A second signal during homing skips the rest of it: torque off where the arm stands.
  g_stop_signal = 0;
  end = moveTo(*arm, home_q, "home", period, true);
  if (end == MoveEnd::Failed) {
    torqueOffAfterFailure(*bus);
    return kExitFailure;
  }
  if (end == MoveEnd::Interrupted) spdlog::warn("{} again: homing cut short", signalName(g_stop_signal));
  if (const BusResult r = bus->setTorque(false); !r.ok()) {
    spdlog::error("switching torque off: {}; cut the servo power", r.detail);
    return kExitFailure;
  }
  spdlog::info("torque off; stopped");
  return kExitOk;
}

int emulate(const ServoOptions& o) {
  dxl::EmulatedBus bus(o.baud);
  std::stringstream list(o.models);
  std::string entry;
  while (std::getline(list, entry, ',')) {
    const std::size_t colon = entry.find(':');
    const ModelInfo* m = dxl::findModelByKey(entry.substr(0, colon));
    const std::optional<std::int64_t> id =
        colon == std::string::npos ? std::nullopt : parseInt(entry.substr(colon + 1));
    if (!m || !id || *id < 0 || *id > m->item("id").max) {
      spdlog::error("--models: '{}' is not model:id (models ax12, mx28, mx28v2; ids 0 .. 252)", entry);
      return kExitUsage;
    }
    const std::optional<int> reg = dxl::baudRegisterFor(*m, o.baud);
    if (!reg) {
      spdlog::error("--models: the {} cannot run at {} bps", m->name, o.baud);
      return kExitUsage;
    }
    bus.add(m->kind, static_cast<std::uint8_t>(*id)).setValue("baud_rate", *reg);
  }
  if (bus.servos().empty()) {
    spdlog::error("--models: no servos given");
    return kExitUsage;
  }
  // --fault ID:KIND[@S]: a hardware fault (until the emulator stops) or lost replies from S s on.
  struct Fault {
    std::uint8_t id;
    std::string kind;
    double at;
    bool done;
  };
  std::vector<Fault> faults;
  for (const std::string& f : o.faults) {
    const std::size_t colon = f.find(':');
    const std::size_t at = f.find('@');
    // -1 for "no id": GCC 12 at -O3 misreads an optional built by a conditional as maybe uninitialised.
    const std::int64_t id = colon == std::string::npos ? -1 : parseInt(f.substr(0, colon)).value_or(-1);
    const std::string kind =
        colon == std::string::npos ? "" : f.substr(colon + 1, at == std::string::npos ? at : at - colon - 1);
    double when = 0.0;
    bool when_ok = true;
    if (at != std::string::npos) {
      const std::string t = f.substr(at + 1);
      const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), when);
      when_ok = ec == std::errc() && end == t.data() + t.size() && when >= 0.0;
    }
    // Every fault the emulator models (dxl::HardwareFault, dxl::ReplyFault).
    const bool known = kind == "overload" || kind == "overheating" || kind == "voltage" || kind == "noreply" ||
                       kind == "badchecksum" || kind == "dropbyte";
    if (id < 0 || id > 252 || !bus.servo(static_cast<std::uint8_t>(id)) || !known || !when_ok) {
      spdlog::error("--fault: '{}' is not ID:KIND[@SECONDS] with an emulated id and KIND overload, overheating, "
                    "voltage, noreply, badchecksum or dropbyte",
                    f);
      return kExitUsage;
    }
    faults.push_back({static_cast<std::uint8_t>(id), kind, when, false});
  }
  // Ctrl-C and SIGTERM are taken with sigtimedwait; block them before the emulator's
  // thread starts so that it inherits the mask and the signal comes here.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  std::unique_ptr<dxl::PtyEmulator> pty;
  try {
    pty = std::make_unique<dxl::PtyEmulator>(bus);
  } catch (const std::runtime_error& e) {
    spdlog::error("{}", e.what());
    return kExitFailure;
  }
  std::printf("%s\n", pty->path().c_str());
  std::fflush(stdout);
  spdlog::info("{} emulated servos at {} bps on {}; Ctrl-C to stop", bus.servos().size(), o.baud, pty->path());
  const double step = 0.05;  // s, how often --seconds and the faults' times are checked
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    timespec ts{0, static_cast<long>(step * 1e9)};
    if (sigtimedwait(&stop_signals, nullptr, &ts) > 0) break;
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (Fault& f : faults) {
      if (f.done || waited < f.at) continue;
      f.done = true;
      pty->withBus([&](dxl::EmulatedBus& b) {
        dxl::EmulatedServo* servo = b.servo(f.id);
        if (!servo) return;  // its id was rewritten since
        if (f.kind == "noreply") servo->injectReplyFault(dxl::ReplyFault::NoReply, -1);
        if (f.kind == "badchecksum") servo->injectReplyFault(dxl::ReplyFault::BadChecksum, -1);
        if (f.kind == "dropbyte") servo->injectReplyFault(dxl::ReplyFault::DropByte, -1);
        if (f.kind == "overload") servo->setHardwareFault(dxl::HardwareFault::Overload);
        if (f.kind == "overheating") servo->setHardwareFault(dxl::HardwareFault::Overheating);
        if (f.kind == "voltage") servo->setHardwareFault(dxl::HardwareFault::InputVoltage);
      });
      spdlog::info("fault injected: id {} {}", f.id, f.kind);
    }
    if (o.seconds > 0.0 && waited >= o.seconds) break;
  }
  pty->stop();
  return kExitOk;
}

void addPortOptions(CLI::App* cmd, ServoOptions& o) {
  cmd->add_option("--port", o.port, "serial port of the bus, e.g. /dev/ttyUSB0")->required();
  cmd->add_option("--baud", o.baud, "bits/s")->capture_default_str();
  cmd->add_option("--protocol", o.protocol, "1, 2, or auto (try both)")
      ->check(CLI::IsMember({"1", "2", "auto"}))
      ->capture_default_str();
  cmd->add_option("--timeout-ms", o.timeout_ms, "ms added to every reply timeout beyond the byte times")
      ->capture_default_str();
}

}  // namespace

CLI::App* addServoCommand(CLI::App& app, ServoOptions& o) {
  CLI::App* servo = app.add_subcommand("servo", "Dynamixel bench tools: scan, read, write, set-id, set-baud, items, home, emulate");
  servo->require_subcommand(1);
  const auto named = [&o](CLI::App* cmd) {
    cmd->callback([&o, cmd] { o.command = cmd->get_name(); });
    return cmd;
  };

  CLI::App* scan_cmd = named(servo->add_subcommand("scan", "list the servos on the bus: id, model, protocol"));
  addPortOptions(scan_cmd, o);
  scan_cmd->add_option("--max-id", o.max_id, "highest id to PING on protocol 1.0")->capture_default_str();

  CLI::App* read_cmd = named(servo->add_subcommand("read", "read one control table item, e.g. present_position"));
  addPortOptions(read_cmd, o);
  read_cmd->add_option("--id", o.id, "servo id")->required();
  read_cmd->add_option("item", o.item, "item name in snake_case (see `servo items`)")->required();

  CLI::App* write_cmd = named(servo->add_subcommand("write", "write one control table item, e.g. goal_position 2048"));
  addPortOptions(write_cmd, o);
  write_cmd->add_option("--id", o.id, "servo id")->required();
  write_cmd->add_option("item", o.item, "item name in snake_case (see `servo items`)")->required();
  write_cmd->add_option("value", o.value, "value in register units")->required();

  CLI::App* id_cmd = named(servo->add_subcommand("set-id", "give a servo a new id"));
  addPortOptions(id_cmd, o);
  id_cmd->add_option("--id", o.id, "servo id now")->required();
  id_cmd->add_option("new_id", o.new_id, "id to give it")->required();

  CLI::App* baud_cmd = named(servo->add_subcommand("set-baud", "move a servo to another baud rate"));
  addPortOptions(baud_cmd, o);
  baud_cmd->add_option("--id", o.id, "servo id")->required();
  baud_cmd->add_option("new_baud", o.new_baud, "bits/s to move it to, e.g. 1000000")->required();

  CLI::App* items_cmd = named(servo->add_subcommand("items", "print a model's control table"));
  items_cmd->add_option("model", o.model, "ax12, mx28 or mx28v2")->required();

  CLI::App* emu_cmd = named(servo->add_subcommand(
      "emulate", "run emulated servos on a pseudo-terminal; prints its path as the first line"));
  emu_cmd->add_option("--models", o.models, "model:id list, e.g. mx28:1,mx28:2,ax12:3 (mx28v2 for 2.0 firmware)")
      ->required();
  emu_cmd->add_option("--baud", o.baud, "bits/s the servos are set to")->capture_default_str();
  emu_cmd->add_option("--seconds", o.seconds, "stop after this long (default: at Ctrl-C)");
  emu_cmd->add_option("--fault", o.faults,
                      "ID:KIND[@S]: from S seconds (default 0) id ID has KIND: overload, overheating, voltage "
                      "(hardware errors in its status), noreply (its replies are lost), badchecksum (its replies' "
                      "checksum is wrong) or dropbyte (a byte of each reply is lost); repeatable")
      ->take_all()
      ->allow_extra_args(false);

  CLI::App* home_cmd = named(servo->add_subcommand(
      "home", "bring the arm up, move to arm.ready and hold; at Ctrl-C (or --seconds) move to arm.home, torque off"));
  addPortOptions(home_cmd, o);
  home_cmd->add_option("--config", o.config_path, "YAML configuration file (default: built-in defaults)");
  home_cmd->add_option("--set", o.sets, "override one key, e.g. --set arm.ready.x=0.12 (repeatable)")
      ->take_all()
      ->allow_extra_args(false);
  home_cmd->add_option("--seconds", o.seconds, "hold the ready pose this long, then home (default: until Ctrl-C)");
  return servo;
}

int runServo(const ServoOptions& o) {
  try {
    if (o.command == "scan") return scan(o);
    if (o.command == "read") return readItem(o);
    if (o.command == "write") return writeItem(o);
    if (o.command == "set-id") return setId(o);
    if (o.command == "set-baud") return setBaud(o);
    if (o.command == "items") return items(o);
    if (o.command == "emulate") return emulate(o);
    if (o.command == "home") return home(o);
  } catch (const std::runtime_error& e) {  // opening the port
    spdlog::error("{}", e.what());
    return kExitFailure;
  }
  return kExitUsage;
}

}  // namespace gk::app
