#include "apmap/storage/store.h"

namespace apmap::storage {

std::string_view RoleName(Role role) {
  switch (role) {
    case Role::kContributor:
      return "contributor";
    case Role::kReader:
      return "reader";
    case Role::kAdmin:
      return "admin";
  }
  return "reader";
}

std::optional<Role> RoleFromName(std::string_view name) {
  for (Role r : {Role::kContributor, Role::kReader, Role::kAdmin}) {
    if (RoleName(r) == name) return r;
  }
  return std::nullopt;
}

}  // namespace apmap::storage
