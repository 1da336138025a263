// The transport of kernel/ranks.hpp in a build without MPI: there is never more than this process
// (RanksSession refuses a launch of several ranks), so nothing here is reached but available().
#include <cstdlib>
#include <stdexcept>

#include "kernel/ranks_transport.hpp"

namespace aerobpm::transport {

namespace {
[[noreturn]] void unreachable() { throw std::logic_error("MPI called in a build without MPI"); }
}  // namespace

bool available() { return false; }
void start(int&, char**&, int&, int&) { unreachable(); }
void stop() {}
std::vector<std::string> all_gather(const std::string&) { unreachable(); }
std::string broadcast(const std::string&) { unreachable(); }
bool all_arrive(double) { return true; }
void abort_job(int code) { std::_Exit(code); }

}  // namespace aerobpm::transport
