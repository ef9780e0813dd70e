#include "gyrocosim/dds/step_loop.hpp"

#include <algorithm>
#include <thread>

namespace gyrocosim::dds {

namespace {
constexpr int kLockAttempts = 64;
}  // namespace

StepLoop::StepLoop(Session& session) : session_(session), listener_(*this) {
  session_.set_status_arrival_hook([this] {
    status_arrived_.store(true);
    wake_main_.notify_one();
  });
}

StepLoop::~StepLoop() { session_.set_status_arrival_hook({}); }

StepLoop::Progress StepLoop::run_ready() {
  while (!(*done_)()) {
    const Progress p = (*try_step_)();
    if (p.kind != Progress::stepped) return p;
  }
  return stepped();
}

void StepLoop::Listener::on_data_available(eprosima::fastdds::dds::DataReader* /*reader*/) {
  // Fast DDS's receive thread, holding the reader's own mutex: it must never wait for m_
  // (the main thread holds m_ while it takes samples, which needs that mutex). When m_ is
  // taken, the holder sees `arrived_` and runs the step itself.
  loop_.arrived_.store(true);
  // m_ is held for microseconds at a time; a short bounded retry also covers the moment
  // between the main thread's last look at `arrived_` and its going to sleep.
  bool locked = loop_.m_.try_lock();
  for (int i = 0; !locked && i < kLockAttempts; ++i) {
    std::this_thread::yield();
    locked = loop_.m_.try_lock();
  }
  if (!locked) {  // the main thread is taking samples: it will see `arrived_`
    loop_.wake_main_.notify_one();
    return;
  }
  std::lock_guard<std::mutex> lock(loop_.m_, std::adopt_lock);
  if (loop_.try_step_ == nullptr || loop_.error_) return;  // not running (any more)
  try {
    Progress p = stepped();
    while (loop_.arrived_.exchange(false)) p = loop_.run_ready();
    if (p.kind == Progress::blocked) loop_.blocked_ = true;
    if (p.kind == Progress::blocked || (*loop_.done_)()) loop_.wake_main_.notify_one();
  } catch (...) {
    // Nothing may escape into the middleware: the main thread rethrows it.
    loop_.error_ = std::current_exception();
    loop_.wake_main_.notify_one();
  }
}

void StepLoop::run(const std::function<Progress()>& try_step, const std::function<bool()>& done,
                   const std::function<void()>& before_wait) {
  std::unique_lock<std::mutex> lock(m_);
  // Destroyed before `lock` (so with m_ held), on return and on throw alike.
  struct Stop {
    StepLoop& loop;
    ~Stop() {
      loop.try_step_ = nullptr;
      loop.done_ = nullptr;
    }
  } stop{*this};
  try_step_ = &try_step;
  done_ = &done;
  for (;;) {
    if (error_) std::rethrow_exception(error_);
    status_arrived_.store(false);
    session_.poll();  // faults, signals, liveliness, the logger's progress
    blocked_ = false;
    arrived_.store(false);
    Progress p = run_ready();
    while (arrived_.exchange(false) && !done()) p = run_ready();  // arrivals it could not run
    if (done()) return;
    if (before_wait) before_wait();
    const auto now = Clock::now();
    // Waiting for an input: its arrival runs the next step in the receive thread; this
    // thread looks after the session once a slice. Blocked: this thread runs the step
    // once it may (the logger's progress arrives on the status topic read by poll()).
    const auto until = p.kind == Progress::blocked ? std::min(p.until, now + kWaitSlice) : now + kWaitSlice;
    wake_main_.wait_until(lock, until, [&] {
      return error_ != nullptr || done() || arrived_.load() || (p.kind != Progress::blocked && blocked_) ||
             (p.kind == Progress::blocked && status_arrived_.load());
    });
  }
}

}  // namespace gyrocosim::dds
