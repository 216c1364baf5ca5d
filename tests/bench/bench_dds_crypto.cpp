// What Fast DDS 2.9.1's builtin.AES-GCM-GMAC plugin (AESGCMGMAC_Transform.cpp)
// spends per protected sample, with the same OpenSSL 3 calls: the reader
// derives the session key again for every sample it decodes (HMAC-SHA256 with
// a fresh EVP_PKEY), then runs AES-128-GCM (data ENCRYPT) or GMAC (data SIGN)
// over the payload with a fresh cipher context. Sizes: a sensor_msgs/Imu
// sample (~100 B) and one 752x480 mono8 image (docs/dds.md, "Cost of security").
//   taskset -c 1 build/bin/bench_dds_crypto
#include <benchmark/benchmark.h>
#include <openssl/evp.h>

#include <array>
#include <cstdint>
#include <vector>

namespace {

void BM_SessionKeyPerReceivedSample(benchmark::State& state) {
  const std::array<unsigned char, 16> master_key{1};
  const std::array<unsigned char, 30> source{2};  // "SessionKey" + salt + session id
  std::array<unsigned char, 32> key{};
  for (auto _ : state) {
    EVP_PKEY* pkey = EVP_PKEY_new_mac_key(EVP_PKEY_HMAC, nullptr, master_key.data(), master_key.size());
    EVP_MD_CTX* ctx = EVP_MD_CTX_new();
    EVP_DigestSignInit(ctx, nullptr, EVP_sha256(), nullptr, pkey);
    EVP_DigestSignUpdate(ctx, source.data(), source.size());
    size_t n = key.size();
    EVP_DigestSignFinal(ctx, key.data(), &n);
    EVP_MD_CTX_free(ctx);
    EVP_PKEY_free(pkey);
    benchmark::DoNotOptimize(key);
  }
}
BENCHMARK(BM_SessionKeyPerReceivedSample);

/// range(0): payload bytes; range(1): 1 = AES-128-GCM (ENCRYPT), 0 = GMAC (SIGN: the payload is only authenticated).
void BM_PayloadProtection(benchmark::State& state) {
  const auto bytes = static_cast<int>(state.range(0));
  const bool encrypt = state.range(1) != 0;
  const std::array<unsigned char, 16> key{3};
  const std::array<unsigned char, 12> iv{4};
  std::vector<unsigned char> in(static_cast<size_t>(bytes), 7), out(static_cast<size_t>(bytes) + 32);
  std::array<unsigned char, 16> tag{};
  for (auto _ : state) {
    EVP_CIPHER_CTX* c = EVP_CIPHER_CTX_new();
    EVP_EncryptInit(c, EVP_aes_128_gcm(), key.data(), iv.data());
    int n = 0, f = 0;
    EVP_EncryptUpdate(c, encrypt ? out.data() : nullptr, &n, in.data(), bytes);
    EVP_EncryptFinal(c, out.data() + n, &f);
    EVP_CIPHER_CTX_ctrl(c, EVP_CTRL_GCM_GET_TAG, static_cast<int>(tag.size()), tag.data());
    EVP_CIPHER_CTX_free(c);
    benchmark::DoNotOptimize(tag);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * bytes);
}
BENCHMARK(BM_PayloadProtection)->ArgsProduct({{100, 752 * 480}, {1, 0}})->ArgNames({"bytes", "encrypt"});

}  // namespace

BENCHMARK_MAIN();
