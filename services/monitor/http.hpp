#pragma once
// gyro-monitor's web server (Debian's cpp-httplib): the page's few files, held in memory,
// a JSON snapshot, the runs' list and the live frames as Server-Sent Events. GET and HEAD
// only: nothing it serves changes anything in a run.
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "monitor.hpp"

namespace gyrocosim::monitor {

// 6.25 frames a second to each page: at least 5 (issue 17), and no more, for each one costs
// the browser a pass of its rendering pipeline, on the run's host when it is opened there.
inline constexpr int kFramePeriod_ms = 160;
inline constexpr int kMaxStreams = 16;       // pages open at once (each holds a worker)
inline constexpr int kWorkers = 24;          // the rest answer files and snapshots

class WebServer {
 public:
  // Reads the page's files from `assets` (throws std::runtime_error naming a missing one).
  WebServer(Monitor& monitor, const std::string& assets, std::function<double()> clock);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  // Binds HOST:PORT (port 0: any free one) and serves from a thread of its own; returns the
  // port. Throws std::runtime_error naming the address.
  int start(const std::string& host, int port);
  void stop();

 private:
  struct Asset {
    std::string type, body;
  };
  class Server;

  Monitor& monitor_;
  std::function<double()> clock_;
  std::map<std::string, Asset> assets_;  // by URL path: no path from a request reaches the disk
  std::unique_ptr<Server> server_;
  std::thread thread_;
  std::atomic<int> streams_{0};
  std::atomic<bool> stopping_{false};
};

// The page's files, by URL path, and where each comes from in the assets directory.
struct AssetFile {
  const char* url;
  const char* file;
  const char* type;
};
extern const AssetFile kAssetFiles[5];

}  // namespace gyrocosim::monitor
