#pragma once
// cobuild's version, fixed at build time: `git describe --tags --dirty` of the source tree when it
// has a tag, else the project version with the commit ("0.1.0+gc3c8773", "-dirty" when the tree
// had uncommitted changes), else the project version alone (a tree without git).
#include <string_view>

namespace cobuild::sim {

std::string_view version();

}  // namespace cobuild::sim
