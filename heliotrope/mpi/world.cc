#include "heliotrope/mpi/world.h"

#ifdef HELIOTROPE_HAVE_MPI
#include <mpi.h>
#endif

#include <cstdlib>
#include <exception>
#include <mutex>
#include <optional>
#include <string_view>
#include <thread>

#include "heliotrope/io/cases_csv.h"

namespace heliotrope::mpi {
namespace {
[[maybe_unused]] constexpr int kRow = 1, kDone = 2;  // message tags
}  // namespace

World::World() {
#ifdef HELIOTROPE_HAVE_MPI
  if (std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
    if (provided < MPI_THREAD_SERIALIZED) {
      throw WorldError(
          "the MPI library does not allow calls from several threads (MPI_THREAD_SERIALIZED)");
    }
    active_ = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
#endif
}

World::~World() {
#ifdef HELIOTROPE_HAVE_MPI
  if (active_) MPI_Finalize();
#endif
}

bool World::Share(int* status, [[maybe_unused]] std::vector<long>* todo) const {
#ifdef HELIOTROPE_HAVE_MPI
  if (!active_) return *status == 0;
  MPI_Bcast(status, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (*status != 0) return false;
  long n = static_cast<long>(todo->size());
  MPI_Bcast(&n, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  todo->resize(static_cast<std::size_t>(n));
  MPI_Bcast(todo->data(), static_cast<int>(n), MPI_LONG, 0, MPI_COMM_WORLD);
#endif
  return *status == 0;
}

std::vector<long> World::Part(const std::vector<long>& todo) const {
  std::vector<long> mine;
  for (std::size_t i = static_cast<std::size_t>(rank_); i < todo.size();
       i += static_cast<std::size_t>(size_)) {
    mine.push_back(todo[i]);
  }
  return mine;
}

void World::Send([[maybe_unused]] const std::string& text) const {
#ifdef HELIOTROPE_HAVE_MPI
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, text.empty() ? kDone : kRow,
           MPI_COMM_WORLD);
#endif
}

void World::Receive([[maybe_unused]] const std::function<void(const std::string&)>& text) const {
#ifdef HELIOTROPE_HAVE_MPI
  for (int done = 0; done < size_ - 1;) {
    MPI_Status status;
    MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    int count = 0;
    MPI_Get_count(&status, MPI_CHAR, &count);
    std::string message(static_cast<std::size_t>(count), '\0');
    MPI_Recv(message.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    if (status.MPI_TAG == kDone) {
      ++done;
    } else {
      text(message);
    }
  }
#endif
}

namespace {

// A record as another rank sends it: its cases.csv row, then for an internal failure its
// failures.csv row.
std::string RecordText(const campaign::CaseRecord& r) {
  return io::FormatCaseRow(r) + (r.failure.empty() ? "" : io::FormatFailureRow(r));
}

std::optional<campaign::CaseRecord> ParseRecordText(const std::string& text) {
  const std::size_t end = text.find('\n');
  auto r = io::ParseCaseRow(std::string_view(text).substr(0, end));
  if (!r) return std::nullopt;
  if (end != std::string::npos && end + 1 < text.size()) {
    std::string_view rest = std::string_view(text).substr(end + 1);
    if (!rest.empty() && rest.back() == '\n') rest.remove_suffix(1);
    if (const auto row = io::ParseFailureRow(rest)) r->failure = row->reason;
  }
  return r;
}

}  // namespace

void RunCasesOnWorld(const World& world, const sim::Scenario& base,
                     const campaign::DispersionParams& dispersion, std::uint64_t campaign_seed,
                     const std::vector<long>& todo, int threads,
                     const std::function<void(const campaign::CaseRecord&)>& keep,
                     const std::function<bool()>& stop) {
  const std::vector<long> mine = world.Part(todo);
  if (world.rank() != 0) {
    campaign::RunCases(
        base, dispersion, campaign_seed, mine, threads,
        [&](const campaign::CaseRecord& r) { world.Send(RecordText(r)); }, stop);
    world.Send("");
    return;
  }
  std::mutex lock;  // records from this rank's workers and from the other ranks
  const auto kept = [&](const campaign::CaseRecord& r) {
    const std::lock_guard<std::mutex> guard(lock);
    keep(r);
  };
  std::exception_ptr local_failure;
  std::thread local([&] {
    try {
      campaign::RunCases(base, dispersion, campaign_seed, mine, threads, kept, stop);
    } catch (...) {
      local_failure = std::current_exception();
    }
  });
  world.Receive([&](const std::string& text) {
    if (const auto r = ParseRecordText(text)) kept(*r);
  });
  local.join();
  if (local_failure) std::rethrow_exception(local_failure);
}

}  // namespace heliotrope::mpi
