// services/dds/link/fastdds_session_key.cpp: every program that links gyrocosim_dds derives
// Fast DDS's AES-GCM-GMAC session keys through a per-thread cache in front of the library's
// own derivation. The program's definition must be the one the dynamic linker binds, and
// every key it answers (first derivation and cache hit alike) must equal the library's,
// bit for bit, for sender and receiver-specific keys, both key sizes and many sessions.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <string>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

namespace {

using Key = std::array<std::uint8_t, 32>;
using Derive = void (*)(void*, Key&, bool, const Key&, const Key&, std::uint32_t, int);
constexpr const char* kSymbol =
    "_ZN8eprosima8fastrtps4rtps8security20AESGCMGMAC_Transform18compute_sessionkeyERSt5arrayIhLm32EEbRKS5_S8_ji";

Derive lookup(void* where) {
  // libfastrtps loaded, as in every service (no entity is created).
  if (eprosima::fastdds::dds::DomainParticipantFactory::get_instance() == nullptr) return nullptr;
  return reinterpret_cast<Derive>(dlsym(where, kSymbol));
}

Key random_key(std::mt19937& rng) {
  Key k;
  for (auto& b : k) b = static_cast<std::uint8_t>(rng());
  return k;
}

TEST(SessionKey, TheProgramsDefinitionIsBound) {
  const Derive bound = lookup(RTLD_DEFAULT);
  const Derive library = lookup(RTLD_NEXT);
  ASSERT_NE(bound, nullptr);
  ASSERT_NE(library, nullptr) << "libfastrtps defines no " << kSymbol;
  Dl_info info{};
  ASSERT_NE(dladdr(reinterpret_cast<void*>(bound), &info), 0);
  EXPECT_EQ(std::string(info.dli_fname).find("libfastrtps"), std::string::npos)
      << "the library's own derivation is bound (" << info.dli_fname << "): the cache is not in use";
  EXPECT_NE(bound, library);
}

TEST(SessionKey, EqualsTheLibrarysBitForBit) {
  const Derive cached = lookup(RTLD_DEFAULT);
  const Derive library = lookup(RTLD_NEXT);
  ASSERT_NE(cached, nullptr);
  ASSERT_NE(library, nullptr);
  char transform[256] = {};  // the derivation does not use its object
  int different = 0;
  for (int round = 0; round < 200; ++round) {
    // Few master keys and sessions, asked again and again: hits, misses and evictions.
    std::mt19937 pick(static_cast<unsigned>(round % 23));
    const Key master = random_key(pick), salt = random_key(pick);
    const std::uint32_t session = static_cast<std::uint32_t>(round % 5);
    const bool receiver_specific = round % 3 == 0;
    const int key_len = round % 2 == 0 ? 32 : 16;
    Key expected{}, got{};
    library(transform, expected, receiver_specific, master, salt, session, key_len);
    for (int again = 0; again < 2; ++again) {
      got.fill(0);
      cached(transform, got, receiver_specific, master, salt, session, key_len);
      ASSERT_EQ(got, expected) << "round " << round << ", call " << again;
    }
    Key next{};
    library(transform, next, receiver_specific, master, salt, session + 1, key_len);
    different += next != expected ? 1 : 0;
  }
  EXPECT_EQ(different, 200) << "another session must give another key (the test would not see a stale hit)";
}

}  // namespace
