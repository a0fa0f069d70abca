// PLACEHOLDER (sim helper replaces): the kinematic backend.
#include "cobuild/physics/backend.hpp"

namespace cobuild::physics {
std::unique_ptr<WorldBackend> make_kinematic_backend(const WorldModel&, const coord::Mission&,
                                                     std::uint64_t) {
  return nullptr;
}
}  // namespace cobuild::physics
