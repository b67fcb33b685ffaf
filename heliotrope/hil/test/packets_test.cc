#include "heliotrope/hil/packets.h"

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <bit>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace heliotrope::hil {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Telemetry SomeTelemetry() {
  Telemetry t;
  t.cycle = 1234;
  t.t_ns = 123'400'000'000;
  t.currents = {0.31, 0.0, 0.25, 1.0};
  t.counts = {1269, 0, 1024, 4095};
  t.rate_B_rad_s = {1e-3, -2e-3, -0.0};
  t.status = kStatusGyroSampled;
  t.adc_bits = 12;
  return t;
}

Command SomeCommand() {
  Command c;
  c.cycle = 1234;
  c.thrusters = 12;
  c.closed = 1U << 11;
  c.on_time_s[0] = 0.1;
  c.on_time_s[5] = 0.0375;
  c.mode = 2;  // turn
  c.commanded = true;
  c.status = 0;
  c.lit = 3;
  c.sun_S = {0.6, 0.8, -0.0};
  c.fdir_flags = 0x21;
  c.excluded_face = 1;
  c.testing = 4;
  c.detections = 2;
  c.detection[0] = {0, 2, true, 35.3};
  c.detection[1] = {1, 0, false, 41.2};
  return c;
}

// Command's fields one by one (it has no operator==).
void ExpectSameCommand(const Command& a, const Command& b) {
  EXPECT_EQ(a.cycle, b.cycle);
  EXPECT_EQ(a.thrusters, b.thrusters);
  EXPECT_EQ(a.closed, b.closed);
  EXPECT_EQ(std::memcmp(&a.on_time_s, &b.on_time_s, sizeof a.on_time_s), 0);
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.commanded, b.commanded);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.lit, b.lit);
  EXPECT_EQ(std::memcmp(&a.sun_S, &b.sun_S, sizeof a.sun_S), 0);
  EXPECT_EQ(a.fdir_flags, b.fdir_flags);
  EXPECT_EQ(a.excluded_face, b.excluded_face);
  EXPECT_EQ(a.testing, b.testing);
  EXPECT_EQ(a.detections, b.detections);
  for (int k = 0; k < kMaxDetections; ++k) {
    const Detection &x = a.detection[static_cast<std::size_t>(k)],
                    &y = b.detection[static_cast<std::size_t>(k)];
    EXPECT_EQ(x.component, y.component);
    EXPECT_EQ(x.index, y.index);
    EXPECT_EQ(x.isolated, y.isolated);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(x.detected_s),
              std::bit_cast<std::uint64_t>(y.detected_s));
  }
}

TEST(PacketsTest, TheCrcIsCcittFalse) {
  const std::string check = "123456789";
  EXPECT_EQ(Crc16({reinterpret_cast<const std::uint8_t*>(check.data()), check.size()}), 0x29B1);
  EXPECT_EQ(Crc16({}), 0xFFFF);
}

// The CRC as its definition computes it, a bit at a time: the register shifts left, and
// when a one leaves it the polynomial is XORed in.
std::uint16_t BitwiseCrc(const std::vector<std::uint8_t>& bytes) {
  std::uint16_t crc = 0xFFFF;
  for (const std::uint8_t byte : bytes) {
    crc = static_cast<std::uint16_t>(crc ^ (byte << 8));
    for (int bit = 0; bit < 8; ++bit) {
      crc = static_cast<std::uint16_t>((crc & 0x8000U) != 0 ? (crc << 1) ^ 0x1021U : crc << 1);
    }
  }
  return crc;
}

RC_GTEST_PROP(PacketsProperty, TheCrcIsTheBitwiseDefinitions,
              (const std::vector<std::uint8_t>& bytes)) {
  RC_ASSERT(Crc16(bytes) == BitwiseCrc(bytes));
}

TEST(PacketsTest, TheHeadersAreCcsdsPrimaryHeaders) {
  // Version 0, type 0 (telemetry) or 1 (telecommand), no secondary header, the APID;
  // sequence flags 11 (unsegmented) and the count; the data length (bytes after the header
  // less one).
  const auto t = EncodeTelemetry(SomeTelemetry(), 5);
  EXPECT_EQ(std::vector<int>(t.begin(), t.begin() + 6),
            (std::vector<int>{0x00, 0xA0, 0xC0, 0x05, 0x00, 89}));
  const auto c = EncodeCommand(SomeCommand(), kSequenceModulus + 3);  // the count wraps
  EXPECT_EQ(std::vector<int>(c.begin(), c.begin() + 6),
            (std::vector<int>{0x10, 0xA1, 0xC0, 0x03, 0x01, 0x4B}));
  // The payload is big-endian: the cycle number first, then the time.
  EXPECT_EQ(std::vector<int>(t.begin() + 6, t.begin() + 10), (std::vector<int>{0, 0, 0x04, 0xD2}));
  const std::uint64_t first_current = std::bit_cast<std::uint64_t>(0.31);
  EXPECT_EQ(t[18], first_current >> 56);
  EXPECT_EQ(t[25], first_current & 0xFF);
}

TEST(PacketsTest, APacketDecodesToWhatWasEncoded) {
  const Telemetry t = SomeTelemetry();
  const auto tp = EncodeTelemetry(t, 77);
  const Decoded<Telemetry> dt = DecodeTelemetry(tp);
  ASSERT_EQ(dt.fault, PacketFault::kNone);
  EXPECT_EQ(dt.sequence, 77);
  EXPECT_EQ(std::memcmp(&dt.payload.currents, &t.currents, sizeof t.currents), 0);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(dt.payload.rate_B_rad_s[2]),
            std::bit_cast<std::uint64_t>(-0.0));
  EXPECT_EQ(EncodeTelemetry(dt.payload, 77), tp);
  const auto cp = EncodeCommand(SomeCommand(), 9);
  const Decoded<Command> dc = DecodeCommand(cp);
  ASSERT_EQ(dc.fault, PacketFault::kNone);
  ExpectSameCommand(dc.payload, SomeCommand());
  EXPECT_EQ(EncodeCommand(dc.payload, 9), cp);
}

RC_GTEST_PROP(PacketsProperty, EveryTelemetryRoundTripsBitForBit, ()) {
  Telemetry t;
  t.cycle = *rc::gen::arbitrary<std::uint32_t>();
  t.t_ns = *rc::gen::inRange<std::int64_t>(0, std::numeric_limits<std::int64_t>::max());
  const auto finite =
      rc::gen::suchThat(rc::gen::arbitrary<double>(), [](double x) { return std::isfinite(x); });
  for (double& i : t.currents) i = *finite;
  t.adc_bits = *rc::gen::inRange<std::uint8_t>(0, kMaxAdcBits + 1);
  for (std::uint32_t& n : t.counts) {
    n = t.adc_bits == 0 ? 0U : *rc::gen::inRange<std::uint32_t>(0, std::uint32_t{1} << t.adc_bits);
  }
  for (double& w : t.rate_B_rad_s) w = *finite;
  t.status = *rc::gen::element<std::uint16_t>(0, kStatusGyroSampled, kStatusLast,
                                              kStatusLast | kStatusStopped,
                                              kStatusGyroSampled | kStatusLast | kStatusStopped);
  const std::uint16_t sequence = *rc::gen::inRange<std::uint16_t>(0, kSequenceModulus);
  const auto packet = EncodeTelemetry(t, sequence);
  const Decoded<Telemetry> d = DecodeTelemetry(packet);
  RC_ASSERT(d.fault == PacketFault::kNone);
  RC_ASSERT(d.sequence == sequence);
  RC_ASSERT(std::memcmp(&d.payload.currents, &t.currents, sizeof t.currents) == 0);
  RC_ASSERT(std::memcmp(&d.payload.rate_B_rad_s, &t.rate_B_rad_s, sizeof t.rate_B_rad_s) == 0);
  RC_ASSERT(d.payload.cycle == t.cycle && d.payload.t_ns == t.t_ns);
  RC_ASSERT(d.payload.counts == t.counts && d.payload.status == t.status &&
            d.payload.adc_bits == t.adc_bits);
  RC_ASSERT(EncodeTelemetry(d.payload, sequence) == packet);
}

RC_GTEST_PROP(PacketsProperty, EveryCommandRoundTripsBitForBit, ()) {
  Command c;
  c.cycle = *rc::gen::arbitrary<std::uint32_t>();
  c.thrusters = *rc::gen::inRange<std::uint8_t>(0, dynamics::kMaxThrusters + 1);
  for (int k = 0; k < c.thrusters; ++k) {
    c.on_time_s[static_cast<std::size_t>(k)] = *rc::gen::inRange(0, 1'000'000) * 1e-7;
  }
  if (c.thrusters > 0) c.closed = *rc::gen::inRange<std::uint32_t>(0, 1U << c.thrusters);
  c.mode = *rc::gen::inRange<std::uint8_t>(0, 5);
  c.commanded = *rc::gen::arbitrary<bool>();
  c.status = *rc::gen::inRange<std::uint8_t>(0, 7);
  c.lit = *rc::gen::inRange<std::uint8_t>(0, 5);
  for (double& x : c.sun_S) x = *rc::gen::inRange(-1000, 1000) * 1e-3;
  c.fdir_flags = *rc::gen::arbitrary<std::uint16_t>();
  c.excluded_face = *rc::gen::inRange<std::int8_t>(-1, 4);
  c.testing = *rc::gen::inRange<std::int8_t>(-1, static_cast<std::int8_t>(c.thrusters));
  c.detections = *rc::gen::inRange<std::uint8_t>(0, kMaxDetections + 1);
  for (int k = 0; k < c.detections; ++k) {
    c.detection[static_cast<std::size_t>(k)] = {
        *rc::gen::inRange<std::uint8_t>(0, 3), *rc::gen::inRange<std::uint8_t>(0, 25),
        *rc::gen::arbitrary<bool>(), *rc::gen::inRange(0, 100000) * 0.1};
  }
  const auto packet = EncodeCommand(c, 1);
  const Decoded<Command> d = DecodeCommand(packet);
  RC_ASSERT(d.fault == PacketFault::kNone);
  RC_ASSERT(d.payload.cycle == c.cycle && d.payload.thrusters == c.thrusters);
  RC_ASSERT(d.payload.on_time_s == c.on_time_s);
  RC_ASSERT(d.payload.closed == c.closed && d.payload.testing == c.testing);
  RC_ASSERT(d.payload.detections == c.detections);
  RC_ASSERT(EncodeCommand(d.payload, 1) == packet);
}

// Any one bit flipped anywhere is caught (a CRC-16 finds every single-bit error; a flip in
// the header may be named by the header's check first), and so is every size but the
// packet's.
template <std::size_t N, typename Decode>
void ExpectEveryFlipCaught(std::array<std::uint8_t, N> packet, const Decode& decode) {
  for (std::size_t bit = 0; bit < 8 * N; ++bit) {
    packet[bit / 8] ^= static_cast<std::uint8_t>(1U << (bit % 8));
    EXPECT_NE(decode(packet).fault, PacketFault::kNone) << "bit " << bit;
    packet[bit / 8] ^= static_cast<std::uint8_t>(1U << (bit % 8));
  }
  ASSERT_EQ(decode(packet).fault, PacketFault::kNone);
  std::vector<std::uint8_t> longer(packet.begin(), packet.end());
  longer.push_back(0);
  EXPECT_EQ(decode(longer).fault, PacketFault::kSize);
  EXPECT_EQ(decode(std::span<const std::uint8_t>(packet).first(N - 1)).fault, PacketFault::kSize);
  EXPECT_EQ(decode(std::span<const std::uint8_t>()).fault, PacketFault::kSize);
}

TEST(PacketsTest, EveryFlippedBitAndWrongSizeIsCaught) {
  ExpectEveryFlipCaught(EncodeTelemetry(SomeTelemetry(), 3),
                        [](std::span<const std::uint8_t> b) { return DecodeTelemetry(b); });
  ExpectEveryFlipCaught(EncodeCommand(SomeCommand(), 3),
                        [](std::span<const std::uint8_t> b) { return DecodeCommand(b); });
}

TEST(PacketsTest, TheHeaderFaultsAreNamed) {
  auto packet = EncodeTelemetry(SomeTelemetry(), 3);
  const auto reheader = [&](std::uint8_t b0, std::uint8_t b1, std::uint8_t b2, std::uint8_t b5) {
    auto p = packet;
    p[0] = b0, p[1] = b1, p[2] = b2, p[5] = b5;
    const std::uint16_t crc = Crc16(std::span<const std::uint8_t>(p).first(p.size() - 2));
    p[p.size() - 2] = static_cast<std::uint8_t>(crc >> 8);
    p[p.size() - 1] = static_cast<std::uint8_t>(crc);
    return DecodeTelemetry(p).fault;
  };
  EXPECT_EQ(reheader(0x00, 0xA0, 0xC0, 89), PacketFault::kNone);
  EXPECT_EQ(reheader(0x20, 0xA0, 0xC0, 89), PacketFault::kHeader);  // version 1
  EXPECT_EQ(reheader(0x10, 0xA0, 0xC0, 89), PacketFault::kHeader);  // a telecommand
  EXPECT_EQ(reheader(0x08, 0xA0, 0xC0, 89), PacketFault::kHeader);  // a secondary header
  EXPECT_EQ(reheader(0x00, 0xA0, 0x40, 89), PacketFault::kHeader);  // a first segment
  EXPECT_EQ(reheader(0x00, 0xA1, 0xC0, 89), PacketFault::kApid);
  EXPECT_EQ(reheader(0x00, 0xA0, 0xC0, 90), PacketFault::kLength);
  packet[40] ^= 1;
  EXPECT_EQ(DecodeTelemetry(packet).fault, PacketFault::kCrc);
}

TEST(PacketsTest, ValuesNoSenderGivesAreContentFaults) {
  Telemetry t = SomeTelemetry();
  t.currents[2] = kNaN;
  EXPECT_EQ(DecodeTelemetry(EncodeTelemetry(t, 0)).fault, PacketFault::kContent);
  t = SomeTelemetry();
  t.rate_B_rad_s[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(DecodeTelemetry(EncodeTelemetry(t, 0)).fault, PacketFault::kContent);
  t = SomeTelemetry();
  t.status = 1U << 9;
  EXPECT_EQ(DecodeTelemetry(EncodeTelemetry(t, 0)).fault, PacketFault::kContent);
  t = SomeTelemetry();
  t.status = kStatusStopped;  // without kStatusLast
  EXPECT_EQ(DecodeTelemetry(EncodeTelemetry(t, 0)).fault, PacketFault::kContent);
  t.status = kStatusStopped | kStatusLast;
  EXPECT_EQ(DecodeTelemetry(EncodeTelemetry(t, 0)).fault, PacketFault::kNone);
  t = SomeTelemetry();
  t.t_ns = -1;
  EXPECT_EQ(DecodeTelemetry(EncodeTelemetry(t, 0)).fault, PacketFault::kContent);
  t = SomeTelemetry();
  t.counts[3] = 4096;  // beyond 12 bits
  EXPECT_EQ(DecodeTelemetry(EncodeTelemetry(t, 0)).fault, PacketFault::kContent);
  t.adc_bits = 13;
  EXPECT_EQ(DecodeTelemetry(EncodeTelemetry(t, 0)).fault, PacketFault::kNone);
  t.adc_bits = 0;  // counts without an ADC
  EXPECT_EQ(DecodeTelemetry(EncodeTelemetry(t, 0)).fault, PacketFault::kContent);
  t = SomeTelemetry();
  t.adc_bits = kMaxAdcBits + 1;
  EXPECT_EQ(DecodeTelemetry(EncodeTelemetry(t, 0)).fault, PacketFault::kContent);

  Command c = SomeCommand();
  c.thrusters = dynamics::kMaxThrusters + 1;
  EXPECT_EQ(DecodeCommand(EncodeCommand(c, 0)).fault, PacketFault::kContent);
  c = SomeCommand();
  c.on_time_s[3] = -0.01;
  EXPECT_EQ(DecodeCommand(EncodeCommand(c, 0)).fault, PacketFault::kContent);
  c = SomeCommand();
  c.on_time_s[3] = kNaN;
  EXPECT_EQ(DecodeCommand(EncodeCommand(c, 0)).fault, PacketFault::kContent);
  c = SomeCommand();
  c.on_time_s[20] = -0.0;  // an unused thruster's on-time is +0, nothing else
  EXPECT_EQ(DecodeCommand(EncodeCommand(c, 0)).fault, PacketFault::kContent);
  const auto faulty = [](auto change) {
    Command x = SomeCommand();
    change(&x);
    return DecodeCommand(EncodeCommand(x, 0)).fault;
  };
  EXPECT_EQ(faulty([](Command* x) { x->mode = 5; }), PacketFault::kContent);
  EXPECT_EQ(faulty([](Command* x) { x->status = 7; }), PacketFault::kContent);
  EXPECT_EQ(faulty([](Command* x) { x->lit = 5; }), PacketFault::kContent);
  EXPECT_EQ(faulty([](Command* x) { x->excluded_face = 4; }), PacketFault::kContent);
  EXPECT_EQ(faulty([](Command* x) { x->excluded_face = -2; }), PacketFault::kContent);
  EXPECT_EQ(faulty([](Command* x) { x->testing = 12; }), PacketFault::kContent);  // >= thrusters
  EXPECT_EQ(faulty([](Command* x) { x->closed = 1U << 12; }), PacketFault::kContent);
  EXPECT_EQ(faulty([](Command* x) { x->sun_S[1] = kNaN; }), PacketFault::kContent);
  EXPECT_EQ(faulty([](Command* x) { x->detections = kMaxDetections + 1; }), PacketFault::kContent);
  EXPECT_EQ(faulty([](Command* x) { x->detection[0].component = 3; }), PacketFault::kContent);
  EXPECT_EQ(faulty([](Command* x) { x->detection[1].detected_s = -1.0; }), PacketFault::kContent);
  EXPECT_EQ(faulty([](Command* x) { x->detection[2].index = 1; }),
            PacketFault::kContent);  // unused
  EXPECT_EQ(faulty([](Command* x) { x->mode = 4; }), PacketFault::kNone);
  auto spare = EncodeCommand(SomeCommand(), 0);
  spare[6 + 4 + 1 + 1] = 2;  // the commanded byte: 0 or 1
  const std::uint16_t crc = Crc16(std::span<const std::uint8_t>(spare).first(spare.size() - 2));
  spare[spare.size() - 2] = static_cast<std::uint8_t>(crc >> 8);
  spare[spare.size() - 1] = static_cast<std::uint8_t>(crc);
  EXPECT_EQ(DecodeCommand(spare).fault, PacketFault::kContent);
}

TEST(PacketsTest, FaultsHaveNames) {
  EXPECT_EQ(PacketFaultName(PacketFault::kNone), "none");
  EXPECT_EQ(PacketFaultName(PacketFault::kCrc), "crc");
  EXPECT_EQ(PacketFaultName(PacketFault::kContent), "content");
}

}  // namespace
}  // namespace heliotrope::hil
