#include "cobuild/physics/world_model.hpp"

namespace cobuild::physics {

std::string_view block_kind_name(BlockKind kind) {
  switch (kind) {
    case BlockKind::A:
      return "A";
    case BlockKind::B:
      return "B";
    case BlockKind::C:
      return "C";
  }
  return "?";
}

}  // namespace cobuild::physics
