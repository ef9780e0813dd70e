#pragma once
// The lockstep loop of a service on the critical path (plant, correction computer), run
// from two threads. Fast DDS's receive thread runs the next step as soon as its last
// input arrives (on_data_available), so the sample is used where it lands: waking this
// service's main thread for it cost more than half of each round trip (gyro-bench-pingpong
// --wait slice against --wait inline; the figures are in the README's Performance). The
// main thread keeps the session (faults, signals, liveliness, the status topic) and runs
// the steps that had to wait for something else (the logger's window, the pace).
//
// Every step runs under one mutex, in step order, whichever thread runs it; so does every
// use of the Session. The results cannot depend on which thread ran a step.
//
// Declare the StepLoop before the service's readers and writers: they are deleted first
// (no callback can run once a reader is deleted), the loop's listener last.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "gyrocosim/dds/session.hpp"

namespace gyrocosim::dds {

class StepLoop {
 public:
  using Clock = std::chrono::steady_clock;

  // What try_step() did: a step; nothing, waiting for an input sample (its arrival
  // calls try_step again); or nothing, waiting for something the main thread looks
  // after until `until`: the pace, or the flow-control window (the logger's progress,
  // read from the status topic: a status sample's arrival wakes the main thread).
  struct Progress {
    enum Kind { stepped, waiting_for_input, blocked } kind;
    Clock::time_point until{};
  };
  static Progress stepped() { return {Progress::stepped}; }
  static Progress waiting_for_input() { return {Progress::waiting_for_input}; }
  static Progress blocked_until(Clock::time_point until) { return {Progress::blocked, until}; }
  static Progress blocked_on_window() { return {Progress::blocked, Clock::now() + kWaitSlice}; }

  explicit StepLoop(Session& session);
  ~StepLoop();
  StepLoop(const StepLoop&) = delete;
  StepLoop& operator=(const StepLoop&) = delete;

  // The readers whose arrivals run try_step(); call before run().
  template <class R>
  void watch(R& reader) {
    reader.set_arrival_listener(&listener_);
  }

  // Runs try_step() until done(); rethrows the first error of either thread. On return
  // or throw, no step runs any more (the receive thread's calls become no-ops).
  // `before_wait`, if given, is called by the main thread (as a step, under the mutex)
  // each time it goes to wait, i.e. at least once a kWaitSlice while the loop runs or
  // stalls: the plant sends the records it holds (a stalled loop still reaches the logger).
  void run(const std::function<Progress()>& try_step, const std::function<bool()>& done,
           const std::function<void()>& before_wait = {});

 private:
  class Listener : public eprosima::fastdds::dds::DataReaderListener {
   public:
    explicit Listener(StepLoop& loop) : loop_(loop) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;

   private:
    StepLoop& loop_;
  };

  // Runs as many steps as are ready; m_ held. Returns the last Progress.
  Progress run_ready();

  Session& session_;
  Listener listener_;
  std::mutex m_;
  std::condition_variable wake_main_;
  const std::function<Progress()>* try_step_ = nullptr;  // set while run() runs
  const std::function<bool()>* done_ = nullptr;
  bool blocked_ = false;  // the receive thread saw a step blocked: the main thread must look
  std::atomic<bool> arrived_{false};  // a sample arrived since m_'s holder last looked
  std::atomic<bool> status_arrived_{false};  // a status sample arrived since the main thread last polled
  std::exception_ptr error_;
};

}  // namespace gyrocosim::dds
