#include "io/sha256.hpp"

#include <nettle/sha2.h>

#include <array>
#include <cstdio>
#include <memory>

#include "io/atomic_file.hpp"

namespace aerobpm {

namespace {

// Nettle's SHA-256 (Debian nettle-dev) behind the two calls the provenance needs.
class Sha256 {
 public:
  Sha256() { sha256_init(&ctx_); }
  void update(const unsigned char* data, std::size_t n) { sha256_update(&ctx_, n, data); }
  std::string hex() {
    std::array<std::uint8_t, SHA256_DIGEST_SIZE> digest{};
    sha256_digest(&ctx_, digest.size(), digest.data());
    static constexpr char kHex[] = "0123456789abcdef";
    std::string out;
    for (std::uint8_t b : digest) out += kHex[b >> 4], out += kHex[b & 15];
    return out;
  }

 private:
  sha256_ctx ctx_{};
};

}  // namespace

std::string sha256_hex(std::string_view data) {
  Sha256 h;
  h.update(reinterpret_cast<const unsigned char*>(data.data()), data.size());
  return h.hex();
}

std::string sha256_file(const std::string& path) {
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw_system_error(path, "cannot open the file for its checksum");
  Sha256 h;
  std::array<unsigned char, 1 << 16> buffer;
  for (;;) {
    const std::size_t n = std::fread(buffer.data(), 1, buffer.size(), f.get());
    h.update(buffer.data(), n);
    if (n < buffer.size()) {
      if (std::ferror(f.get())) throw_system_error(path, "cannot read the file for its checksum");
      break;
    }
  }
  return h.hex();
}

}  // namespace aerobpm
