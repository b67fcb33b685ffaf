#pragma once
// The bench's packets over UDP (docs/hil.md): the plant's end (`heliotrope plant`), which
// listens, and the flight software's (`heliotrope fsw`), which connects; the checks every
// received packet passes and the counts of those rejected.

#include <netinet/in.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "heliotrope/hil/packets.h"
#include "heliotrope/hil/split.h"
#include "heliotrope/io/json.h"
#include "heliotrope/sim/spacecraft_model.h"

namespace heliotrope::cli {

/// HOST:PORT as given to --listen or --connect: an IPv4 address or a host name, a port
/// 0..65535 (0 to --listen: any free port). A UsageError naming `option` otherwise.
sockaddr_in EndpointOption(const std::string& option, const std::string& text);

/// "127.0.0.1:5000".
std::string EndpointText(const sockaddr_in& address);

/// The link is lost or stopped: no packet within the timeout, a socket error, or SIGINT.
class LinkStopped : public std::runtime_error {
 public:
  LinkStopped(const std::string& what, bool interrupted)
      : std::runtime_error(what), interrupted_(interrupted) {}
  bool interrupted() const { return interrupted_; }

 private:
  bool interrupted_;
};

/// The command that opens a link: the flight software's first packet, repeated until the
/// plant answers with telemetry. Sequence count 0; no thrusters.
inline constexpr std::uint32_t kHelloCycle = 0xFFFFFFFFU;

/// The sequence counts of one direction: each packet's count against the last one seen.
class SequenceCheck {
 public:
  enum class Verdict { kNext, kGap, kDuplicate, kOld };
  /// The first count seen is kNext. A gap resynchronises: the count after it is kNext.
  Verdict See(std::uint16_t sequence);

 private:
  std::optional<std::uint16_t> last_;
};

/// Why received packets were rejected (never applied).
struct RejectCounts {
  /// By the decoder's verdict (hil::PacketFault: size, header, APID, length, CRC, content).
  std::array<long, 7> fault{};
  long misfit = 0;      ///< a command that does not fit the model (hil::CommandFits)
  long foreign = 0;     ///< from another address than the peer's
  long gap = 0;         ///< a sequence count that skips (the count resynchronises on it)
  long duplicate = 0;   ///< the sequence count just seen again
  long old = 0;         ///< a sequence count from before the last one
  long late = 0;        ///< for a cycle already over (it came after its deadline)
  long unexpected = 0;  ///< for a cycle not yet sent
  /// True for a packet in sequence; counts the others (gap, duplicate, old).
  bool InSequence(SequenceCheck::Verdict verdict);
  long Total() const;
  io::Json ToJson() const;
};

/// A UDP socket (IPv4), closed on destruction.
class UdpSocket {
 public:
  UdpSocket();
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  void Bind(const sockaddr_in& address);
  /// Sends to and receives from `address` only.
  void Connect(const sockaddr_in& address);
  void Send(const std::uint8_t* data, std::size_t size);
  sockaddr_in LocalAddress() const;
  void SendTo(const std::uint8_t* data, std::size_t size, const sockaddr_in& to);
  /// One datagram: one already queued, else the first to come until `deadline` (waiting in
  /// slices, checking for SIGINT: LinkStopped); false when none came. `from` receives the
  /// sender.
  bool Receive(std::chrono::steady_clock::time_point deadline, std::vector<std::uint8_t>* data,
               sockaddr_in* from);

 private:
  int fd_ = -1;
};

enum class PlantMode { kLockstep, kRealtime };

struct PlantLinkOptions {
  PlantMode mode = PlantMode::kLockstep;
  double speed = 1.0;  ///< realtime: simulated seconds per wall-clock second
  double timeout_s =
      10.0;  ///< [s] the longest wait for the flight software (lockstep, and to connect)
  double deadline_s =
      0.05;  ///< [s] realtime: a command later than this after its telemetry is missed
};

/// The plant's end: listens, waits for the flight software's hello, then sends each cycle's
/// telemetry and takes back its command — in lockstep waiting for it, in real time pacing
/// the cycles at the wall clock and taking what arrived by the deadline.
class UdpPlantLink final : public hil::FlightLink {
 public:
  UdpPlantLink(std::shared_ptr<const sim::SpacecraftModel> model, const sockaddr_in& listen,
               const PlantLinkOptions& options);

  sockaddr_in local() const { return socket_.LocalAddress(); }
  /// Waits (up to the timeout) for the flight software's hello: LinkStopped otherwise.
  void AwaitFlightSoftware();
  std::optional<hil::Command> Exchange(const hil::Telemetry& telemetry) override;
  /// Tells the flight software the run is over: telemetry with kStatusLast (and kStatusStopped
  /// unless `completed`) for the cycle after the last one sent.
  void Finish(bool completed);
  /// The counts and, in real time, the cycles' lateness and the commands' delays [ms].
  io::Json Report() const;
  long rejected_total() const { return rejected_.Total(); }

 private:
  // Every datagram until `deadline`; true once the command for `cycle` is in `out`. Without
  // `out` (before the cycle's telemetry has left) a command for `cycle` is unexpected.
  bool Collect(std::uint32_t cycle, std::chrono::steady_clock::time_point deadline,
               hil::Command* out);
  // The lockstep timeout's message, with what was rejected while waiting.
  std::string NoCommandMessage(const hil::Telemetry& telemetry, long rejected_before) const;

  std::shared_ptr<const sim::SpacecraftModel> model_;
  PlantLinkOptions options_;
  UdpSocket socket_;
  sockaddr_in peer_{};
  bool connected_ = false;
  std::uint16_t sequence_ = 0;
  SequenceCheck sequences_;
  RejectCounts rejected_;
  std::vector<std::uint8_t> buffer_;
  long telemetry_sent_ = 0, commands_applied_ = 0, missed_ = 0;
  std::optional<std::uint32_t> last_cycle_sent_;
  std::int64_t last_t_ns_sent_ = 0;
  // The first cycle's wall-clock time (real time), when the first and the last telemetry
  // left, when the last command came (or the last deadline passed).
  std::chrono::steady_clock::time_point start_{}, first_sent_{}, sent_at_{}, last_done_{};
  std::vector<double> lateness_ms_, delay_ms_;
};

}  // namespace heliotrope::cli
