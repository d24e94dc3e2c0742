// API keys: a key is 32 random bytes (OpenSSL RAND_bytes, the operating system's CSPRNG) as 64
// lower-case hex characters, shown once when created; the store keeps only its SHA-256
// (FIPS 180-4) in hex, so a leaked database does not leak usable keys. 256 random bits make
// guessing hopeless, so an unsalted fast hash is enough (no password stretching needed).
#pragma once

#include <string>
#include <string_view>

namespace apmap::storage {

// SHA-256 of bytes as 64 lower-case hex characters.
std::string Sha256Hex(std::string_view bytes);

// A new random key. Throws StoreError when the random generator fails.
std::string NewApiKey();

}  // namespace apmap::storage
