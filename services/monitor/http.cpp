#include "http.hpp"

#include <netdb.h>
#include <poll.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string_view>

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

// A connection's stream for the library, with the timeouts below (the library's own
// socket stream is not in its public header).
class FrontStream : public httplib::Stream {
 public:
  explicit FrontStream(int fd) : fd_(fd) {}
  using httplib::Stream::write;
  bool is_readable() const override { return wait(POLLIN, kReadTimeout_ms); }
  bool is_writable() const override { return wait(POLLOUT, kWriteTimeout_ms); }
  ssize_t read(char* p, std::size_t n) override {
    if (!wait(POLLIN, kReadTimeout_ms)) return -1;
    ssize_t r;
    do r = recv(fd_, p, n, 0);
    while (r < 0 && errno == EINTR);
    return r;
  }
  ssize_t write(const char* p, std::size_t n) override {
    if (!wait(POLLOUT, kWriteTimeout_ms)) return -1;
    ssize_t r;
    do r = send(fd_, p, n, MSG_NOSIGNAL);
    while (r < 0 && errno == EINTR);
    return r;
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override { address(true, ip, port); }
  void get_local_ip_and_port(std::string& ip, int& port) const override { address(false, ip, port); }
  socket_t socket() const override { return fd_; }

 private:
  static constexpr int kReadTimeout_ms = 2000;
  static constexpr int kWriteTimeout_ms = 5000;  // a page that stops reading is dropped then
  bool wait(short what, int timeout_ms) const {
    pollfd p{fd_, what, 0};
    int r;
    do r = poll(&p, 1, timeout_ms);
    while (r < 0 && errno == EINTR);
    return r > 0 && (p.revents & what) != 0;
  }
  void address(bool peer, std::string& ip, int& port) const {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    char host[NI_MAXHOST] = "", serv[NI_MAXSERV] = "";
    if ((peer ? getpeername(fd_, reinterpret_cast<sockaddr*>(&a), &len)
              : getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len)) == 0 &&
        getnameinfo(reinterpret_cast<sockaddr*>(&a), len, host, sizeof host, serv, sizeof serv,
                    NI_NUMERICHOST | NI_NUMERICSERV) == 0) {
      ip = host;
      port = std::atoi(serv);
    }
  }
  int fd_;
};

// The library's server, with a front that keeps slow clients off its workers. cpp-httplib
// gives each connection a worker from accept on, which then waits for the request: 200
// connections opened and left idle (or sending half a request) would hold every worker for
// the read timeout, stalling everyone's page. Here each accepted socket goes to one epoll
// thread first and reaches a worker only once its whole header is there (seen with
// MSG_PEEK: the library still reads it all) or more than kMaxHeader bytes came (the library
// answers 414/400); one that does neither within kHeaderTimeout_s gets a 408, one that
// closes first nothing. A worker then answers that one request and closes the connection.
class WebServer::Server : public httplib::Server {
 public:
  Server() : workers_(kWorkers) {
    epoll_ = epoll_create1(EPOLL_CLOEXEC);
    if (epoll_ < 0) throw std::runtime_error(std::string("epoll_create1: ") + std::strerror(errno));
    front_ = std::thread([this] { front(); });
  }
  ~Server() override {
    done_ = true;  // after stop(): the listening socket is closed, streams end
    front_.join();
    workers_.shutdown();
    for (const auto& [fd, since] : waiting_) close(fd);
    close(epoll_);
  }
  bool widen_backlog() { return ::listen(svr_sock_, kBacklog) == 0; }

 private:
  static constexpr std::size_t kMaxHeader = 16384;
  static constexpr std::size_t kMaxWaiting = 512;  // beyond: a 503 at once (file descriptors)
  static constexpr double kHeaderTimeout_s = 5.0;

  static double now_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  static void refuse(int fd, const char* status) {
    const std::string text = std::string("HTTP/1.1 ") + status + "\r\nConnection: close\r\nContent-Length: 0\r\n\r\n";
    if (send(fd, text.data(), text.size(), MSG_NOSIGNAL | MSG_DONTWAIT) < 0) {}  // best effort: it is closed anyway
    close(fd);
  }

  // Called on the library's task queue for each accepted socket: hand it to the front.
  bool process_and_close_socket(socket_t sock) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (done_ || waiting_.size() >= kMaxWaiting) {
      refuse(sock, "503 Service Unavailable");
      return false;
    }
    epoll_event ev{};
    ev.events = EPOLLIN | EPOLLRDHUP | EPOLLET;  // edge-triggered: woken by new bytes only
    ev.data.fd = sock;
    if (epoll_ctl(epoll_, EPOLL_CTL_ADD, sock, &ev) != 0) {
      refuse(sock, "503 Service Unavailable");
      return false;
    }
    waiting_[sock] = now_s();
    return true;
  }

  // Whether the socket's request header is all there (1), not yet (0), or it is gone (-1).
  static int header_complete(int fd) {
    static thread_local char buf[kMaxHeader];
    const ssize_t n = recv(fd, buf, sizeof buf, MSG_PEEK | MSG_DONTWAIT);
    if (n == 0) return -1;
    if (n < 0) return errno == EAGAIN || errno == EWOULDBLOCK ? 0 : -1;
    if (static_cast<std::size_t>(n) >= sizeof buf) return 1;
    return std::string_view(buf, static_cast<std::size_t>(n)).find("\r\n\r\n") != std::string_view::npos ? 1 : 0;
  }

  void serve(int fd) {
    FrontStream stream(fd);
    bool closed = false;
    process_request(stream, /*close_connection=*/true, closed, nullptr);
    shutdown(fd, SHUT_RDWR);
    close(fd);
  }

  void front() {
    epoll_event events[64];
    while (!done_) {
      const int n = epoll_wait(epoll_, events, 64, 100);
      std::lock_guard<std::mutex> lock(mutex_);
      for (int i = 0; i < n; ++i) {
        const int fd = events[i].data.fd;
        if (waiting_.count(fd) == 0) continue;
        int ready = header_complete(fd);
        if (ready == 0 && (events[i].events & (EPOLLRDHUP | EPOLLHUP | EPOLLERR))) ready = -1;  // half a request, then gone
        if (ready == 0) continue;
        epoll_ctl(epoll_, EPOLL_CTL_DEL, fd, nullptr);
        waiting_.erase(fd);
        if (ready < 0) {
          close(fd);
        } else {
          workers_.enqueue([this, fd] { serve(fd); });
        }
      }
      const double t = now_s();
      for (auto it = waiting_.begin(); it != waiting_.end();) {
        if (t - it->second < kHeaderTimeout_s) {
          ++it;
          continue;
        }
        epoll_ctl(epoll_, EPOLL_CTL_DEL, it->first, nullptr);
        refuse(it->first, "408 Request Timeout");
        it = waiting_.erase(it);
      }
    }
  }

  httplib::ThreadPool workers_;
  int epoll_ = -1;
  std::mutex mutex_;
  std::map<int, double> waiting_;  // socket -> when it was accepted
  std::atomic<bool> done_{false};
  std::thread front_;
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
  s.new_task_queue = [] { return new httplib::ThreadPool(2); };  // they only hand sockets to the front
  s.set_payload_max_length(4096);  // nothing takes a body
  // SO_REUSEADDR only: the library's default adds SO_REUSEPORT, with which a second monitor
  // on the same port binds too and the kernel shares the connections between the two.
  s.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });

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
