#include "kernel/ranks.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "kernel/ranks_transport.hpp"

namespace aerobpm {

namespace {
Ranks*& world_pointer() {
  static Ranks* world = nullptr;
  return world;
}

// How long a failing rank waits for the others to fail with it before it takes the whole job down. Expected
// errors reach every rank at once (they are shared, or come from the config every rank reads), so this only
// delays the end of a job that hit an error on one rank alone.
constexpr double kFailureGraceSeconds = 10.0;

std::optional<long> env_number(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return std::nullopt;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  if (*end) return std::nullopt;
  return n;
}

// The rank and size an MPI launcher gave this process, as far as its environment tells: Open MPI's mpirun sets
// OMPI_COMM_WORLD_*, PMIx launchers (mpirun, srun --mpi=pmix) PMIX_RANK, PMI-2 launchers (srun --mpi=pmi2,
// MPICH's hydra) PMI_RANK and PMI_SIZE. size 0: not told.
struct Launch {
  bool launched = false;
  long rank = 0, size = 0;
};
Launch launch_from_environment() {
  Launch l;
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
    if (const auto r = env_number(name)) l.launched = true, l.rank = *r;
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const auto s = env_number(name)) l.launched = true, l.size = *s;
  if (l.launched && l.size == 0)
    if (const auto s = env_number("SLURM_NTASKS")) l.size = *s;
  return l;
}

// Own items: status and bytes (or the error's message), in the order of own_items().
enum class ItemStatus : std::uint8_t { done, failed, skipped };

std::string message_of(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "an exception that is not a std::exception";
  }
}
}  // namespace

ItemFailure::ItemFailure(int r, const std::string& it, const std::string& message)
    : std::runtime_error(fmt::format("rank {} failed on item '{}': {}", r, it, message)), rank(r), item(it) {}

const Ranks& Ranks::single() {
  static const Ranks one(0, 1, false);
  return one;
}

const Ranks& Ranks::world() { return world_pointer() ? *world_pointer() : single(); }

std::vector<std::size_t> Ranks::own_items(std::size_t n) const {
  std::vector<std::size_t> own;
  for (std::size_t i = std::size_t(rank_); i < n; i += std::size_t(size_)) own.push_back(i);
  return own;
}

std::vector<std::string> Ranks::all_gather(const std::string& mine) const {
  if (!mpi_ || size_ == 1) return {mine};
  return transport::all_gather(mine);
}

std::string Ranks::broadcast(const std::string& from_root) const {
  if (!mpi_ || size_ == 1) return from_root;
  return transport::broadcast(from_root);
}

std::vector<std::string> Ranks::gather_items(std::size_t n, std::vector<std::string> bytes,
                                             const std::vector<std::exception_ptr>& errors,
                                             const std::function<std::string(std::size_t)>& name) const {
  if (size_ == 1) {  // one process: its own exception, as the command would have thrown it without ranks
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
    return bytes;
  }
  bool any_error = false;
  for (const auto& e : errors) any_error = any_error || bool(e);
  ByteWriter w;
  for (std::size_t j = 0; j < bytes.size(); ++j) {
    const ItemStatus s = errors[j] ? ItemStatus::failed : any_error && bytes[j].empty() ? ItemStatus::skipped
                                                                                         : ItemStatus::done;
    w.put(s);
    w.put(errors[j] ? message_of(errors[j]) : bytes[j]);
  }
  const std::vector<std::string> blobs = all_gather(w.take());
  std::vector<std::string> all(n);
  std::optional<std::size_t> first_failure;
  std::vector<int> rank_of(n, 0);
  for (int r = 0; r < size_; ++r) {
    ByteReader in(blobs[std::size_t(r)]);
    for (std::size_t i = std::size_t(r); i < n; i += std::size_t(size_)) {
      ItemStatus s{};
      in.get(s);
      in.get(all[i]);
      rank_of[i] = r;
      if (s == ItemStatus::failed && (!first_failure || i < *first_failure)) first_failure = i;
    }
  }
  if (first_failure) throw ItemFailure(rank_of[*first_failure], name(*first_failure), all[*first_failure]);
  return all;
}

std::string Ranks::from_root(const std::function<std::string()>& fn) const {
  if (!mpi_ || size_ == 1) return fn();
  std::exception_ptr error;
  ByteWriter w;
  if (root()) {
    try {
      const std::string bytes = fn();
      w.put(ItemStatus::done), w.put(bytes);
    } catch (...) {
      error = std::current_exception();
      w.put(ItemStatus::failed), w.put(message_of(error));
    }
  }
  const std::string shared = broadcast(w.take());
  if (error) std::rethrow_exception(error);
  ByteReader in(shared);
  ItemStatus s{};
  std::string payload;
  in.get(s);
  in.get(payload);
  if (s == ItemStatus::failed) throw std::runtime_error(payload);
  return payload;
}

bool built_with_mpi() { return transport::available(); }

RanksSession::RanksSession(int& argc, char**& argv) {
  const Launch l = launch_from_environment();
  if (!l.launched) return;
  if (!transport::available()) {
    if (l.rank != 0 || l.size > 1)
      throw std::runtime_error(fmt::format(
          "this aerobpm was built without MPI (AEROBPM_MPI off, or no MPI found by CMake), but an MPI launcher "
          "started it as rank {} of {}: every copy would run the whole command. Build with MPI (libopenmpi-dev, "
          "scripts/setup.sh) or run it without mpirun/srun.",
          l.rank, l.size > 0 ? fmt::format("{}", l.size) : std::string("several")));
    return;
  }
  int rank = 0, size = 1;
  transport::start(argc, argv, rank, size);
  static Ranks world(rank, size, true);
  world_pointer() = &world;
}

RanksSession::~RanksSession() {
  if (distributed()) transport::stop();
}

bool RanksSession::distributed() const { return world_pointer() != nullptr; }

bool RanksSession::report_error(const std::string& message) {
  const Ranks& w = Ranks::world();
  if (!distributed() || w.size() == 1) return true;
  if (transport::all_arrive(kFailureGraceSeconds)) return w.root();
  std::fprintf(stderr, "aerobpm, rank %d of %d: %s (the other ranks did not fail with it: ending the job)\n", w.rank(),
               w.size(), message.c_str());
  std::fflush(stderr);
  transport::abort_job(1);
}

}  // namespace aerobpm
