// Compiled into every program that links gyrocosim_dds (an INTERFACE source, as
// fastdds_thread_id.cpp): Fast DDS's session keys, derived once instead of per sample.
//
// With DDS Security, Fast DDS 2.9.1's AES-GCM-GMAC plugin derives the session key
// (HMAC-SHA256 of the master key, the master salt and the session id, DDS Security 9.5.3.3)
// for every payload it decodes, although it changes only when the writer starts a new
// session; with OpenSSL 3 each derivation sets up an HMAC key and context through the
// provider machinery, which cost each of the plant and the correction computer about a
// sixth of its CPU per step (perf, README "Security"). The derivation is a pure function of
// its arguments, so this definition, which the dynamic linker prefers to the library's (the
// library calls it through its PLT), keeps the last few results per thread and asks the
// library's own definition (dlsym RTLD_NEXT) only for a key it has not derived yet: the
// keys are the library's, bit for bit (tests/security/session_key_test.cpp). The cache
// holds what the library holds anyway (derived from the master keys in its memory).
#include <dlfcn.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

using Key = std::array<std::uint8_t, 32>;
// void AESGCMGMAC_Transform::compute_sessionkey(std::array<uint8_t, 32>& session_key,
//     bool receiver_specific, const std::array<uint8_t, 32>& master_key,
//     const std::array<uint8_t, 32>& master_salt, uint32_t session_id, int key_len),
// a non-static member: `this` comes first.
constexpr const char* kSymbol =
    "_ZN8eprosima8fastrtps4rtps8security20AESGCMGMAC_Transform18compute_sessionkeyERSt5arrayIhLm32EEbRKS5_S8_ji";
using Original = void (*)(void*, Key&, bool, const Key&, const Key&, std::uint32_t, int);

Original original() {
  static const Original next = [] {
    auto* f = reinterpret_cast<Original>(dlsym(RTLD_NEXT, kSymbol));
    if (f == nullptr) {
      // Only reached from the library itself, so it must define the symbol.
      std::fprintf(stderr, "fastdds_session_key: %s not found in libfastrtps: %s\n", kSymbol, dlerror());
      std::abort();
    }
    return f;
  }();
  return next;
}

struct Entry {
  bool used = false;
  bool receiver_specific = false;
  std::uint32_t session_id = 0;
  int key_len = 0;
  Key master_key{}, master_salt{}, session_key{};
};
// A writer's and a few readers' sessions per thread: 8 is plenty, the oldest goes first.
constexpr int kEntries = 8;
thread_local Entry cache[kEntries];
thread_local int next_slot = 0;

}  // namespace

extern "C" __attribute__((visibility("default"), used)) void gyrocosim_compute_sessionkey(
    void* transform, Key& session_key, bool receiver_specific, const Key& master_key, const Key& master_salt,
    std::uint32_t session_id, int key_len) __asm__(
    "_ZN8eprosima8fastrtps4rtps8security20AESGCMGMAC_Transform18compute_sessionkeyERSt5arrayIhLm32EEbRKS5_S8_ji");

extern "C" void gyrocosim_compute_sessionkey(void* transform, Key& session_key, bool receiver_specific,
                                             const Key& master_key, const Key& master_salt,
                                             std::uint32_t session_id, int key_len) {
  for (const Entry& e : cache) {
    if (e.used && e.session_id == session_id && e.receiver_specific == receiver_specific && e.key_len == key_len &&
        e.master_key == master_key && e.master_salt == master_salt) {
      session_key = e.session_key;
      return;
    }
  }
  original()(transform, session_key, receiver_specific, master_key, master_salt, session_id, key_len);
  Entry& e = cache[next_slot];
  next_slot = (next_slot + 1) % kEntries;
  e = Entry{true, receiver_specific, session_id, key_len, master_key, master_salt, session_key};
}
