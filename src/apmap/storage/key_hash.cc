#include "apmap/storage/key_hash.h"

#include <openssl/evp.h>
#include <openssl/rand.h>

#include <array>

#include "apmap/storage/store.h"

namespace apmap::storage {
namespace {

std::string Hex(const unsigned char* data, std::size_t size) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * size);
  for (std::size_t i = 0; i < size; ++i) {
    out.push_back(kDigits[data[i] >> 4]);
    out.push_back(kDigits[data[i] & 0x0f]);
  }
  return out;
}

}  // namespace

std::string Sha256Hex(std::string_view bytes) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int size = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest.data(), &size, EVP_sha256(), nullptr) != 1) {
    throw StoreError("SHA-256 failed (OpenSSL EVP_Digest)");
  }
  return Hex(digest.data(), size);
}

std::string NewApiKey() {
  std::array<unsigned char, 32> bytes{};
  if (RAND_bytes(bytes.data(), static_cast<int>(bytes.size())) != 1) {
    throw StoreError("no random bytes for a key (OpenSSL RAND_bytes failed)");
  }
  return Hex(bytes.data(), bytes.size());
}

}  // namespace apmap::storage
