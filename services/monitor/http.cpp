#include "http.hpp"

#include <sys/socket.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <httplib.h>

#include "gyrocosim/dds/command_line.hpp"

namespace gyrocosim::monitor {

const AssetFile kAssetFiles[5] = {
    {"/", "index.html", "text/html; charset=utf-8"},
    {"/monitor.js", "monitor.js", "text/javascript; charset=utf-8"},
    {"/monitor.css", "monitor.css", "text/css; charset=utf-8"},
    {"/uPlot.iife.min.js", "uPlot.iife.min.js", "text/javascript; charset=utf-8"},
    {"/uPlot.min.css", "uPlot.min.css", "text/css; charset=utf-8"},
};

namespace {

// Debian's libcpp-httplib is built with a listen backlog of 5: 200 connections opened at once
// would have their SYNs dropped and retried a second later, stalling everyone's page.
// Linux takes a second listen() on a listening socket as a new backlog.
constexpr int kBacklog = 512;

void error_page(httplib::Response& res, int status, const std::string& why) {
  res.status = status;
  res.set_content(std::to_string(status) + " " + why + "\n", "text/plain; charset=utf-8");
}

}  // namespace

// The library's server, for its listening socket (protected): see kBacklog.
class WebServer::Server : public httplib::Server {
 public:
  bool widen_backlog() { return ::listen(svr_sock_, kBacklog) == 0; }
};

WebServer::WebServer(Monitor& monitor, const std::string& assets, std::function<double()> clock)
    : monitor_(monitor), clock_(std::move(clock)) {
  for (const AssetFile& f : kAssetFiles) {
    const std::string path = assets + "/" + f.file;
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      throw std::runtime_error("the page's file " + path + " is missing" +
                               (std::string(f.file).rfind("uPlot", 0) == 0
                                    ? ": run deploy/setup.sh (npm ci in deploy/monitor), then build again"
                                    : ": build gyro-monitor again (it copies the page), or pass --assets DIR"));
    }
    std::ostringstream body;
    body << in.rdbuf();
    assets_[f.url] = Asset{f.type, body.str()};
  }
}

WebServer::~WebServer() { stop(); }

int WebServer::start(const std::string& host, int port) {
  server_ = std::make_unique<Server>();
  Server& s = *server_;
  // cpp-httplib gives each connection a worker from accept on. Short timeouts bound how long
  // a client that sends nothing holds one (see README: a client holding many connections
  // open without sending can still delay others by that long).
  s.new_task_queue = [] { return new httplib::ThreadPool(kWorkers); };
  s.set_read_timeout(2, 0);
  s.set_write_timeout(5, 0);
  s.set_keep_alive_max_count(1);  // one request per connection: no worker waits on an idle one
  s.set_payload_max_length(4096);  // nothing takes a body

  // Before any route: only GET and HEAD, no ".." and nothing outside printable ASCII in a
  // path (the routes below are fixed names, so no path reaches the disk anyway).
  s.set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    if (req.method != "GET" && req.method != "HEAD") {
      res.set_header("Allow", "GET, HEAD");
      error_page(res, 405, "method not allowed: this monitor only reads");
      return httplib::Server::HandlerResponse::Handled;
    }
    bool bad = req.path.empty() || req.path[0] != '/' || req.path.find("..") != std::string::npos;
    for (unsigned char c : req.path) bad = bad || c < 0x21 || c > 0x7e;
    if (bad) {
      error_page(res, 400, "bad path");
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  s.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.body.empty()) error_page(res, res.status, res.status == 404 ? "not found" : "bad request");
  });
  s.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    error_page(res, 500, "internal error");
  });

  for (const auto& [url, asset] : assets_) {
    const Asset* a = &asset;
    s.Get(url, [a](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-cache");
      res.set_content(a->body, a->type);
    });
  }
  // ?run=ID: the run to show; a bad value is a 400 naming it.
  auto selected = [](const httplib::Request& req, httplib::Response& res, std::uint64_t& id) -> int {
    if (!req.has_param("run")) return 0;
    try {
      id = dds::parse_run_id(req.get_param_value("run"));
      return 1;
    } catch (const std::invalid_argument& e) {
      error_page(res, 400, e.what());
      return -1;
    }
  };
  s.Get("/api/state", [this, selected](const httplib::Request& req, httplib::Response& res) {
    std::uint64_t id = 0;
    const int has = selected(req, res, id);
    if (has < 0) return;
    Cursor cursor;
    res.set_content(monitor_.frame(cursor, has ? &id : nullptr, clock_()), "application/json");
  });
  s.Get("/api/runs", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(monitor_.runs_json(clock_()), "application/json");
  });
  s.Get("/api/events", [this, selected](const httplib::Request& req, httplib::Response& res) {
    std::uint64_t id = 0;
    const int has = selected(req, res, id);
    if (has < 0) return;
    if (++streams_ > kMaxStreams) {
      --streams_;
      error_page(res, 503, "too many pages open at once (" + std::to_string(kMaxStreams) + ")");
      return;
    }
    auto cursor = std::make_shared<Cursor>();
    res.set_header("Cache-Control", "no-cache");
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, cursor, has, id, next = std::make_shared<std::chrono::steady_clock::time_point>()](
            std::size_t, httplib::DataSink& sink) {
          // One frame now, then one per period, on a fixed schedule (frame building and
          // writing do not stretch the period); stop() ends the stream within 25 ms.
          const auto period = std::chrono::milliseconds(kFramePeriod_ms);
          if (next->time_since_epoch().count() == 0) *next = std::chrono::steady_clock::now();
          while (!stopping_ && std::chrono::steady_clock::now() < *next) {
            std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
                std::chrono::milliseconds(25), *next - std::chrono::steady_clock::now()));
          }
          *next = std::max(*next + period, std::chrono::steady_clock::now());
          if (stopping_) {
            sink.done();
            return true;
          }
          const std::string data = "data: " + monitor_.frame(*cursor, has ? &id : nullptr, clock_()) + "\n\n";
          return sink.write(data.data(), data.size());  // false once the page has gone
        },
        [this](bool) { --streams_; });
  });

  const bool bound = port == 0 ? (port = s.bind_to_any_port(host)) > 0 : s.bind_to_port(host, port);
  if (!bound) {
    throw std::runtime_error("cannot listen on " + host + ":" + std::to_string(port) +
                             " (address in use, or not an address of this host)");
  }
  if (!s.widen_backlog()) std::cerr << "gyro-monitor: warning: could not raise the listen backlog\n";
  thread_ = std::thread([&s] { s.listen_after_bind(); });
  return port;
}

void WebServer::stop() {
  stopping_ = true;
  if (server_) server_->stop();
  if (thread_.joinable()) thread_.join();
  server_.reset();
}

}  // namespace gyrocosim::monitor
