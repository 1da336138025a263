#pragma once
// The processes a command spreads its independent work over (docs/cluster.md). Started by an MPI launcher
// (mpirun, srun) in a build with MPI, they are the job's ranks; otherwise this process alone.
//
// The libraries hand a Ranks a list of independent items (the specimens of an evaluation, the points of a
// profile, the settings of a study). Item i runs on rank i mod R, and every rank receives every item's result,
// in item order, as the bytes the computing rank produced (kernel/wire.hpp). A run is a deterministic function
// of its item (its seed comes from the item, never from the rank), so after map() every rank holds exactly what
// one process would have computed alone: what follows (means, costs, the optimiser's next point) is bitwise the
// same for any R, and every rank takes the same decisions without talking to the others. Files are written by
// the root rank alone (from_root()).
//
// Failures: an item that throws on any rank makes every rank throw ItemFailure, naming the rank, the item and
// the message; an action of the root that throws is rethrown on every rank. So every expected error reaches
// every rank at the same point, and the job ends with one message and exit code 1 (RanksSession). A rank that
// dies outright cannot report anything: the launcher ends the job and names it.
#include <omp.h>

#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernel/wire.hpp"

namespace aerobpm {

class ItemFailure : public std::runtime_error {
 public:
  ItemFailure(int rank, const std::string& item, const std::string& message);
  int rank;
  std::string item;
};

class Ranks {
 public:
  // The job's ranks (this process alone unless a RanksSession started MPI).
  static const Ranks& world();
  // This process alone, whatever the job: for the commands that do not spread their work, and for tests.
  static const Ranks& single();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }

  // Runs the items 0..n-1 over the ranks; returns every item's result on every rank, in item order. name(i)
  // describes item i in an error. A rank's own items run one after the other, or with side_by_side on one
  // OpenMP thread each. Every rank must call it with the same n (it is collective).
  template <class T>
  std::vector<T> map(std::size_t n, const std::function<T(std::size_t)>& run,
                     const std::function<std::string(std::size_t)>& name, bool side_by_side = false) const;

  // The items of this rank among n (i = rank, rank + R, ...).
  std::vector<std::size_t> own_items(std::size_t n) const;

  // Runs fn on the root alone and gives its bytes to every rank. An exception of fn is rethrown on the root and
  // thrown on the other ranks (as std::runtime_error with the same message). Collective.
  std::string from_root(const std::function<std::string()>& fn) const;
  void on_root(const std::function<void()>& fn) const {
    from_root([&] {
      fn();
      return std::string();
    });
  }

  // Every rank's bytes, in rank order; the root's bytes on every rank. Collective.
  std::vector<std::string> all_gather(const std::string& mine) const;
  std::string broadcast(const std::string& from_root) const;

 private:
  Ranks(int rank, int size, bool mpi) : rank_(rank), size_(size), mpi_(mpi) {}
  // The results of every item from the bytes of this rank's own items (errors[j] set where item own[j] threw):
  // gathered in item order, or the first failure (by item index) thrown on every rank.
  std::vector<std::string> gather_items(std::size_t n, std::vector<std::string> bytes,
                                        const std::vector<std::exception_ptr>& errors,
                                        const std::function<std::string(std::size_t)>& name) const;
  int rank_ = 0, size_ = 1;
  bool mpi_ = false;
  friend class RanksSession;
};

// The MPI session of the executable, for main(): starts MPI when an MPI launcher started this process (a build
// without MPI started by one refuses, since its copies would each run the whole command), and ends it.
class RanksSession {
 public:
  RanksSession(int& argc, char**& argv);
  ~RanksSession();
  RanksSession(const RanksSession&) = delete;
  RanksSession& operator=(const RanksSession&) = delete;

  // What main() does with an error that ended a command on this rank: returns true when this rank is to print
  // it (the root, when every rank failed with it, as every expected error does); a rank whose error the others
  // did not share prints it with its rank and aborts the job here, so that they do not wait for it forever.
  bool report_error(const std::string& message);
  // Whether MPI is running (launched by mpirun or srun).
  bool distributed() const;
};

// Whether this build has MPI (AEROBPM_MPI), for --version and the docs' checks.
bool built_with_mpi();

template <class T>
std::vector<T> Ranks::map(std::size_t n, const std::function<T(std::size_t)>& run,
                          const std::function<std::string(std::size_t)>& name, bool side_by_side) const {
  const std::vector<std::size_t> own = own_items(n);
  std::vector<std::string> bytes(own.size());
  std::vector<std::exception_ptr> errors(own.size());
  std::atomic<bool> failed = false;  // after a failure this rank's remaining items are skipped: the job ends anyway
  const auto one = [&](std::size_t j) {
    if (failed) return;
    try {
      bytes[j] = to_bytes(run(own[j]));
    } catch (...) {
      errors[j] = std::current_exception();
      failed = true;
    }
  };
  if (side_by_side && own.size() > 1) {
    // Exceptions never leave the parallel region (one() catches them); `failed` is only a hint to stop early.
#pragma omp parallel for schedule(dynamic, 1)
    for (std::size_t j = 0; j < own.size(); ++j) one(j);
  } else {
    for (std::size_t j = 0; j < own.size(); ++j) one(j);
  }
  const std::vector<std::string> all = gather_items(n, std::move(bytes), errors, name);
  std::vector<T> out;
  out.reserve(n);
  for (const std::string& b : all) out.push_back(from_bytes<T>(b));
  return out;
}

}  // namespace aerobpm
