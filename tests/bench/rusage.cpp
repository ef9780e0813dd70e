// gyro-bench-rusage: runs a command and records what the process cost.
//
//   gyro-bench-rusage --out FILE.json -- COMMAND [ARGS...]
//
// The command (typically deploy/launch/<service>.sh, which execs the service, so the
// process is the service itself) is sampled every 50 ms: /proc/PID/stat for its own CPU
// time and /proc/PID/status for VmHWM (its own peak RSS, without the children it
// starts, e.g. the logger's gnuplot). On exit, wait4() adds the kernel's account, which
// includes the waited-for children: both are written. SIGINT and SIGTERM are passed on;
// the exit status is the command's (128 + signal if it was killed).
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

std::atomic<pid_t> g_child{0};

extern "C" void forward_signal(int signal_number) {
  const pid_t child = g_child.load();
  if (child > 0) kill(child, signal_number);
}

struct Sample {
  double cpu_s = -1.0;  // utime + stime of the process itself
  long hwm_kb = -1;     // VmHWM
};

// One look at /proc/PID; fields stay -1 when the process is already gone.
Sample sample(pid_t pid) {
  Sample s;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (std::getline(stat, text)) {
    // Fields after the command name (which may contain spaces) in parentheses.
    const auto close = text.rfind(')');
    if (close != std::string::npos) {
      std::istringstream rest(text.substr(close + 2));
      std::vector<std::string> f;
      std::string field;
      while (rest >> field) f.push_back(field);
      // f[0] is field 3 (state); utime and stime are fields 14 and 15.
      if (f.size() > 13 && f[0] != "Z") {
        const double tick = static_cast<double>(sysconf(_SC_CLK_TCK));
        s.cpu_s = (std::stod(f[11]) + std::stod(f[12])) / tick;
      }
    }
  }
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) s.hwm_kb = std::stol(line.substr(6));
  }
  return s;
}

double seconds(const timeval& tv) { return static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec); }

int usage(const char* why) {
  std::cerr << "gyro-bench-rusage: " << why << "\nusage: gyro-bench-rusage --out FILE.json -- COMMAND [ARGS...]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out;
  int first = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (arg == "--") {
      first = i + 1;
      break;
    } else {
      return usage(("unknown argument " + arg).c_str());
    }
  }
  if (out.empty()) return usage("--out FILE.json is required");
  if (first < 0 || first >= argc) return usage("no command after --");

  struct sigaction action {};
  action.sa_handler = forward_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  const auto start = std::chrono::steady_clock::now();
  const pid_t child = fork();
  if (child < 0) {
    std::perror("gyro-bench-rusage: fork");
    return 1;
  }
  if (child == 0) {
    execvp(argv[first], argv + first);
    std::fprintf(stderr, "gyro-bench-rusage: cannot run %s: %s\n", argv[first], std::strerror(errno));
    _exit(127);
  }
  g_child.store(child);

  Sample last;
  int status = 0;
  rusage usage{};
  for (;;) {
    const pid_t done = wait4(child, &status, WNOHANG, &usage);
    if (done == child) break;
    if (done < 0 && errno != EINTR) {
      std::perror("gyro-bench-rusage: wait4");
      return 1;
    }
    const Sample now = sample(child);
    if (now.cpu_s >= 0.0) last.cpu_s = now.cpu_s;
    if (now.hwm_kb >= 0) last.hwm_kb = now.hwm_kb;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);

  std::ofstream json(out);
  json << "{\"exit\": " << code << ", \"wall_s\": " << wall_s << ", \"user_s\": " << seconds(usage.ru_utime)
       << ", \"sys_s\": " << seconds(usage.ru_stime) << ", \"maxrss_kb\": " << usage.ru_maxrss
       << ", \"self_cpu_s\": " << last.cpu_s << ", \"self_hwm_kb\": " << last.hwm_kb
       << ", \"voluntary_switches\": " << usage.ru_nvcsw << ", \"involuntary_switches\": " << usage.ru_nivcsw
       << "}\n";
  json.close();
  if (!json) {
    std::cerr << "gyro-bench-rusage: cannot write " << out << "\n";
    return 1;
  }
  return code;
}
