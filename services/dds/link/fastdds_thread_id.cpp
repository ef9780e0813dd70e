// Compiled into every program that links gyrocosim_dds (an INTERFACE source, so that the
// linker cannot leave it out): a cheaper WriterProxy::get_thread_id() for Fast DDS.
//
// Debian's libfastrtps 2.9.1 is built without NDEBUG, so its debug assertions are on:
// every WriterProxy method asserts that the calling thread owns the proxy's mutex, and
// asks the kernel who it is (syscall(SYS_gettid)) each time - about 14 times per step on
// each side of the closed loop, at ~1.1 us a call on this VM. A thread's id never changes,
// so this definition, which the dynamic linker prefers to the library's (the library calls
// it through its PLT), asks once per thread and keeps the answer. The assertion itself
// still runs. With a Fast DDS built with NDEBUG the library has no such function and this
// one is never called.
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace {

thread_local pid_t cached_tid = 0;

// A forked child's thread has a new id but inherits the parent's thread_local copy.
void forget_tid_in_child() { cached_tid = 0; }
const int atfork_registered = pthread_atfork(nullptr, nullptr, forget_tid_in_child);

}  // namespace

// int eprosima::fastrtps::rtps::WriterProxy::get_thread_id() const, by its mangled name:
// the class declares it only inside Fast DDS's own build.
extern "C" __attribute__((visibility("default"), used)) int
gyrocosim_writer_proxy_thread_id(const void* /*writer_proxy*/) __asm__(
    "_ZNK8eprosima8fastrtps4rtps11WriterProxy13get_thread_idEv");

extern "C" int gyrocosim_writer_proxy_thread_id(const void* /*writer_proxy*/) {
  (void)atfork_registered;
  if (cached_tid == 0) cached_tid = static_cast<pid_t>(syscall(SYS_gettid));
  return cached_tid;
}
