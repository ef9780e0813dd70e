#include "gyrocosim/dds/crash_report.hpp"

#include <execinfo.h>
#include <signal.h>
#include <string.h>
#include <unistd.h>

namespace gyrocosim::dds {

#if !defined(__SANITIZE_ADDRESS__)
namespace {
const char* g_program = "gyrocosim";
constexpr int kFatalSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
constexpr int kMaxFrames = 64;
// The main thread's handler runs on a stack of its own, so that its stack overflowing is reported too.
alignas(16) char g_alt_stack[64 * 1024];

void put(const char* text) {
  if (::write(STDERR_FILENO, text, ::strlen(text)) < 0) {
    // Nothing more can be done from a signal handler.
  }
}

extern "C" void on_fatal_signal(int signal_number) {
  // Async-signal-safe, except backtrace(), whose library install_crash_report loaded.
  put("\n");
  put(g_program);
  put(": fatal signal ");
  put(sigabbrev_np(signal_number) != nullptr ? sigabbrev_np(signal_number) : "?");
  put(" (");
  put(sigdescr_np(signal_number) != nullptr ? sigdescr_np(signal_number) : "unknown signal");
  put("); the call stack of the thread that received it:\n");
  void* frames[kMaxFrames];
  const int n = ::backtrace(frames, kMaxFrames);
  ::backtrace_symbols_fd(frames, n, STDERR_FILENO);
  put(g_program);
  put(": end of the call stack\n");
  // SA_RESETHAND restored the default action: the signal ends the process as it would have.
  ::raise(signal_number);
}
}  // namespace
#endif

void install_crash_report(const char* program) noexcept {
#if defined(__SANITIZE_ADDRESS__)
  (void)program;
#else
  g_program = program;
  // backtrace() loads libgcc_s on its first call, which a signal handler must not do.
  void* warm_up[1];
  ::backtrace(warm_up, 1);
  stack_t stack{};
  stack.ss_sp = g_alt_stack;
  stack.ss_size = sizeof g_alt_stack;
  const bool alt_stack = ::sigaltstack(&stack, nullptr) == 0;
  struct sigaction action {};
  action.sa_handler = on_fatal_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND | (alt_stack ? SA_ONSTACK : 0);
  for (const int signal_number : kFatalSignals) ::sigaction(signal_number, &action, nullptr);
#endif
}

}  // namespace gyrocosim::dds
