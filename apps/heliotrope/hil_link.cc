#include "apps/heliotrope/hil_link.h"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

#include "apps/heliotrope/common.h"
#include "apps/heliotrope/process.h"
#include "heliotrope/stats/statistics.h"

namespace heliotrope::cli {
namespace {

using Clock = std::chrono::steady_clock;

// [ms] The longest slice of a wait between looks at SIGINT (below a second: ppoll's
// timespec holds it in nanoseconds alone).
constexpr int kSliceMs = 50;

// The largest datagram read (the packets are smaller; a larger one is a size fault).
constexpr std::size_t kMaxDatagram = 2048;

[[noreturn]] void ThrowSocketError(const std::string& what) {
  throw LinkStopped(fmt::format("{}: {}", what, std::strerror(errno)), false);
}

bool SameAddress(const sockaddr_in& a, const sockaddr_in& b) {
  return a.sin_addr.s_addr == b.sin_addr.s_addr && a.sin_port == b.sin_port;
}

double Milliseconds(Clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

io::Json Percentiles(std::vector<double> values) {
  if (values.empty()) return nullptr;
  std::sort(values.begin(), values.end());
  return {{"p50", stats::Quantile(values, 0.5)},
          {"p99", stats::Quantile(values, 0.99)},
          {"max", values.back()}};
}

// The hello exactly: a command for no cycle, with sequence count 0 and no thrusters.
bool IsHello(const hil::Decoded<hil::Command>& packet) {
  return packet.fault == hil::PacketFault::kNone && packet.sequence == 0 &&
         packet.payload.cycle == kHelloCycle && packet.payload.thrusters == 0;
}

// The address a peer on this machine reaches `local` at (127.0.0.1 for "any address").
std::string ReachableText(sockaddr_in local) {
  if (local.sin_addr.s_addr == htonl(INADDR_ANY)) local.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return EndpointText(local);
}

}  // namespace

sockaddr_in EndpointOption(const std::string& option, const std::string& text) {
  const std::size_t colon = text.rfind(':');
  const auto bad = [&](const std::string& why) {
    return UsageError(fmt::format("{} '{}' is not allowed: {}", option, ShownPath(text), why));
  };
  if (colon == std::string::npos || colon == 0) throw bad("HOST:PORT, e.g. 127.0.0.1:5000");
  const std::string host = text.substr(0, colon), port = text.substr(colon + 1);
  const bool digits =
      !port.empty() && port.size() <= 5 &&
      std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!digits || std::stol(port) > 65535 || (port.size() > 1 && port[0] == '0'))
    throw bad("the port is a number 0..65535");
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  if (::getaddrinfo(host.c_str(), port.c_str(), &hints, &found) != 0 || found == nullptr)
    throw bad(fmt::format("no IPv4 address for host '{}'", ShownPath(host)));
  sockaddr_in address{};
  std::memcpy(&address, found->ai_addr, sizeof address);
  ::freeaddrinfo(found);
  return address;
}

std::string EndpointText(const sockaddr_in& address) {
  char host[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &address.sin_addr, host, sizeof host);
  return fmt::format("{}:{}", host, ntohs(address.sin_port));
}

bool RejectCounts::InSequence(SequenceCheck::Verdict verdict) {
  switch (verdict) {
    case SequenceCheck::Verdict::kNext:
      return true;
    case SequenceCheck::Verdict::kGap:
      ++gap;
      return false;
    case SequenceCheck::Verdict::kDuplicate:
      ++duplicate;
      return false;
    case SequenceCheck::Verdict::kOld:
      ++old;
      return false;
  }
  return false;
}

long RejectCounts::Total() const {
  long total = misfit + foreign + gap + duplicate + old + late + unexpected;
  for (const long n : fault) total += n;
  return total;
}

io::Json RejectCounts::ToJson() const {
  io::Json out = io::Json::object();
  for (std::size_t k = 1; k < fault.size(); ++k)
    out[std::string(hil::PacketFaultName(static_cast<hil::PacketFault>(k)))] = fault[k];
  out["misfit"] = misfit;
  out["foreign"] = foreign;
  out["sequence_gap"] = gap;
  out["duplicate"] = duplicate;
  out["old"] = old;
  out["late"] = late;
  out["unexpected_cycle"] = unexpected;
  return out;
}

SequenceCheck::Verdict SequenceCheck::See(std::uint16_t sequence) {
  if (!last_) {
    last_ = sequence;
    return Verdict::kNext;
  }
  const unsigned ahead = (sequence + hil::kSequenceModulus - *last_) % hil::kSequenceModulus;
  if (ahead == 0) return Verdict::kDuplicate;
  if (ahead > hil::kSequenceModulus / 2) return Verdict::kOld;
  last_ = sequence;
  return ahead == 1 ? Verdict::kNext : Verdict::kGap;
}

UdpSocket::UdpSocket() : fd_(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
  if (fd_ < 0) throw UsageError(fmt::format("cannot open a UDP socket: {}", std::strerror(errno)));
}

UdpSocket::~UdpSocket() { ::close(fd_); }

void UdpSocket::Bind(const sockaddr_in& address) {
  // (An address in use, or not this machine's, is the user's to change: a usage error.)
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    throw UsageError(fmt::format("--listen {}: cannot listen there: {}", EndpointText(address),
                                 std::strerror(errno)));
  }
}

void UdpSocket::Connect(const sockaddr_in& address) {
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    throw UsageError(fmt::format("--connect {}: cannot send there: {}", EndpointText(address),
                                 std::strerror(errno)));
  }
}

void UdpSocket::Send(const std::uint8_t* data, std::size_t size) {
  while (::send(fd_, data, size, 0) < 0) {
    if (errno == ECONNREFUSED) return;  // nobody listens (yet): the datagram is lost
    if (errno != EINTR) ThrowSocketError("cannot send");
  }
}

sockaddr_in UdpSocket::LocalAddress() const {
  sockaddr_in address{};
  socklen_t size = sizeof address;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &size);
  return address;
}

void UdpSocket::SendTo(const std::uint8_t* data, std::size_t size, const sockaddr_in& to) {
  while (::sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) < 0) {
    // The peer's port closed (it stopped): the datagram is lost, as on a real link.
    if (errno == ECONNREFUSED) return;
    if (errno != EINTR) ThrowSocketError(fmt::format("cannot send to {}", EndpointText(to)));
  }
}

bool UdpSocket::Receive(Clock::time_point deadline, std::vector<std::uint8_t>* data,
                        sockaddr_in* from) {
  data->resize(kMaxDatagram);
  for (;;) {
    if (Interrupted()) throw LinkStopped("interrupted", true);
    socklen_t size = sizeof *from;
    const ssize_t n = ::recvfrom(fd_, data->data(), data->size(), MSG_DONTWAIT | MSG_TRUNC,
                                 reinterpret_cast<sockaddr*>(from), &size);
    if (n >= 0) {
      // (A datagram longer than the buffer keeps its length: a size fault.)
      data->resize(std::min<std::size_t>(static_cast<std::size_t>(n), kMaxDatagram + 1));
      return true;
    }
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR && errno != ECONNREFUSED)
      ThrowSocketError("cannot receive");
    const Clock::time_point now = Clock::now();
    if (now >= deadline) return false;
    const auto left =
        std::min<Clock::duration>(deadline - now, std::chrono::milliseconds(kSliceMs));
    const timespec wait{
        0, static_cast<long>(std::chrono::duration_cast<std::chrono::nanoseconds>(left).count())};
    pollfd p{fd_, POLLIN, 0};
    ::ppoll(&p, 1, &wait, nullptr);
  }
}

UdpPlantLink::UdpPlantLink(std::shared_ptr<const sim::SpacecraftModel> model,
                           const sockaddr_in& listen, const PlantLinkOptions& options)
    : model_(std::move(model)), options_(options) {
  socket_.Bind(listen);
  const std::size_t cycles = static_cast<std::size_t>(model_->limit_ns / model_->period_ns) + 2;
  lateness_ms_.reserve(cycles);
  delay_ms_.reserve(cycles);
  buffer_.reserve(kMaxDatagram + 1);
}

void UdpPlantLink::AwaitFlightSoftware() {
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(options_.timeout_s));
  sockaddr_in from{};
  while (socket_.Receive(deadline, &buffer_, &from)) {
    const hil::Decoded<hil::Command> hello = hil::DecodeCommand(buffer_);
    if (hello.fault != hil::PacketFault::kNone) {
      ++rejected_.fault[static_cast<std::size_t>(hello.fault)];
    } else if (IsHello(hello)) {
      peer_ = from;
      connected_ = true;
      sequences_.See(hello.sequence);
      return;
    } else {
      ++rejected_.unexpected;
    }
  }
  throw LinkStopped(fmt::format("no flight software connected to {} within {} s (--timeout); start "
                                "`heliotrope fsw --connect {}` with the same configuration",
                                EndpointText(local()), options_.timeout_s, ReachableText(local())),
                    false);
}

bool UdpPlantLink::Collect(std::uint32_t cycle, Clock::time_point deadline, hil::Command* out) {
  sockaddr_in from{};
  while (socket_.Receive(deadline, &buffer_, &from)) {
    if (!SameAddress(from, peer_)) {
      ++rejected_.foreign;
      continue;
    }
    const hil::Decoded<hil::Command> got = hil::DecodeCommand(buffer_);
    if (got.fault != hil::PacketFault::kNone) {
      ++rejected_.fault[static_cast<std::size_t>(got.fault)];
      continue;
    }
    if (IsHello(got)) continue;  // a hello repeated before the first telemetry reached it
    if (!rejected_.InSequence(sequences_.See(got.sequence))) continue;
    // (Read after the deadline: it came too late, or the plant was too late to look.)
    if (got.payload.cycle < cycle || (out != nullptr && Clock::now() > deadline)) {
      ++rejected_.late;
    } else if (got.payload.cycle > cycle || out == nullptr) {
      ++rejected_.unexpected;
    } else if (!hil::CommandFits(*model_, got.payload)) {
      ++rejected_.misfit;
    } else {
      *out = got.payload;
      return true;
    }
  }
  return false;
}

std::string UdpPlantLink::NoCommandMessage(const hil::Telemetry& telemetry,
                                           long rejected_before) const {
  std::string message = fmt::format(
      "no command for cycle {} (t = {} s) from {} within {} s (--timeout)", telemetry.cycle,
      static_cast<double>(telemetry.t_ns) / 1e9, EndpointText(peer_), options_.timeout_s);
  const long rejected = rejected_.Total() - rejected_before;
  if (rejected == 0) return message + ": the flight software stopped or the link is lost";
  message += fmt::format(", {} packet{} rejected meanwhile (link.rejected so far: {})", rejected,
                         rejected == 1 ? "" : "s", io::WriteJson(rejected_.ToJson()));
  if (rejected_.misfit > 0) {
    message +=
        "; a command that does not fit this plant (another thruster count, an on-time "
        "beyond the cycle): are both sides given the same configuration?";
  }
  return message;
}

std::optional<hil::Command> UdpPlantLink::Exchange(const hil::Telemetry& telemetry) {
  const auto seconds = [](double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  };
  const bool realtime = options_.mode == PlantMode::kRealtime;
  Clock::time_point next_due{};  // real time: when the next cycle is due
  if (realtime) {
    // The cycle's wall-clock time: the first cycle's, plus the simulated time over the speed.
    if (!last_cycle_sent_) start_ = Clock::now();
    const Clock::time_point due =
        start_ + seconds(static_cast<double>(telemetry.t_ns) / 1e9 / options_.speed);
    const auto due_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(due.time_since_epoch());
    const timespec at{static_cast<time_t>(due_ns.count() / 1'000'000'000),
                      static_cast<long>(due_ns.count() % 1'000'000'000)};
    while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) == EINTR) {
      if (Interrupted()) throw LinkStopped("interrupted", true);
    }
    lateness_ms_.push_back(Milliseconds(Clock::now() - due));
    next_due = due + seconds(static_cast<double>(model_->period_ns) / 1e9 / options_.speed);
  }
  // What came before this cycle's telemetry leaves answers no cycle still open.
  Collect(telemetry.cycle, Clock::now(), nullptr);
  const auto packet = hil::EncodeTelemetry(telemetry, sequence_);
  sent_at_ = Clock::now();
  socket_.SendTo(packet.data(), packet.size(), peer_);
  sequence_ = static_cast<std::uint16_t>((sequence_ + 1) % hil::kSequenceModulus);
  if (!last_cycle_sent_) first_sent_ = sent_at_;
  last_done_ = sent_at_;
  last_cycle_sent_ = telemetry.cycle;
  last_t_ns_sent_ = telemetry.t_ns;
  ++telemetry_sent_;
  // In real time never past the next cycle's due time, which the time spent sending would
  // otherwise push later and later.
  const Clock::time_point deadline =
      realtime ? std::min(sent_at_ + seconds(options_.deadline_s), next_due)
               : sent_at_ + seconds(options_.timeout_s);
  const long rejected_before = rejected_.Total();
  hil::Command command;
  if (Collect(telemetry.cycle, deadline, &command)) {
    last_done_ = Clock::now();
    delay_ms_.push_back(Milliseconds(last_done_ - sent_at_));
    ++commands_applied_;
    return command;
  }
  if (!realtime) throw LinkStopped(NoCommandMessage(telemetry, rejected_before), false);
  last_done_ = deadline;
  ++missed_;
  return std::nullopt;
}

void UdpPlantLink::Finish(bool completed) {
  if (!connected_) return;
  hil::Telemetry last;
  last.cycle = last_cycle_sent_ ? *last_cycle_sent_ + 1 : 0;
  last.t_ns = last_cycle_sent_ ? last_t_ns_sent_ + model_->period_ns : 0;
  last.status =
      static_cast<std::uint16_t>(hil::kStatusLast | (completed ? 0 : hil::kStatusStopped));
  const auto packet = hil::EncodeTelemetry(last, sequence_);
  socket_.SendTo(packet.data(), packet.size(), peer_);
}

io::Json UdpPlantLink::Report() const {
  io::Json out = {
      {"mode", options_.mode == PlantMode::kLockstep ? "lockstep" : "realtime"},
      {"flight_software", connected_ ? io::Json(EndpointText(peer_)) : io::Json(nullptr)},
      {"telemetry_sent", telemetry_sent_},
      {"commands_applied", commands_applied_},
      {"deadline_misses", missed_},
      {"rejected", rejected_.ToJson()},
      {"command_delay_ms", Percentiles(delay_ms_)}};
  // From the first telemetry to the last command (or deadline): not the waits around them.
  const double wall_s =
      telemetry_sent_ > 0 ? std::chrono::duration<double>(last_done_ - first_sent_).count() : 0.0;
  out["wall_s"] = wall_s;
  const long cycles = commands_applied_ + missed_;
  out["cycles_per_s"] = cycles > 0 && wall_s > 0.0 ? io::Json(static_cast<double>(cycles) / wall_s)
                                                   : io::Json(nullptr);
  if (options_.mode == PlantMode::kRealtime) {
    out["speed"] = options_.speed;
    out["deadline_ms"] = options_.deadline_s * 1e3;
    out["lateness_ms"] = Percentiles(lateness_ms_);
  }
  return out;
}

}  // namespace heliotrope::cli
