// The client against the emulated servos in memory: every instruction, every error
// path, and the wire timing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "gk/drivers/dynamixel/client.hpp"
#include "gk/drivers/dynamixel/emulator.hpp"
#include "gk/drivers/dynamixel/memory_transport.hpp"
#include "gk/drivers/dynamixel/protocol1.hpp"
#include "gk/drivers/dynamixel/protocol2.hpp"

namespace gk::dxl {
namespace {

using Bytes = std::vector<std::uint8_t>;

/// One servo of each kind at 1 Mbps: AX-12A id 3, MX-28 (1.0) ids 1 and 2, MX-28 (2.0) id 4.
struct Bench {
  EmulatedBus bus{1'000'000};
  InMemoryTransport link{bus};
  Client c1{link, Protocol::V1};
  Client c2{link, Protocol::V2};

  Bench() {
    for (auto [kind, id] : {std::pair{ModelKind::MX28, 1}, {ModelKind::MX28, 2}, {ModelKind::AX12A, 3},
                            {ModelKind::MX28V2, 4}}) {
      EmulatedServo& s = bus.add(kind, static_cast<std::uint8_t>(id));
      s.setValue("baud_rate", *baudRegisterFor(s.model(), 1'000'000));
    }
  }
  EmulatedServo& servo(int id) { return *bus.servo(static_cast<std::uint8_t>(id)); }
  std::int64_t read(Client& c, int id, std::string_view item) {
    std::int64_t v = -1;
    const Reply r = c.readItem(static_cast<std::uint8_t>(id), servo(id).model().item(item), v);
    EXPECT_TRUE(r.ok()) << r.detail;
    return v;
  }
};

/// Sends raw bytes and parses the one status that comes back.
std::optional<StatusPacket> exchange(Bench& b, Protocol p, const Bytes& packet) {
  b.link.discardInput();
  if (!b.link.write(packet)) return std::nullopt;
  PacketParser parser(p);
  std::uint8_t buf[64];
  for (int k = 0; k < 10; ++k) {
    const ReadResult rr = b.link.read(buf, 0.01);
    if (rr.status != IoStatus::Ok) break;
    parser.feed(std::span(buf, rr.count));
    while (auto ev = parser.next()) {
      if (ev->kind == ParseEvent::Kind::Packet) return asStatus(p, ev->frame);
    }
  }
  return std::nullopt;
}

TEST(Emulator, PingAndModelNumbers) {
  Bench b;
  EXPECT_TRUE(b.c1.ping(1).ok());
  EXPECT_TRUE(b.c1.ping(3).ok());
  EXPECT_EQ(b.c1.ping(4).code, Errc::NoReply);  // a 2.0 servo ignores 1.0 packets
  const Reply p = b.c2.ping(4);
  ASSERT_TRUE(p.ok()) << p.detail;
  EXPECT_EQ(getLe(std::span(p.data).first(2)), 30U);
  EXPECT_EQ(b.c2.ping(1).code, Errc::NoReply);
  EXPECT_EQ(b.read(b.c1, 1, "model_number"), 29);
  EXPECT_EQ(b.read(b.c1, 3, "model_number"), 12);
  EXPECT_EQ(b.read(b.c2, 4, "model_number"), 30);
  EXPECT_EQ(b.c1.ping(9).code, Errc::NoReply);
}

TEST(Emulator, BroadcastPing2FindsEveryServo) {
  Bench b;
  b.bus.add(ModelKind::MX28V2, 7).setValue("baud_rate", 3);
  const std::vector<Reply> found = b.c2.broadcastPing();
  ASSERT_EQ(found.size(), 2U);
  EXPECT_EQ(found[0].id, 4);
  EXPECT_EQ(found[1].id, 7);
  EXPECT_EQ(b.c1.broadcastPing().front().code, Errc::Unsupported);
}

TEST(Emulator, WriteReadBackAndItemChecks) {
  Bench b;
  for (auto [client, id] : {std::pair{&b.c1, 1}, {&b.c1, 3}, {&b.c2, 4}}) {
    const ModelInfo& m = b.servo(id).model();
    EXPECT_TRUE(client->writeItem(static_cast<std::uint8_t>(id), m.item("led"), 1).ok());
    EXPECT_EQ(b.read(*client, id, "led"), 1);
    EXPECT_TRUE(client->writeItem(static_cast<std::uint8_t>(id), m.item("return_delay_time"), 0).ok());
    EXPECT_EQ(b.read(*client, id, "return_delay_time"), 0);
    // Refused before anything is sent.
    EXPECT_EQ(client->writeItem(static_cast<std::uint8_t>(id), m.item("present_position"), 1).code, Errc::InvalidArgument);
    EXPECT_EQ(client->writeItem(static_cast<std::uint8_t>(id), m.item("led"), 2).code, Errc::InvalidArgument);
  }
}

TEST(Emulator, ServoRefusalsComeBackAsTypedErrors) {
  Bench b;
  // Out of range: torque_enable = 2, sent raw past the client's checks.
  const Bytes two{2};
  Reply r = b.c1.write(1, 24, two);
  EXPECT_EQ(r.code, Errc::ServoError);
  EXPECT_TRUE(r.error.has(ServoFault::Range));
  r = b.c2.write(4, 64, two);
  EXPECT_TRUE(r.error.has(ServoFault::DataRange)) << r.detail;
  // Read-only and undefined addresses.
  r = b.c1.write(1, 36, two);
  EXPECT_TRUE(r.error.has(ServoFault::Range));
  r = b.c2.write(4, 132, Bytes{0, 0, 0, 0});
  EXPECT_TRUE(r.error.has(ServoFault::Access));
  // 2.0: half of a 4-byte item.
  r = b.c2.write(4, 116, Bytes{0, 8});
  EXPECT_TRUE(r.error.has(ServoFault::DataLength));
  // 2.0: EEPROM with the torque on.
  ASSERT_TRUE(b.c2.writeItem(4, b.servo(4).model().item("torque_enable"), 1).ok());
  r = b.c2.writeItem(4, b.servo(4).model().item("return_delay_time"), 0);
  EXPECT_TRUE(r.error.has(ServoFault::Access));
  // A goal outside the angle limits.
  ASSERT_TRUE(b.c1.writeItem(1, b.servo(1).model().item("ccw_angle_limit"), 3000).ok());
  r = b.c1.writeItem(1, b.servo(1).model().item("goal_position"), 3500);
  EXPECT_TRUE(r.error.has(ServoFault::AngleLimit));
  ASSERT_TRUE(b.c2.writeItem(4, b.servo(4).model().item("torque_enable"), 0).ok());
  ASSERT_TRUE(b.c2.writeItem(4, b.servo(4).model().item("max_position_limit"), 3000).ok());
  r = b.c2.writeItem(4, b.servo(4).model().item("goal_position"), 3500);
  EXPECT_TRUE(r.error.has(ServoFault::DataLimit));
  // Reading past the table.
  r = b.c1.read(3, 45, 10);
  EXPECT_EQ(r.code, Errc::ServoError);
  // An instruction the servo does not know, and ACTION with nothing registered.
  const auto st = exchange(b, Protocol::V1, p1::encode(1, 0x44, {}));
  ASSERT_TRUE(st);
  EXPECT_TRUE(st->error.has(ServoFault::Instruction));
  const auto st2 = exchange(b, Protocol::V2, p2::instruction(4, 0x44, {}));
  ASSERT_TRUE(st2);
  EXPECT_TRUE(st2->error.has(ServoFault::Instruction));
  r = b.c1.action(1);
  EXPECT_TRUE(r.error.has(ServoFault::Instruction));
  r = b.c2.action(4);
  EXPECT_TRUE(r.error.has(ServoFault::Instruction));
}

TEST(Emulator, RegWriteWaitsForAction) {
  Bench b;
  const ControlItem& led = b.servo(2).model().item("led");
  ASSERT_TRUE(b.c1.regWrite(2, led.address, Bytes{1}).ok());
  EXPECT_EQ(b.read(b.c1, 2, "led"), 0);
  EXPECT_EQ(b.read(b.c1, 2, "registered"), 1);
  EXPECT_TRUE(b.c1.action().ok());  // broadcast: no reply expected
  EXPECT_EQ(b.read(b.c1, 2, "led"), 1);
  EXPECT_EQ(b.read(b.c1, 2, "registered"), 0);
}

TEST(Emulator, SyncWriteBulkReadAndSyncRead) {
  Bench b;
  for (int id : {1, 2}) ASSERT_TRUE(b.c1.writeItem(static_cast<std::uint8_t>(id), b.servo(id).model().item("led"), 1).ok());
  const Bytes ids{1, 2, 3};
  const Bytes speeds{0x10, 0x00, 0x20, 0x00, 0x30, 0x00};
  EXPECT_TRUE(b.c1.syncWrite(32, 2, ids, speeds).ok());
  EXPECT_EQ(b.read(b.c1, 1, "moving_speed"), 0x10);
  EXPECT_EQ(b.read(b.c1, 2, "moving_speed"), 0x20);
  EXPECT_EQ(b.read(b.c1, 3, "moving_speed"), 0x30);

  const ReadRequest reqs[] = {{1, 32, 2}, {2, 25, 1}};
  const auto got = b.c1.bulkRead(reqs);
  ASSERT_EQ(got.size(), 2U);
  EXPECT_TRUE(got[0].ok() && got[1].ok());
  EXPECT_EQ(getLe(got[0].data), 0x10U);
  EXPECT_EQ(got[1].data, Bytes{1});

  // The AX-12A has no BULK_READ, and the servo after it waits on it for ever.
  const ReadRequest with_ax[] = {{1, 36, 2}, {3, 36, 2}, {2, 36, 2}};
  const auto stalled = b.c1.bulkRead(with_ax);
  EXPECT_TRUE(stalled[0].ok());
  EXPECT_EQ(stalled[1].code, Errc::NoReply);
  EXPECT_EQ(stalled[2].code, Errc::NoReply);

  b.bus.add(ModelKind::MX28V2, 5).setValue("baud_rate", 3);
  const Bytes v2ids{4, 5};
  const auto sr = b.c2.syncRead(132, 4, v2ids);
  ASSERT_EQ(sr.size(), 2U);
  EXPECT_TRUE(sr[0].ok() && sr[1].ok());
  EXPECT_EQ(b.c1.syncRead(36, 2, ids).front().code, Errc::Unsupported);
}

TEST(Emulator, ReplyFaults) {
  Bench b;
  for (auto [client, id] : {std::pair{&b.c1, 1}, {&b.c2, 4}}) {
    EmulatedServo& s = b.servo(id);
    const auto id8 = static_cast<std::uint8_t>(id);
    s.injectReplyFault(ReplyFault::NoReply);
    EXPECT_EQ(client->ping(id8).code, Errc::NoReply);
    EXPECT_TRUE(client->ping(id8).ok());  // once only
    s.injectReplyFault(ReplyFault::BadChecksum, 2);
    EXPECT_EQ(client->ping(id8).code, Errc::CorruptReply);
    EXPECT_EQ(client->read(id8, 0, 2).code, Errc::CorruptReply);
    EXPECT_TRUE(client->ping(id8).ok());
    s.injectReplyFault(ReplyFault::DropByte);
    const Reply r = client->read(id8, 0, 2);
    EXPECT_EQ(r.code, Errc::CorruptReply) << r.detail;
    s.injectReplyFault(ReplyFault::NoReply, -1);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(client->ping(id8).code, Errc::NoReply);
    s.clearFaults();
    EXPECT_TRUE(client->ping(id8).ok());
  }
  EXPECT_GT(b.c1.stats().no_reply, 0U);
  EXPECT_GT(b.c1.stats().corrupt, 0U);
}

TEST(Emulator, HardwareFaultsReportAndShutDown) {
  Bench b;
  // 1.0: the error bits ride on every status; Shutdown (36 = overheating | overload) cuts the torque.
  ASSERT_TRUE(b.c1.writeItem(1, b.servo(1).model().item("torque_enable"), 1).ok());
  b.servo(1).setHardwareFault(HardwareFault::Overload);
  Reply r = b.c1.ping(1);
  EXPECT_EQ(r.code, Errc::ServoError);
  EXPECT_TRUE(r.error.has(ServoFault::Overload));
  EXPECT_TRUE(r.error.hardware());
  // 1.0 shuts down through Torque Limit (34), not Torque Enable: goals are then stored, not
  // followed; once the fault clears, writing Torque Limit again brings the torque back.
  EXPECT_EQ(b.servo(1).value("torque_enable"), 1);
  EXPECT_EQ(b.servo(1).value("torque_limit"), 0);
  b.servo(1).clearFaults();
  const ModelInfo& m1 = b.servo(1).model();
  ASSERT_TRUE(b.c1.writeItem(1, m1.item("goal_position"), 1024).ok());
  for (int k = 0; k < 500; ++k) b.bus.step(b.link.now() + k * 1e-3, 1e-3);
  EXPECT_EQ(b.servo(1).value("present_position"), 2048);
  ASSERT_TRUE(b.c1.writeItem(1, m1.item("torque_limit"), 1023).ok());
  ASSERT_TRUE(b.c1.writeItem(1, m1.item("goal_position"), 1024).ok());
  for (int k = 0; k < 1000; ++k) b.bus.step(b.link.now() + k * 1e-3, 1e-3);
  EXPECT_EQ(b.read(b.c1, 1, "present_position"), 1024);
  b.servo(3).setHardwareFault(HardwareFault::Overheating);
  std::int64_t temp = 0;
  r = b.c1.readItem(3, b.servo(3).model().item("present_temperature"), temp);
  EXPECT_TRUE(r.error.has(ServoFault::Overheating));
  EXPECT_EQ(temp, 71);  // above the AX-12A's 70 deg C limit
  b.servo(2).setHardwareFault(HardwareFault::InputVoltage);
  EXPECT_TRUE(b.c1.ping(2).error.has(ServoFault::InputVoltage));

  // 2.0: the alert bit, and Hardware Error Status names the fault.
  b.servo(4).setHardwareFault(HardwareFault::Overload);
  r = b.c2.ping(4);
  EXPECT_TRUE(r.error.has(ServoFault::Alert));
  std::int64_t hw = 0;
  b.c2.readItem(4, b.servo(4).model().item("hardware_error_status"), hw);
  EXPECT_EQ(hardwareErrorFaults(static_cast<std::uint8_t>(hw)), std::vector<ServoFault>{ServoFault::Overload});
  b.servo(4).clearFaults();
  EXPECT_TRUE(b.c2.reboot(4).ok());
  EXPECT_TRUE(b.c2.ping(4).ok());
}

TEST(Emulator, ChecksumErrorsFromTheMasterAreAnswered) {
  Bench b;
  Bytes bad = p1::ping(1);
  bad.back() ^= 0xFF;
  auto st = exchange(b, Protocol::V1, bad);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->id, 1);
  EXPECT_TRUE(st->error.has(ServoFault::InstructionChecksum));
  Bytes bad2 = p2::ping(4);
  bad2.back() ^= 0xFF;
  st = exchange(b, Protocol::V2, bad2);
  ASSERT_TRUE(st);
  EXPECT_TRUE(st->error.has(ServoFault::InstructionCrc));
  EXPECT_EQ(b.bus.stats().checksum_errors, 2U);
}

TEST(Emulator, ReturnDelayAndByteTimesSetTheBusTime) {
  Bench b;
  // PING at the default Return Delay Time 250 (500 us): 6 bytes out, 500 us, 6 bytes back.
  double t0 = b.link.now();
  ASSERT_TRUE(b.c1.ping(1).ok());
  EXPECT_NEAR(b.link.now() - t0, 6 * 10e-6 + 500e-6 + 6 * 10e-6, 1e-9);
  ASSERT_TRUE(b.c1.writeItem(1, b.servo(1).model().item("return_delay_time"), 0).ok());
  t0 = b.link.now();
  ASSERT_TRUE(b.c1.ping(1).ok());
  EXPECT_NEAR(b.link.now() - t0, 12 * 10e-6, 1e-9);
  // 2.0 READ of 4 bytes: 14 out, 15 back.
  t0 = b.link.now();
  ASSERT_TRUE(b.c2.read(4, 132, 4).ok());
  EXPECT_NEAR(b.link.now() - t0, 14 * 10e-6 + 500e-6 + 15 * 10e-6, 1e-9);
  // A servo that does not answer costs the instruction and then the whole timeout.
  t0 = b.link.now();
  EXPECT_EQ(b.c1.ping(77).code, Errc::NoReply);
  EXPECT_NEAR(b.link.now() - t0, 6 * 10e-6 + replyTimeout(1'000'000, 6, 6, 1, 508e-6, 10e-6), 1e-9);
}

TEST(Emulator, BaudAndIdChanges) {
  Bench b;
  EmulatedServo& s = b.servo(2);
  // Out of the box an MX-28 listens at 57 600 bps and does not hear 1 Mbps.
  s.setValue("baud_rate", 34);
  EXPECT_EQ(b.c1.ping(2).code, Errc::NoReply);
  b.link.setBaud(57'600);
  ASSERT_TRUE(b.c1.ping(2).ok());
  // The reply to the write still comes at the old speed, then it moves.
  ASSERT_TRUE(b.c1.writeItem(2, s.model().item("baud_rate"), 1).ok());
  EXPECT_EQ(b.c1.ping(2).code, Errc::NoReply);
  b.link.setBaud(1'000'000);
  ASSERT_TRUE(b.c1.ping(2).ok());
  // A new id answers from the old one, then from the new.
  const Reply r = b.c1.writeItem(2, s.model().item("id"), 9);
  EXPECT_TRUE(r.ok()) << r.detail;
  EXPECT_EQ(b.c1.ping(2).code, Errc::NoReply);
  EXPECT_TRUE(b.c1.ping(9).ok());
}

TEST(Emulator, StatusReturnLevel) {
  Bench b;
  const ModelInfo& m = b.servo(1).model();
  ASSERT_TRUE(b.c1.writeItem(1, m.item("status_return_level"), 1).ok());
  EXPECT_EQ(b.c1.writeItem(1, m.item("led"), 1).code, Errc::NoReply);  // applied, not answered
  std::int64_t led = 0;
  EXPECT_TRUE(b.c1.readItem(1, m.item("led"), led).ok());
  EXPECT_EQ(led, 1);
  b.servo(1).setValue("status_return_level", 0);
  EXPECT_EQ(b.c1.readItem(1, m.item("led"), led).code, Errc::NoReply);
  EXPECT_TRUE(b.c1.ping(1).ok());  // PING is always answered
}

TEST(Emulator, GoalsMoveTheServo) {
  Bench b;
  EmulatedServo& s = b.servo(1);
  const ModelInfo& m = s.model();
  ASSERT_TRUE(b.c1.writeItem(1, m.item("torque_enable"), 1).ok());
  EXPECT_EQ(b.read(b.c1, 1, "goal_position"), b.read(b.c1, 1, "present_position"));
  EXPECT_EQ(b.read(b.c1, 1, "present_position"), 2048);  // it starts centred
  ASSERT_TRUE(b.c1.writeItem(1, m.item("goal_position"), 1024).ok());
  // Run real motion time on the emulator (the bus clock only counts bus time).
  for (int k = 0; k < 1000; ++k) b.bus.step(b.link.now() + k * 1e-3, 1e-3);
  EXPECT_EQ(b.read(b.c1, 1, "present_position"), 1024);
  EXPECT_EQ(b.read(b.c1, 1, "moving"), 0);
  // Torque off: goals are stored, not followed.
  ASSERT_TRUE(b.c1.writeItem(1, m.item("torque_enable"), 0).ok());
  ASSERT_TRUE(b.c1.writeItem(1, m.item("goal_position"), 2000).ok());
  for (int k = 0; k < 200; ++k) b.bus.step(2.0 + k * 1e-3, 1e-3);
  EXPECT_EQ(b.read(b.c1, 1, "present_position"), 1024);
}

// The 2.0 Bus Watchdog (98, e-manual): armed at 5 (100 ms), a packet every 60 ms keeps the
// servo going; 150 ms of silence stops it where it is, mid-travel, sets -1 and makes the
// goal read-only (Data Range Error) until 0 is written; then goals move it again.
TEST(Emulator, BusWatchdogStopsASilentServo) {
  Bench b;
  EmulatedServo& s = b.servo(4);
  const ModelInfo& m = s.model();
  ASSERT_TRUE(b.c2.writeItem(4, m.item("torque_enable"), 1).ok());
  ASSERT_TRUE(b.c2.writeItem(4, m.item("bus_watchdog"), 5).ok());
  double t = b.link.now();
  const auto run = [&](double seconds) {  // motion time on the bus clock, no packets
    for (int i = 0; i < static_cast<int>(std::lround(seconds * 1e3)); ++i) {
      b.bus.step(t, 1e-3);
      t += 1e-3;
    }
    b.link.setClock(t);
  };
  for (int k = 0; k < 10; ++k) {
    run(0.06);
    ASSERT_TRUE(b.c2.ping(4).ok());
    t = b.link.now();
  }
  EXPECT_EQ(b.read(b.c2, 4, "bus_watchdog"), 5);
  t = b.link.now();
  ASSERT_TRUE(b.c2.writeItem(4, m.item("goal_position"), 3500).ok());  // 127 deg away: 0.4 s
  t = b.link.now();
  run(0.15);
  const std::int64_t stopped = s.value("present_position");
  EXPECT_GT(stopped, 2100);
  EXPECT_LT(stopped, 3300) << "it should have stopped mid-travel";
  run(0.5);
  EXPECT_NEAR(static_cast<double>(b.read(b.c2, 4, "present_position")), static_cast<double>(stopped), 40.0);
  EXPECT_EQ(b.read(b.c2, 4, "bus_watchdog"), -1);
  Reply r = b.c2.writeItem(4, m.item("goal_position"), 3500);
  EXPECT_TRUE(r.error.has(ServoFault::DataRange)) << r.detail;
  ASSERT_TRUE(b.c2.writeItem(4, m.item("bus_watchdog"), 0).ok());
  r = b.c2.writeItem(4, m.item("goal_position"), 3500);
  ASSERT_TRUE(r.ok()) << r.detail;
  t = b.link.now();
  run(1.0);
  EXPECT_EQ(b.read(b.c2, 4, "present_position"), 3500);
}

// Protocol 2.0 BULK_WRITE (0x93), the e-manual's own example packet byte for byte: id 1's
// Max Voltage Limit (32) to 160 and id 2's Temperature Limit (31) to 80. It was ignored.
// A packet naming an id twice, or cut short, writes nothing.
TEST(Emulator, BulkWriteAsTheEManualGivesIt) {
  EmulatedBus bus{1'000'000};
  InMemoryTransport link{bus};
  for (const int id : {1, 2}) {
    EmulatedServo& s = bus.add(ModelKind::MX28V2, static_cast<std::uint8_t>(id));
    s.setValue("baud_rate", *baudRegisterFor(s.model(), 1'000'000));
    s.setValue("max_voltage_limit", 120);
    s.setValue("temperature_limit", 70);
  }
  const Bytes golden{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x10, 0x00, 0x93, 0x01, 0x20, 0x00, 0x02,
                     0x00, 0xA0, 0x00, 0x02, 0x1F, 0x00, 0x01, 0x00, 0x50, 0xB7, 0x68};
  ASSERT_TRUE(link.write(golden));
  EXPECT_EQ(bus.stats().checksum_errors, 0U);
  EXPECT_EQ(bus.servo(1)->value("max_voltage_limit"), 160);
  EXPECT_EQ(bus.servo(2)->value("temperature_limit"), 80);
  // The same id twice: nothing is written.
  bus.servo(1)->setValue("temperature_limit", 70);
  ASSERT_TRUE(link.write(p2::instruction(kBroadcastId, inst::kBulkWrite,
                                         Bytes{0x01, 0x1F, 0x00, 0x01, 0x00, 0x41, 0x01, 0x1F, 0x00, 0x01, 0x00, 0x42})));
  EXPECT_EQ(bus.servo(1)->value("temperature_limit"), 70);
  // A length beyond the packet: nothing.
  ASSERT_TRUE(link.write(p2::instruction(kBroadcastId, inst::kBulkWrite, Bytes{0x01, 0x1F, 0x00, 0x04, 0x00, 0x41})));
  EXPECT_EQ(bus.servo(1)->value("temperature_limit"), 70);
}

// A broadcast FACTORY_RESET of everything (option 0xFF) is refused by MX(2.0) firmware 42
// and later (the emulated servos run 45): ids and baud stay. To one servo it is carried out,
// and firmware 41 still takes the broadcast.
TEST(Emulator, BroadcastFactoryResetOfEverythingIsRefused) {
  Bench b;
  b.servo(4).setValue("return_delay_time", 0);
  ASSERT_TRUE(b.link.write(p2::instruction(kBroadcastId, inst::kFactoryReset, Bytes{0xFF})));
  ASSERT_NE(b.bus.servo(4), nullptr) << "id 4 was reset to 1";
  EXPECT_EQ(b.servo(4).value("return_delay_time"), 0);
  const auto st = exchange(b, Protocol::V2, p2::instruction(4, inst::kFactoryReset, Bytes{0x02}));
  ASSERT_TRUE(st);
  EXPECT_TRUE(st->error.ok()) << st->error.describe();
  EXPECT_EQ(b.servo(4).value("return_delay_time"), 250);
  b.servo(4).setValue("firmware_version", 41);
  ASSERT_TRUE(b.link.write(p2::instruction(kBroadcastId, inst::kFactoryReset, Bytes{0xFF})));
  EXPECT_EQ(b.bus.servo(4), nullptr);
  EXPECT_NE(b.bus.servo(1), nullptr);  // the 1.0 servos did not hear it
}

// 1.0 Lock (47): once set, only 24..35 may be written (Lock itself included) until the
// power is cycled; a BULK_READ listing an id twice answers its first entry only.
TEST(Emulator, LockHoldsAndBulkReadAnswersAnIdOnce) {
  Bench b;
  const ModelInfo& m = b.servo(1).model();
  ASSERT_TRUE(b.c1.writeItem(1, m.item("lock"), 1).ok());
  EXPECT_TRUE(b.c1.writeItem(1, m.item("lock"), 0).error.has(ServoFault::Range));
  EXPECT_EQ(b.servo(1).value("lock"), 1);
  EXPECT_TRUE(b.c1.writeItem(1, m.item("punch"), 40).error.has(ServoFault::Range));
  EXPECT_TRUE(b.c1.writeItem(1, m.item("return_delay_time"), 0).error.has(ServoFault::Range));
  EXPECT_TRUE(b.c1.writeItem(1, m.item("led"), 1).ok());
  EXPECT_TRUE(b.c1.writeItem(1, m.item("torque_limit"), 512).ok());
  const ControlItem& pos = m.item("present_position");
  const std::vector<ReadRequest> reqs{{1, pos.address, pos.size}, {2, pos.address, pos.size}, {1, pos.address, pos.size}};
  const std::vector<Reply> replies = b.c1.bulkRead(reqs);
  ASSERT_EQ(replies.size(), 3U);
  EXPECT_TRUE(replies[0].ok()) << replies[0].detail;
  EXPECT_TRUE(replies[1].ok()) << replies[1].detail;
  EXPECT_EQ(replies[2].code, Errc::NoReply);
}

/// A link that has gone away: writes or reads fail.
class BrokenLink final : public Transport {
public:
  bool fail_writes = true;
  bool write(std::span<const std::uint8_t>) override { return !fail_writes; }
  ReadResult read(std::span<std::uint8_t>, double) override { return {IoStatus::Error, 0}; }
  void discardInput() override {}
  double now() const override { return 0.0; }
  int baud() const override { return 1'000'000; }
  bool setBaud(int) override { return true; }
  double latencyAllowance() const override { return 0.0; }
  std::string lastError() const override { return "device disconnected"; }
};

TEST(Client, LinkFailuresAreIoErrors) {
  BrokenLink link;
  Client c(link, Protocol::V1);
  Reply r = c.ping(1);
  EXPECT_EQ(r.code, Errc::Io);
  EXPECT_NE(r.detail.find("device disconnected"), std::string::npos) << r.detail;
  const Bytes ids{1};
  const Bytes data{0, 0};
  EXPECT_EQ(c.syncWrite(30, 2, ids, data).code, Errc::Io);
  link.fail_writes = false;
  r = c.read(1, 36, 2);
  EXPECT_EQ(r.code, Errc::Io);
  EXPECT_NE(r.detail.find("read failed"), std::string::npos) << r.detail;
  EXPECT_EQ(c.read(1, 300, 2).code, Errc::InvalidArgument);  // 1.0 addresses are one byte
}

}  // namespace
}  // namespace gk::dxl
