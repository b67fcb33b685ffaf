// libFuzzer target: the bench's packet decoders (heliotrope/hil/packets.h, docs/hil.md).
//
// Input: any bytes, read as a telemetry packet and as a command packet.
//
// Properties: neither decoder crashes or reads past the input; a packet either is named by
// one fault or decodes to values a sender gives (finite currents and rates, a time >= 0,
// known status bits; at most kMaxThrusters on-times, each finite and >= 0, the rest +0),
// and encodes back to exactly the input bytes with the sequence count it carried.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <span>

#include "fuzz/fuzz_check.h"
#include "heliotrope/hil/packets.h"

namespace hil = heliotrope::hil;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  const hil::Decoded<hil::Telemetry> t = hil::DecodeTelemetry(bytes);
  if (t.fault == hil::PacketFault::kNone) {
    const hil::Telemetry& p = t.payload;
    for (const double i : p.currents) FUZZ_CHECK(std::isfinite(i), "a current %g", i);
    for (const double w : p.rate_B_rad_s) FUZZ_CHECK(std::isfinite(w), "a rate %g", w);
    FUZZ_CHECK(p.t_ns >= 0 && (p.status & ~hil::kStatusBits) == 0, "time or status");
    FUZZ_CHECK((p.status & hil::kStatusStopped) == 0 || (p.status & hil::kStatusLast) != 0,
               "stopped without last");
    const auto again = hil::EncodeTelemetry(p, t.sequence);
    FUZZ_CHECK(size == again.size() && std::equal(again.begin(), again.end(), data),
               "telemetry does not encode back to its bytes");
  } else {
    FUZZ_CHECK(!hil::PacketFaultName(t.fault).empty(), "an unnamed fault");
  }
  const hil::Decoded<hil::Command> c = hil::DecodeCommand(bytes);
  if (c.fault == hil::PacketFault::kNone) {
    const hil::Command& p = c.payload;
    FUZZ_CHECK(p.thrusters <= heliotrope::dynamics::kMaxThrusters, "%d thrusters", p.thrusters);
    for (std::size_t k = 0; k < p.on_time_s.size(); ++k) {
      const double on = p.on_time_s[k];
      FUZZ_CHECK(
          k < p.thrusters ? std::isfinite(on) && on >= 0.0 : std::bit_cast<std::uint64_t>(on) == 0,
          "on-time %zu = %g", k, on);
    }
    const auto again = hil::EncodeCommand(p, c.sequence);
    FUZZ_CHECK(size == again.size() && std::equal(again.begin(), again.end(), data),
               "a command does not encode back to its bytes");
  }
  FUZZ_CHECK(t.fault != hil::PacketFault::kNone || c.fault != hil::PacketFault::kNone,
             "one packet is both a telemetry and a command");
  return 0;
}
