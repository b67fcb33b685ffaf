// The plant's end of the bench's link (apps/heliotrope/hil_link.h) against a socket of the
// test's own: what is queued before a cycle's telemetry leaves answers no open cycle, a
// command after the deadline is late, and the last packet follows the last cycle sent.

#include "apps/heliotrope/hil_link.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <memory>
#include <span>
#include <thread>
#include <vector>

#include "heliotrope/hil/packets.h"
#include "heliotrope/hil/split.h"
#include "heliotrope/sim/spacecraft_model.h"

namespace heliotrope::cli {
namespace {

// A flight software's socket, connected to the plant's port.
class Peer {
 public:
  explicit Peer(const sockaddr_in& plant) : fd_(::socket(AF_INET, SOCK_DGRAM, 0)) {
    ::connect(fd_, reinterpret_cast<const sockaddr*>(&plant), sizeof plant);
  }
  ~Peer() { ::close(fd_); }
  template <std::size_t N>
  void Send(const std::array<std::uint8_t, N>& packet) {
    ASSERT_EQ(::send(fd_, packet.data(), N, 0), static_cast<ssize_t>(N));
  }
  hil::Telemetry Receive() {
    std::array<std::uint8_t, 256> buffer{};
    const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), 0);
    const auto decoded =
        hil::DecodeTelemetry(std::span(buffer.data(), static_cast<std::size_t>(n)));
    EXPECT_EQ(decoded.fault, hil::PacketFault::kNone);
    return decoded.payload;
  }

 private:
  int fd_;
};

hil::Command CommandFor(const sim::SpacecraftModel& model, std::uint32_t cycle) {
  hil::Command c;
  c.cycle = cycle;
  c.thrusters = static_cast<std::uint8_t>(model.thrusters.size());
  c.on_time_s[0] = 0.05;
  return c;
}

struct Bench {
  explicit Bench(PlantMode mode, double deadline_s = 0.005) {
    sockaddr_in any{};
    any.sin_family = AF_INET;
    any.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    PlantLinkOptions options;
    options.mode = mode;
    options.speed = 100.0;  // 1 ms cycles
    options.deadline_s = deadline_s;
    options.timeout_s = 1.0;
    link = std::make_unique<UdpPlantLink>(model, any, options);
    peer = std::make_unique<Peer>(link->local());
    hil::Command hello;
    hello.cycle = kHelloCycle;
    peer->Send(hil::EncodeCommand(hello, 0));
    link->AwaitFlightSoftware();
  }
  hil::Telemetry TelemetryOf(std::uint32_t cycle) const {
    hil::Telemetry t;
    t.cycle = cycle;
    t.t_ns = cycle * model->period_ns;
    return t;
  }
  std::shared_ptr<const sim::SpacecraftModel> model = sim::BuildSpacecraftModel(sim::Scenario{});
  std::unique_ptr<UdpPlantLink> link;
  std::unique_ptr<Peer> peer;
};

TEST(HilLinkTest, ACommandQueuedBeforeItsTelemetryLeftIsUnexpectedAndNotApplied) {
  Bench bench(PlantMode::kRealtime);
  bench.peer->Send(hil::EncodeCommand(CommandFor(*bench.model, 0), 1));
  EXPECT_FALSE(bench.link->Exchange(bench.TelemetryOf(0)));  // missed: its only command was early
  EXPECT_EQ(bench.peer->Receive().cycle, 0U);
  const io::Json report = bench.link->Report();
  EXPECT_EQ(report["rejected"]["unexpected_cycle"], 1);
  EXPECT_EQ(report["deadline_misses"], 1);
  EXPECT_EQ(report["commands_applied"], 0);
}

TEST(HilLinkTest, ACommandAfterItsCycleIsLateAndTheNextCycleGoesOn) {
  Bench bench(PlantMode::kRealtime);
  EXPECT_FALSE(bench.link->Exchange(bench.TelemetryOf(0)));
  EXPECT_EQ(bench.peer->Receive().cycle, 0U);
  bench.peer->Send(hil::EncodeCommand(CommandFor(*bench.model, 0), 1));  // too late for cycle 0
  bench.peer->Send(hil::EncodeCommand(CommandFor(*bench.model, 1), 2));  // early for cycle 1
  EXPECT_FALSE(bench.link->Exchange(bench.TelemetryOf(1)));
  const io::Json report = bench.link->Report();
  EXPECT_EQ(report["rejected"]["late"], 1);
  EXPECT_EQ(report["rejected"]["unexpected_cycle"], 1);
  EXPECT_EQ(report["deadline_misses"], 2);
}

TEST(HilLinkTest, InLockstepTheCommandIsAppliedAndTheLastPacketFollowsTheLastCycle) {
  Bench bench(PlantMode::kLockstep);
  for (std::uint32_t k = 0; k < 3; ++k) {
    // The command goes out once the telemetry is in: from a thread of its own.
    std::thread answer([&] {
      const hil::Telemetry t = bench.peer->Receive();
      bench.peer->Send(hil::EncodeCommand(CommandFor(*bench.model, t.cycle), k + 1));
    });
    const auto command = bench.link->Exchange(bench.TelemetryOf(k));
    answer.join();
    ASSERT_TRUE(command);
    EXPECT_EQ(command->cycle, k);
    EXPECT_EQ(command->on_time_s[0], 0.05);
  }
  bench.link->Finish(true);
  const hil::Telemetry last = bench.peer->Receive();
  EXPECT_EQ(last.cycle, 3U);
  EXPECT_EQ(last.t_ns, 3 * bench.model->period_ns);
  EXPECT_EQ(last.status, hil::kStatusLast);
  EXPECT_EQ(bench.link->Report()["commands_applied"], 3);
}

// A deadline of the whole cycle with a silent flight software: each wait ends when the next
// cycle is due, not a cycle after the telemetry left (which would push every cycle later by
// the time sending took, without bound).
TEST(HilLinkTest, InRealTimeAWaitNeverDelaysTheNextCycle) {
  Bench bench(PlantMode::kRealtime, 0.001);  // 1 ms cycles, the deadline all of it
  for (std::uint32_t k = 0; k < 300; ++k) EXPECT_FALSE(bench.link->Exchange(bench.TelemetryOf(k)));
  const io::Json report = bench.link->Report();
  EXPECT_EQ(report["deadline_misses"], 300);
  // Drifting by 50 µs a cycle it would reach 15 ms; on a busy machine a cycle may be late
  // once in a while, never by a growing amount. (The wall time runs from the first
  // telemetry, which a busy machine may send late, to the last deadline, 300 ms after the
  // first cycle was due.)
  EXPECT_LT(report["lateness_ms"]["p50"].get<double>(), 1.0);
  EXPECT_LT(report["wall_s"].get<double>(), 0.3 + 0.05);
  EXPECT_GT(report["wall_s"].get<double>(), 0.25);
}

TEST(HilLinkTest, SequenceCountsWrapAndAGapResynchronises) {
  SequenceCheck check;
  EXPECT_EQ(check.See(hil::kSequenceModulus - 1), SequenceCheck::Verdict::kNext);
  EXPECT_EQ(check.See(0), SequenceCheck::Verdict::kNext);  // wraps
  EXPECT_EQ(check.See(0), SequenceCheck::Verdict::kDuplicate);
  EXPECT_EQ(check.See(hil::kSequenceModulus - 5), SequenceCheck::Verdict::kOld);
  EXPECT_EQ(check.See(4), SequenceCheck::Verdict::kGap);
  EXPECT_EQ(check.See(5), SequenceCheck::Verdict::kNext);
}

}  // namespace
}  // namespace heliotrope::cli
