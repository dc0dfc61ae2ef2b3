#include "ridelab/interrupt.hpp"

#include <atomic>
#include <csignal>
#include <cstring>
#include <string>

namespace ridelab {
namespace {

std::atomic<int> g_signal{0};
std::atomic<int> g_count{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_signal(int s) {
  int expected = 0;
  g_signal.compare_exchange_strong(expected, s);
  // Every loop polls the flag within a fraction of a second, so a second Ctrl-C changes
  // nothing (dying then would leave the temporary folder behind); a third one is an escape
  // hatch should something not poll after all: the default action, now.
  if (g_count.fetch_add(1) + 1 >= 3) {
    std::signal(s, SIG_DFL);
    std::raise(s);
  }
}

std::string describe(int s) {
  if (s == SIGINT) return "interrupted (Ctrl-C)";
  if (s == SIGTERM) return "terminated (SIGTERM)";
  if (s == SIGHUP) return "hung up (SIGHUP: the terminal closed)";
  return "stopped by signal " + std::to_string(s);
}

void install(int flags) {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = flags;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
}

}  // namespace

Interrupted::Interrupted(int signal) : std::runtime_error(describe(signal)), signal_(signal) {}

void install_interrupt_handlers() {
  install(SA_RESTART);
}

void interrupt_blocking_reads() {
  install(0);
}

int interrupt_signal() noexcept {
  return g_signal.load(std::memory_order_relaxed);
}

void request_interrupt(int signal) noexcept {
  int expected = 0;
  g_signal.compare_exchange_strong(expected, signal);
}

void clear_interrupt() noexcept {
  g_signal.store(0);
  g_count.store(0);
}

}  // namespace ridelab
