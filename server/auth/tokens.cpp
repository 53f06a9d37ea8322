#include "server/auth/tokens.h"

#include <fcntl.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/rand.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace st::server::auth {

const char* ToString(Role role) {
  switch (role) {
    case Role::kAdmin: return "admin";
    case Role::kCoordinator: return "coordinator";
    case Role::kInstructor: return "instructor";
    case Role::kTrainee: return "trainee";
    case Role::kDevice: return "device";
  }
  return "device";
}

std::optional<Role> ParseRole(const std::string& name) {
  for (Role r : {Role::kAdmin, Role::kCoordinator, Role::kInstructor, Role::kTrainee, Role::kDevice})
    if (name == ToString(r)) return r;
  return std::nullopt;
}

std::string Sha256Hex(std::string_view bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &len, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("OpenSSL SHA-256 failed");
  static const char* hex = "0123456789abcdef";
  std::string out(2 * len, '0');
  for (unsigned i = 0; i < len; ++i) {
    out[2 * i] = hex[digest[i] >> 4];
    out[2 * i + 1] = hex[digest[i] & 15];
  }
  return out;
}

std::string NewTokenSecret() {
  unsigned char raw[32];
  if (RAND_bytes(raw, sizeof raw) != 1) throw std::runtime_error("OpenSSL RAND_bytes failed");
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
  std::string out = "st_";
  unsigned buffer = 0;
  int bits = 0;
  for (unsigned char c : raw) {
    buffer = (buffer << 8) | c;
    bits += 8;
    while (bits >= 6) {
      out += alphabet[(buffer >> (bits - 6)) & 63];
      bits -= 6;
    }
  }
  if (bits > 0) out += alphabet[(buffer << (6 - bits)) & 63];
  return out;
}

bool ConstantTimeEqual(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  return CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0;
}

std::string CreateToken(store::Store& store, Role role, std::optional<std::int64_t> trainee_id,
                        const std::string& label, std::int64_t* id_out) {
  if (role == Role::kTrainee && !trainee_id) throw std::invalid_argument("a trainee token needs a trainee id");
  if (role != Role::kTrainee) trainee_id.reset();
  const std::string secret = NewTokenSecret();
  store::TokenRecord record;
  record.sha256_hex = Sha256Hex(secret);
  record.role = ToString(role);
  record.trainee_id = trainee_id;
  record.label = label;
  const auto id = store.create_token(record);
  if (id_out) *id_out = id;
  return secret;
}

std::optional<std::filesystem::path> EnsureBootstrapAdmin(store::Store& store, const std::filesystem::path& token_file) {
  if (!store.list_tokens().empty()) return std::nullopt;
  // Open before creating the token so that a file we cannot write never leaves an unknown admin token.
  const int fd = ::open(token_file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
  if (fd < 0)
    throw std::runtime_error("cannot create bootstrap token file " + token_file.string() + ": " +
                             std::strerror(errno) + (errno == EEXIST ? " (remove the stale file)" : ""));
  std::string secret;
  try {
    secret = CreateToken(store, Role::kAdmin, std::nullopt, "bootstrap admin");
  } catch (...) {
    ::close(fd);
    ::unlink(token_file.c_str());
    throw;
  }
  const std::string line = secret + "\n";
  const bool ok = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size()) && ::fsync(fd) == 0;
  ::close(fd);
  if (!ok) throw std::runtime_error("cannot write bootstrap token file " + token_file.string());
  return token_file;
}

std::optional<Principal> TokenAuthenticator::authenticate(const std::string& header) {
  static constexpr std::string_view kPrefix = "Bearer ";
  if (header.size() <= kPrefix.size() || header.compare(0, kPrefix.size(), kPrefix) != 0) return std::nullopt;
  const std::string_view secret = std::string_view(header).substr(kPrefix.size());
  if (secret.size() > 256) return std::nullopt;
  const std::string hash = Sha256Hex(secret);
  {
    std::lock_guard lock(mutex_);
    auto it = cache_.find(hash);
    if (it != cache_.end()) return it->second;
  }
  const auto record = store_.find_token(hash);
  // The lookup is by hash; the comparison of what came back is constant-time all the same, so that no
  // code path compares secret-derived bytes with an early exit.
  if (!record || record->revoked_at || !ConstantTimeEqual(record->sha256_hex, hash)) return std::nullopt;
  const auto role = ParseRole(record->role);
  if (!role) return std::nullopt;
  Principal p{record->id, *role, record->trainee_id};
  std::lock_guard lock(mutex_);
  cache_[hash] = p;
  return p;
}

void TokenAuthenticator::invalidate() {
  std::lock_guard lock(mutex_);
  cache_.clear();
}

}  // namespace st::server::auth
