// services/dds/link/fastdds_thread_id.cpp: every program that links gyrocosim_dds answers
// Fast DDS's WriterProxy::get_thread_id() itself (the library's debug assertions call it
// on every WriterProxy access). The answer must be the calling thread's kernel id, in
// every thread and in a forked child, and it must be this program's definition that the
// dynamic linker binds, not the library's syscall.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

namespace {

using ThreadIdFn = int (*)(const void*);
constexpr const char* kSymbol = "_ZNK8eprosima8fastrtps4rtps11WriterProxy13get_thread_idEv";

ThreadIdFn bound_definition() {
  // Uses libfastrtps, as every service does, so that it is loaded (creates no entity).
  if (eprosima::fastdds::dds::DomainParticipantFactory::get_instance() == nullptr) return nullptr;
  void* f = dlsym(RTLD_DEFAULT, kSymbol);
  return reinterpret_cast<ThreadIdFn>(f);
}

int kernel_tid() { return static_cast<int>(syscall(SYS_gettid)); }

TEST(FastddsThreadId, TheProgramsOwnDefinitionIsBound) {
  ThreadIdFn f = bound_definition();
  ASSERT_NE(f, nullptr) << kSymbol << " is not defined in this process";
  Dl_info info{};
  ASSERT_NE(dladdr(reinterpret_cast<void*>(f), &info), 0);
  char bound[PATH_MAX] = {};
  char exe[PATH_MAX] = {};
  ASSERT_NE(realpath(info.dli_fname, bound), nullptr) << info.dli_fname;
  ASSERT_NE(realpath("/proc/self/exe", exe), nullptr);
  EXPECT_EQ(std::string(bound), std::string(exe)) << "bound in " << bound << ", not in the program";
}

TEST(FastddsThreadId, AnswersEachThreadsOwnId) {
  ThreadIdFn f = bound_definition();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f(nullptr), kernel_tid());
  EXPECT_EQ(f(nullptr), kernel_tid());  // the cached answer too
  int in_thread[2] = {0, 0};
  int kernel[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    std::thread t([&, i] {
      in_thread[i] = f(nullptr);
      kernel[i] = kernel_tid();
    });
    t.join();
    EXPECT_EQ(in_thread[i], kernel[i]) << "thread " << i;
  }
  EXPECT_NE(in_thread[0], kernel_tid());
}

TEST(FastddsThreadId, AnswersAForkedChildsNewId) {
  ThreadIdFn f = bound_definition();
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(f(nullptr), kernel_tid());  // cached in the parent before the fork
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) _exit(f(nullptr) == kernel_tid() ? 0 : 1);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the child got its parent's thread id";
}

}  // namespace
