#include "gyrocosim/dds/exit.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace gyrocosim::dds {

namespace {
// The message in force and the next one, formatted outside the signal handler.
struct Message {
  char text[200];
  std::size_t size;
  int code;
};
const char* g_program = "gyrocosim";
Message g_messages[2];
std::atomic<int> g_current{0};  // the index of the one in force
std::mutex g_mutex;             // serialises arming and the formatting of a new message
bool g_armed = false;

extern "C" void on_exit_alarm(int /*signal*/) {
  // Async-signal-safe only.
  const Message& m = g_messages[g_current.load()];
  if (::write(STDERR_FILENO, m.text, m.size) < 0) {
    // Nothing more can be done from a signal handler.
  }
  std::_Exit(m.code);
}

// g_mutex held.
void use_code(int code) {
  const int next = 1 - g_current.load();
  Message& m = g_messages[next];
  const int n = std::snprintf(m.text, sizeof m.text,
                              "%s: warning: stopping did not end within %u s (the last deliveries or the Fast DDS "
                              "teardown hung); exiting (%d) without waiting any more\n",
                              g_program, kExitLimit_s, code);
  m.size = n > 0 ? std::min(static_cast<std::size_t>(n), sizeof m.text - 1) : 0;
  m.code = code;
  g_current.store(next);
}
}  // namespace

void name_exit_watchdog(const char* program) { g_program = program; }

void arm_exit_watchdog(int code) noexcept {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_armed) return;
  g_armed = true;
  use_code(code);
  struct sigaction action {};
  action.sa_handler = on_exit_alarm;
  sigemptyset(&action.sa_mask);
  if (sigaction(SIGALRM, &action, nullptr) == 0) ::alarm(kExitLimit_s);
}

void set_exit_watchdog_code(int code) noexcept {
  std::lock_guard<std::mutex> lock(g_mutex);
  use_code(code);
}

}  // namespace gyrocosim::dds
