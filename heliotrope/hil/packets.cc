#include "heliotrope/hil/packets.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "heliotrope/control/controller.h"
#include "heliotrope/estimation/sun_estimate.h"
#include "heliotrope/fault/fault.h"

namespace heliotrope::hil {
namespace {

// The largest values the command's enumerations take (control::Mode, estimation::EstimateStatus,
// fault::Component).
constexpr std::uint8_t kMaxMode = static_cast<std::uint8_t>(control::Mode::kWait);
constexpr std::uint8_t kMaxStatus =
    static_cast<std::uint8_t>(estimation::EstimateStatus::kCoasting);
constexpr std::uint8_t kMaxComponent = static_cast<std::uint8_t>(fault::Component::kGyro);

// CRC-16/CCITT-FALSE a byte at a time: entry b is the CRC register's change when its high
// byte, after the next input byte is XORed in, is b (the bitwise loop, done once per value).
constexpr std::array<std::uint16_t, 256> kCrcTable = [] {
  std::array<std::uint16_t, 256> table{};
  for (unsigned b = 0; b < 256; ++b) {
    auto crc = static_cast<std::uint16_t>(b << 8);
    for (int bit = 0; bit < 8; ++bit) {
      crc = static_cast<std::uint16_t>((crc & 0x8000U) != 0 ? (crc << 1) ^ 0x1021U : crc << 1);
    }
    table[b] = crc;
  }
  return table;
}();

// Big-endian writes and reads at a cursor.
class Writer {
 public:
  explicit Writer(std::span<std::uint8_t> out) : out_(out) {}
  void U8(std::uint8_t v) { out_[at_++] = v; }
  void U16(std::uint16_t v) {
    U8(static_cast<std::uint8_t>(v >> 8));
    U8(static_cast<std::uint8_t>(v));
  }
  void U32(std::uint32_t v) {
    U16(static_cast<std::uint16_t>(v >> 16));
    U16(static_cast<std::uint16_t>(v));
  }
  void U64(std::uint64_t v) {
    U32(static_cast<std::uint32_t>(v >> 32));
    U32(static_cast<std::uint32_t>(v));
  }
  void F64(double v) { U64(std::bit_cast<std::uint64_t>(v)); }
  std::size_t at() const { return at_; }

 private:
  std::span<std::uint8_t> out_;
  std::size_t at_ = 0;
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
  std::uint8_t U8() { return in_[at_++]; }
  std::uint16_t U16() {
    const std::uint16_t high = U8();
    return static_cast<std::uint16_t>(high << 8 | U8());
  }
  std::uint32_t U32() {
    const std::uint32_t high = U16();
    return high << 16 | U16();
  }
  std::uint64_t U64() {
    const std::uint64_t high = U32();
    return high << 32 | U32();
  }
  double F64() { return std::bit_cast<double>(U64()); }

 private:
  std::span<const std::uint8_t> in_;
  std::size_t at_ = 0;
};

// The primary header: version 0, the packet type (0 telemetry, 1 telecommand), no secondary
// header, the APID; sequence flags 0b11 (unsegmented) and the count; the data length, the
// bytes after the header less one.
constexpr std::uint16_t kSequenceFlags = 0b11U << 14;

void WriteHeader(Writer* w, bool command, std::uint16_t apid, std::uint16_t sequence,
                 std::size_t bytes) {
  w->U16(static_cast<std::uint16_t>((command ? 1U << 12 : 0U) | apid));
  w->U16(static_cast<std::uint16_t>(kSequenceFlags | (sequence % kSequenceModulus)));
  w->U16(static_cast<std::uint16_t>(bytes - kPrimaryHeaderBytes - 1));
}

// The header's faults, in PacketFault's order; the CRC last.
PacketFault CheckFrame(std::span<const std::uint8_t> bytes, std::size_t size, bool command,
                       std::uint16_t apid, std::uint16_t* sequence) {
  if (bytes.size() != size) return PacketFault::kSize;
  Reader r(bytes);
  const std::uint16_t id = r.U16(), seq = r.U16(), length = r.U16();
  const std::uint16_t version = id >> 13, type = (id >> 12) & 1U, secondary = (id >> 11) & 1U;
  if (version != 0 || type != (command ? 1U : 0U) || secondary != 0 ||
      (seq & kSequenceFlags) != kSequenceFlags) {
    return PacketFault::kHeader;
  }
  if ((id & 0x7FFU) != apid) return PacketFault::kApid;
  if (length != size - kPrimaryHeaderBytes - 1) return PacketFault::kLength;
  const std::uint16_t crc = static_cast<std::uint16_t>(bytes[size - 2] << 8 | bytes[size - 1]);
  if (crc != Crc16(bytes.first(size - 2))) return PacketFault::kCrc;
  *sequence = seq & (kSequenceModulus - 1);
  return PacketFault::kNone;
}

template <std::size_t N>
void WriteCrc(std::array<std::uint8_t, N>* packet) {
  const std::uint16_t crc = Crc16(std::span<const std::uint8_t>(*packet).first(N - 2));
  (*packet)[N - 2] = static_cast<std::uint8_t>(crc >> 8);
  (*packet)[N - 1] = static_cast<std::uint8_t>(crc);
}

}  // namespace

std::string_view PacketFaultName(PacketFault fault) {
  switch (fault) {
    case PacketFault::kNone:
      return "none";
    case PacketFault::kSize:
      return "size";
    case PacketFault::kHeader:
      return "header";
    case PacketFault::kApid:
      return "apid";
    case PacketFault::kLength:
      return "length";
    case PacketFault::kCrc:
      return "crc";
    case PacketFault::kContent:
      return "content";
  }
  return "unknown";
}

std::uint16_t Crc16(std::span<const std::uint8_t> bytes) {
  std::uint16_t crc = 0xFFFF;
  for (const std::uint8_t byte : bytes) {
    crc = static_cast<std::uint16_t>(crc << 8 ^ kCrcTable[(crc >> 8 ^ byte) & 0xFFU]);
  }
  return crc;
}

std::array<std::uint8_t, kTelemetryBytes> EncodeTelemetry(const Telemetry& t,
                                                          std::uint16_t sequence) {
  std::array<std::uint8_t, kTelemetryBytes> packet{};
  Writer w(packet);
  WriteHeader(&w, false, kTelemetryApid, sequence, kTelemetryBytes);
  w.U32(t.cycle);
  w.U64(static_cast<std::uint64_t>(t.t_ns));
  for (const double i : t.currents) w.F64(i);
  for (const std::uint32_t n : t.counts) w.U32(n);
  for (const double r : t.rate_B_rad_s) w.F64(r);
  w.U16(t.status);
  w.U8(t.adc_bits);
  w.U8(0);  // spare
  WriteCrc(&packet);
  return packet;
}

std::array<std::uint8_t, kCommandBytes> EncodeCommand(const Command& c, std::uint16_t sequence) {
  std::array<std::uint8_t, kCommandBytes> packet{};
  Writer w(packet);
  WriteHeader(&w, true, kCommandApid, sequence, kCommandBytes);
  w.U32(c.cycle);
  w.U8(c.thrusters);
  w.U8(c.mode);
  w.U8(c.commanded ? 1 : 0);
  w.U8(c.status);
  w.U8(c.lit);
  w.U8(static_cast<std::uint8_t>(c.excluded_face));
  w.U8(static_cast<std::uint8_t>(c.testing));
  w.U8(c.detections);
  w.U16(c.fdir_flags);
  w.U32(c.closed);
  for (const double on : c.on_time_s) w.F64(on);
  for (const double s : c.sun_S) w.F64(s);
  for (const Detection& d : c.detection) {
    w.U8(d.component);
    w.U8(d.index);
    w.U8(d.isolated ? 1 : 0);
    w.U8(0);  // spare
    w.F64(d.detected_s);
  }
  WriteCrc(&packet);
  return packet;
}

Decoded<Telemetry> DecodeTelemetry(std::span<const std::uint8_t> bytes) {
  Decoded<Telemetry> out;
  out.fault = CheckFrame(bytes, kTelemetryBytes, false, kTelemetryApid, &out.sequence);
  if (out.fault != PacketFault::kNone) return out;
  Reader r(bytes.subspan(kPrimaryHeaderBytes));
  Telemetry& t = out.payload;
  t.cycle = r.U32();
  t.t_ns = static_cast<std::int64_t>(r.U64());
  bool finite = true;
  for (double& i : t.currents) finite &= std::isfinite(i = r.F64());
  for (std::uint32_t& n : t.counts) n = r.U32();
  for (double& w : t.rate_B_rad_s) finite &= std::isfinite(w = r.F64());
  t.status = r.U16();
  t.adc_bits = r.U8();
  const std::uint8_t spare = r.U8();
  // Counts within the ADC's range (all 0 without one).
  const std::uint64_t counts_end = std::uint64_t{1} << std::min<int>(t.adc_bits, kMaxAdcBits);
  bool counts_fit = true;
  for (const std::uint32_t n : t.counts) counts_fit &= t.adc_bits == 0 ? n == 0 : n < counts_end;
  // (The stopped bit goes with the last one.)
  const bool status_known = (t.status & ~kStatusBits) == 0 &&
                            ((t.status & kStatusStopped) == 0 || (t.status & kStatusLast) != 0);
  if (!finite || t.t_ns < 0 || !status_known || t.adc_bits > kMaxAdcBits || spare != 0 ||
      !counts_fit) {
    out.fault = PacketFault::kContent;
    out.payload = {};
  }
  return out;
}

Decoded<Command> DecodeCommand(std::span<const std::uint8_t> bytes) {
  Decoded<Command> out;
  out.fault = CheckFrame(bytes, kCommandBytes, true, kCommandApid, &out.sequence);
  if (out.fault != PacketFault::kNone) return out;
  Reader r(bytes.subspan(kPrimaryHeaderBytes));
  Command& c = out.payload;
  c.cycle = r.U32();
  c.thrusters = r.U8();
  c.mode = r.U8();
  const std::uint8_t commanded = r.U8();
  c.commanded = commanded == 1;
  c.status = r.U8();
  c.lit = r.U8();
  c.excluded_face = static_cast<std::int8_t>(r.U8());
  c.testing = static_cast<std::int8_t>(r.U8());
  c.detections = r.U8();
  c.fdir_flags = r.U16();
  c.closed = r.U32();
  const int n = c.thrusters;
  bool good = n <= dynamics::kMaxThrusters && commanded <= 1 && c.mode <= kMaxMode &&
              c.status <= kMaxStatus && c.lit <= 4 && c.excluded_face >= -1 &&
              c.excluded_face < 4 && c.testing >= -1 && c.testing < n &&
              c.detections <= kMaxDetections && c.closed >> n == 0;
  for (int k = 0; k < dynamics::kMaxThrusters; ++k) {
    const double on = c.on_time_s[static_cast<std::size_t>(k)] = r.F64();
    // The used on-times are finite and not negative; the unused ones are +0.
    good &= k < n ? std::isfinite(on) && on >= 0.0 : std::bit_cast<std::uint64_t>(on) == 0;
  }
  for (double& s : c.sun_S) good &= std::isfinite(s = r.F64());
  for (int k = 0; k < kMaxDetections; ++k) {
    Detection& d = c.detection[static_cast<std::size_t>(k)];
    d.component = r.U8();
    d.index = r.U8();
    const std::uint8_t isolated = r.U8();
    d.isolated = isolated == 1;
    const std::uint8_t spare = r.U8();
    d.detected_s = r.F64();
    good &= spare == 0 && isolated <= 1;
    // The used ones name a component and a time; the unused ones are all zero.
    good &= k < c.detections
                ? d.component <= kMaxComponent && std::isfinite(d.detected_s) && d.detected_s >= 0.0
                : d.component == 0 && d.index == 0 && isolated == 0 &&
                      std::bit_cast<std::uint64_t>(d.detected_s) == 0;
  }
  if (!good) {
    out.fault = PacketFault::kContent;
    out.payload = {};
  }
  return out;
}

}  // namespace heliotrope::hil
