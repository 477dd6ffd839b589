#include "cli_interrupt.h"

#include <atomic>
#include <csignal>

namespace motion::cli {
namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void on_sigint(int) {
  g_interrupted.store(true);
  std::signal(SIGINT, SIG_DFL);  // the next Ctrl-C ends the process at once
}

bool hook(void*) { return g_interrupted.load(); }

}  // namespace

void install_interrupt_handler() { std::signal(SIGINT, on_sigint); }

bool interrupted() { return g_interrupted.load(); }

InterruptScope::InterruptScope() : limits_(), scope_(limits_) { limits_.interrupted = &hook; }

}  // namespace motion::cli
