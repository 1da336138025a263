#pragma once
// What Ranks needs of MPI, in one place: ranks_mpi.cpp implements it with MPI, ranks_serial.cpp for a build
// without MPI (where no launcher can have started a job of several ranks: RanksSession refuses that first).
// Every function but available() is only called once start() has run.
#include <string>
#include <vector>

namespace aerobpm::transport {

bool available();
// MPI_Init_thread (funneled: only the main thread talks to MPI, OpenMP threads run the items).
void start(int& argc, char**& argv, int& rank, int& size);
void stop();
std::vector<std::string> all_gather(const std::string& mine);
std::string broadcast(const std::string& from_root);
// Whether every rank calls this within grace_seconds (a barrier of its own, so that it cannot be confused with a
// collective some rank is still waiting in).
bool all_arrive(double grace_seconds);
[[noreturn]] void abort_job(int code);

}  // namespace aerobpm::transport
