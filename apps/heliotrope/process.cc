#include "apps/heliotrope/process.h"

#include <fmt/format.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace heliotrope::cli {
namespace {

std::atomic<bool> g_interrupted{false};
std::atomic<int> g_watchers{0};

extern "C" void OnInterrupt(int signal) {
  if (g_watchers.load() > 0) {
    g_interrupted.store(true);
    return;
  }
  // Nothing is watching: end as the signal would, but say so (async-signal-safe calls only).
  static const char kMessage[] = "heliotrope: interrupted\n";
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

struct Hook {
  std::string point;
  int signal = 0;
  long count = 1;
};

Hook ParseHook() {
  Hook hook;
  const char* text = std::getenv("HELIOTROPE_TEST_SIGNAL_AT");
  if (text == nullptr) return hook;
  const std::string spec(text);
  const std::size_t colon = spec.find(':');
  if (colon == std::string::npos) return hook;
  hook.point = spec.substr(0, colon);
  std::string rest = spec.substr(colon + 1);
  const std::size_t second = rest.find(':');
  if (second != std::string::npos) {
    hook.count = std::strtol(rest.c_str() + second + 1, nullptr, 10);
    rest.resize(second);
  }
  if (rest == "KILL") hook.signal = SIGKILL;
  if (rest == "TERM") hook.signal = SIGTERM;
  if (rest == "INT") hook.signal = SIGINT;
  if (rest == "STOP") hook.signal = SIGSTOP;
  return hook;
}

}  // namespace

void InstallSignalHandlers() {
  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGXFSZ, SIG_IGN);  // a file-size limit is a write error (EFBIG), like a full disk
  std::signal(SIGINT, OnInterrupt);
  std::signal(SIGTERM, OnInterrupt);
}

bool Interrupted() { return g_interrupted.load(); }

WatchInterrupts::WatchInterrupts() { g_watchers.fetch_add(1); }
WatchInterrupts::~WatchInterrupts() { g_watchers.fetch_sub(1); }

bool IsSecondaryMpiRank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"}) {
    const char* rank = std::getenv(name);
    if (rank != nullptr) return std::strcmp(rank, "0") != 0;
  }
  return false;
}

void Note(std::string_view text) {
  std::fwrite(text.data(), 1, text.size(), stderr);
  std::fflush(stderr);
  std::clearerr(stderr);
}

void TestHook(std::string_view point) {
  static const Hook hook = ParseHook();
  if (hook.signal == 0 || point != hook.point) return;
  static std::mutex lock;
  static long arrivals = 0;
  const std::lock_guard<std::mutex> guard(lock);
  if (++arrivals == hook.count) std::raise(hook.signal);
}

}  // namespace heliotrope::cli
