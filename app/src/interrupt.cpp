// SPDX-License-Identifier: MIT
#include "interrupt.h"

#include <atomic>
#include <csignal>

namespace bristle::app {
namespace {

// Lock-free, so writing it is safe inside a signal handler.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void RecordSignal(int signal_number) { g_signal.store(signal_number); }

}  // namespace

Interrupted::Interrupted(int signal_number)
    : std::runtime_error(signal_number == SIGTERM ? "terminated (SIGTERM)" : "interrupted (SIGINT)"),
      m_signal(signal_number) {}

void InstallInterruptHandlers() {
  struct sigaction action {};
  action.sa_handler = RecordSignal;
  sigemptyset(&action.sa_mask);
  // Restart interrupted system calls: the flag is polled at round boundaries, not by I/O errors.
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int InterruptSignal() noexcept { return g_signal.load(); }

void ThrowIfInterrupted() {
  if (const int signal_number = InterruptSignal(); signal_number != 0) throw Interrupted(signal_number);
}

int InterruptExitCode(int signal_number) noexcept { return 128 + signal_number; }

void InterruptObserver::OnRound(const World& world) {
  (void)world;
  ThrowIfInterrupted();
}

}  // namespace bristle::app
