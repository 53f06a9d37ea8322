// The roles of DESIGN.md ("HTTP API") and who is asking: a bearer token resolves to a Principal.
// Thread-safety: plain values and pure functions.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

namespace st::server::auth {

enum class Role { kAdmin, kCoordinator, kInstructor, kTrainee, kDevice };

const char* ToString(Role role);
std::optional<Role> ParseRole(const std::string& name);

// A set of roles as a bit mask, for route tables: Roles{Role::kAdmin, Role::kCoordinator}.
class Roles {
 public:
  Roles(std::initializer_list<Role> roles) {
    for (Role r : roles) bits_ |= Bit(r);
  }
  bool has(Role r) const { return (bits_ & Bit(r)) != 0; }
  static Roles All() { return {Role::kAdmin, Role::kCoordinator, Role::kInstructor, Role::kTrainee, Role::kDevice}; }

 private:
  static unsigned Bit(Role r) { return 1u << static_cast<unsigned>(r); }
  unsigned bits_ = 0;
};

struct Principal {
  std::int64_t token_id = 0;
  Role role = Role::kTrainee;
  std::optional<std::int64_t> trainee_id;  // set for the trainee role: the only trainee it may see
};

}  // namespace st::server::auth
