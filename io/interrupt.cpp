#include "io/interrupt.hpp"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstring>

namespace aerobpm {

namespace {
// Fixed slots, written before they are marked in use and read by the handler only when marked: nothing is
// allocated or locked while the handler may run.
constexpr std::size_t kPathSlots = 64, kPathLength = 4096, kChildSlots = 64;
struct PathSlot {
  std::atomic<bool> used{false};
  char path[kPathLength];
};
std::array<PathSlot, kPathSlots> paths;
std::array<std::atomic<pid_t>, kChildSlots> children{};

void on_interrupt(int sig) {
  for (auto& c : children)
    if (const pid_t pid = c.load(); pid > 0) ::kill(pid, sig);
  for (auto& p : paths)
    if (p.used.load()) ::unlink(p.path);
  ::_exit(128 + sig);
}

template <class Slots, class Take>
int take_slot(Slots& slots, Take&& take) {
  for (std::size_t k = 0; k < slots.size(); ++k)
    if (take(slots[k])) return static_cast<int>(k);
  return -1;
}
}  // namespace

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

InterruptCleanup::InterruptCleanup(const std::string& path) {
  if (path.size() >= kPathLength) return;
  // The slot's path is written while it is free; only then is it marked used (the handler reads marked slots).
  static std::atomic<bool> taking{false};  // one thread at a time picks a slot
  while (taking.exchange(true)) {
  }
  slot_ = take_slot(paths, [](PathSlot& s) { return !s.used.load(); });
  if (slot_ >= 0) {
    std::memcpy(paths[slot_].path, path.c_str(), path.size() + 1);
    paths[slot_].used.store(true);
  }
  taking.store(false);
}

InterruptCleanup::~InterruptCleanup() {
  if (slot_ >= 0) paths[slot_].used.store(false);
}

InterruptForward::InterruptForward(pid_t child) {
  slot_ = take_slot(children, [child](std::atomic<pid_t>& c) {
    pid_t free = 0;
    return c.compare_exchange_strong(free, child);
  });
}

InterruptForward::~InterruptForward() {
  if (slot_ >= 0) children[slot_].store(0);
}

}  // namespace aerobpm
