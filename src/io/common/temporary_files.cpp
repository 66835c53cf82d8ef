#include "io/common/temporary_files.h"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <climits>
#include <cstring>

namespace pcan::io {

namespace {

// A fixed table, so that the signal handler touches no allocator and no lock.
enum SlotState : int { kFree = 0, kFilling = 1, kReady = 2 };
struct Slot {
  std::atomic<int> state{kFree};
  char path[PATH_MAX];
};
std::array<Slot, 256> g_slots;
std::atomic<int> g_holds{0};
std::atomic<int> g_pendingSignal{0};

void dieOf(int signal) {
  removeTemporariesNow();
  ::signal(signal, SIG_DFL);
  ::raise(signal);
}

void onInterrupt(int signal) {
  if (g_holds.load() > 0) {
    g_pendingSignal.store(signal);
    if (g_holds.load() > 0) return;  // else the hold ended meanwhile: act now
  }
  dieOf(signal);
}

}  // namespace

int registerTemporary(const std::string& path) noexcept {
  if (path.size() >= PATH_MAX) return -1;
  for (std::size_t k = 0; k < g_slots.size(); ++k) {
    int expected = kFree;
    if (!g_slots[k].state.compare_exchange_strong(expected, kFilling)) continue;
    std::memcpy(g_slots[k].path, path.c_str(), path.size() + 1);
    g_slots[k].state.store(kReady);
    return static_cast<int>(k);
  }
  return -1;
}

void forgetTemporary(int token) noexcept {
  if (token >= 0 && token < static_cast<int>(g_slots.size())) g_slots[static_cast<std::size_t>(token)].state.store(kFree);
}

void removeTemporariesNow() noexcept {
  for (Slot& slot : g_slots) {
    if (slot.state.load() == kReady) ::unlink(slot.path);
  }
}

InterruptHold::InterruptHold() noexcept { g_holds.fetch_add(1); }

InterruptHold::~InterruptHold() {
  if (g_holds.fetch_sub(1) == 1) {
    const int signal = g_pendingSignal.exchange(0);
    if (signal != 0) dieOf(signal);
  }
}

void removeTemporariesOnInterrupt() {
  struct sigaction action {};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(s, &action, nullptr);
}

}  // namespace pcan::io
