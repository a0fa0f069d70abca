// PLACEHOLDER (box2d helper replaces): the box2d backend.
#include "cobuild/physics/backend.hpp"

namespace cobuild::physics {
std::unique_ptr<WorldBackend> make_box2d_backend(const WorldModel&, const coord::Mission&,
                                                 std::uint64_t) {
  return nullptr;
}
}  // namespace cobuild::physics
