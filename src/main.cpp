// PLACEHOLDER (sim helper replaces): the cobuild CLI.
#include <cstdio>

int main() {
  std::puts("cobuild: not implemented yet");
  return 1;
}
