#pragma once
/// The packets between the plant and the flight software on a bench (docs/hil.md): CCSDS
/// Space Packets (CCSDS 133.0-B-2), each a 6-byte primary header and our fixed payload, the
/// payload's last two bytes a CRC-16 over everything before them. Every field is big-endian
/// (network byte order), floating-point numbers IEEE 754 binary64. Pure and allocation-free:
/// encoding writes into a fixed array, decoding reads a span and says what is wrong with it.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "heliotrope/dynamics/thrusters.h"

namespace heliotrope::hil {

/// The application process identifiers: the plant's telemetry, the flight software's
/// commands (11 bits each).
inline constexpr std::uint16_t kTelemetryApid = 0x0A0;
inline constexpr std::uint16_t kCommandApid = 0x0A1;

/// The 14-bit packet sequence count wraps to 0 after this.
inline constexpr std::uint16_t kSequenceModulus = 1U << 14;

inline constexpr std::size_t kPrimaryHeaderBytes = 6;
inline constexpr std::size_t kTelemetryBytes = kPrimaryHeaderBytes + 90;
inline constexpr std::size_t kCommandBytes = kPrimaryHeaderBytes + 332;

/// Telemetry status word: which bits mean what.
inline constexpr std::uint16_t kStatusGyroSampled = 1U << 0;  ///< a new gyro sample this cycle
inline constexpr std::uint16_t kStatusLast = 1U << 1;  ///< the run has ended: no command is awaited
/// With kStatusLast: the run was stopped before its end (a lost link, an interruption)
inline constexpr std::uint16_t kStatusStopped = 1U << 2;
inline constexpr std::uint16_t kStatusBits = kStatusGyroSampled | kStatusLast | kStatusStopped;

/// The most ADC bits the counts carry (sensor::SensorErrors::adc_bits).
inline constexpr std::uint8_t kMaxAdcBits = 24;

/// What the plant measures in one control cycle: what a flight computer reads.
struct Telemetry {
  std::uint32_t cycle = 0;           ///< control cycle number, 0 at the run's start
  std::int64_t t_ns = 0;             ///< [ns] the cycle's start, simulated time
  std::array<double, 4> currents{};  ///< [current unit] the cells i1…i4 as read
  /// The same as the ADC's counts, 0 … 2^adc_bits − 1 for 0 … I_max (all 0 without an ADC)
  std::array<std::uint32_t, 4> counts{};
  std::array<double, 3> rate_B_rad_s{};  ///< [rad/s] the gyro's held sample, body axes
  std::uint16_t status = 0;              ///< kStatus* bits
  std::uint8_t adc_bits = 0;             ///< the ADC's resolution; 0: no ADC (analog)
};

/// One decision of the flight software's fault management (fault::FdirEvent).
struct Detection {
  std::uint8_t component = 0;  ///< fault::Component: 0 cell, 1 thruster, 2 gyro
  std::uint8_t index = 0;      ///< the cell (1-4), thruster (1-N) or gyro axis; 0: not known
  bool isolated = false;
  double detected_s = 0.0;  ///< [s]
};
inline constexpr int kMaxDetections = 8;  ///< fault::kMaxFdirEvents

/// What the flight software commands for one cycle, and what it reports of itself: each
/// thruster's on-time from the cycle's start (in the order of the configured thruster list)
/// and the valves it has closed, which the plant applies; its estimate, mode and fault
/// management's state, which the plant records (the trace, the run's figures).
struct Command {
  std::uint32_t cycle = 0;     ///< the telemetry's cycle it answers
  std::uint8_t thrusters = 0;  ///< how many of on_time_s are used (the rest are +0)
  std::uint32_t closed = 0;    ///< bit k: thruster k's valve is closed (k < thrusters)
  std::array<double, dynamics::kMaxThrusters> on_time_s{};  ///< [s]
  // Housekeeping.
  std::uint8_t mode = 0;           ///< control::Mode
  bool commanded = false;          ///< the controller ran (control enabled)
  std::uint8_t status = 0;         ///< estimation::EstimateStatus of the estimate
  std::uint8_t lit = 0;            ///< faces counted lit (0-4)
  std::array<double, 3> sun_S{};   ///< [-] the estimate, sensor frame
  std::uint16_t fdir_flags = 0;    ///< fault::FdirFlag bits
  std::int8_t excluded_face = -1;  ///< the cell (0-3) left out, -1 none
  std::int8_t testing = -1;        ///< the thruster (0-based) under a valve test, -1 none
  std::uint8_t detections = 0;     ///< how many of detection are used, in order (the rest 0)
  std::array<Detection, kMaxDetections> detection{};
};

/// What is wrong with a received packet (kNone: nothing).
enum class PacketFault {
  kNone,
  kSize,     ///< not the packet's size
  kHeader,   ///< version not 0, wrong packet type, a secondary header, or segmented
  kApid,     ///< another application's
  kLength,   ///< the header's data length does not match the size
  kCrc,      ///< the CRC does not match: corrupted
  kContent,  ///< well formed, but a value no sender gives (non-finite, negative, unused bits)
};

/// "none", "size", "header", "apid", "length", "crc", "content".
std::string_view PacketFaultName(PacketFault fault);

/// CRC-16/CCITT-FALSE: polynomial 0x1021, initial value 0xFFFF, no reflection, no final XOR
/// (the CRC of "123456789" is 0x29B1).
std::uint16_t Crc16(std::span<const std::uint8_t> bytes);

/// The packet of `t` with sequence count `sequence` (mod kSequenceModulus).
std::array<std::uint8_t, kTelemetryBytes> EncodeTelemetry(const Telemetry& t,
                                                          std::uint16_t sequence);
std::array<std::uint8_t, kCommandBytes> EncodeCommand(const Command& c, std::uint16_t sequence);

template <typename Payload>
struct Decoded {
  PacketFault fault = PacketFault::kNone;
  std::uint16_t sequence = 0;  ///< the header's sequence count (when fault is kNone)
  Payload payload{};           ///< when fault is kNone
};

/// The packet in `bytes`, or what is wrong with it; checked in the order of PacketFault, so
/// the first fault found is named. A well-formed packet decodes to what was encoded, bit for
/// bit, and encodes back to the same bytes.
Decoded<Telemetry> DecodeTelemetry(std::span<const std::uint8_t> bytes);
Decoded<Command> DecodeCommand(std::span<const std::uint8_t> bytes);

}  // namespace heliotrope::hil
