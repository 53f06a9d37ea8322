// Bearer tokens: random secrets shown once, stored only as SHA-256 (OpenSSL), compared in constant time;
// the bootstrap admin token of a new database (DESIGN.md, "HTTP API").
// Thread-safety: the free functions are thread-safe; a TokenAuthenticator is thread-safe.
#pragma once
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>

#include "server/auth/roles.h"
#include "server/store/store.h"

namespace st::server::auth {

// Lower-case hex SHA-256 of bytes.
std::string Sha256Hex(std::string_view bytes);
// A new secret: "st_" + 43 base64url characters (256 random bits from OpenSSL's RAND_bytes).
std::string NewTokenSecret();
// Equality that takes the same time wherever the strings differ (CRYPTO_memcmp); sizes are not secret.
bool ConstantTimeEqual(std::string_view a, std::string_view b);

// Creates a token in the store and returns its secret (never stored). Throws std::invalid_argument for a
// trainee token without trainee id.
std::string CreateToken(store::Store& store, Role role, std::optional<std::int64_t> trainee_id,
                        const std::string& label, std::int64_t* id_out = nullptr);

// On a database without any token, creates an admin token and writes its secret to `token_file` with mode
// 0600 (created exclusively, never following an existing file). Returns the file written, or nothing when
// tokens existed already.
std::optional<std::filesystem::path> EnsureBootstrapAdmin(store::Store& store, const std::filesystem::path& token_file);

class TokenAuthenticator {
 public:
  explicit TokenAuthenticator(store::Store& store) : store_(store) {}
  // The principal of an "Authorization: Bearer <secret>" header value; nothing when missing, malformed,
  // unknown or revoked.
  std::optional<Principal> authenticate(const std::string& authorization_header);
  // Forgets cached lookups (after a revocation).
  void invalidate();

 private:
  store::Store& store_;
  std::mutex mutex_;
  std::unordered_map<std::string, Principal> cache_;  // by SHA-256 hex of the secret
};

}  // namespace st::server::auth
