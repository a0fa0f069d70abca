#pragma once
// The cobuild command line: `cobuild run`, `cobuild sweep`, `--help` on each.
#include <iosfwd>
#include <string>
#include <vector>

namespace cobuild::sim {

// Exit codes: 0 ok, 1 bad scene or a failed output, 2 bad command line, 3 invariants violated
// (with --check-invariants).
int cli_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// Parses "START:STOP:STEP" (inclusive), "A,B,C" or "A" into loss rates in [0, 1]; throws
// std::invalid_argument naming what was expected.
std::vector<double> parse_loss_list(const std::string& text);
// Parses "A,B,C", "A" or "FIRST:LAST" into non-negative counts.
std::vector<int> parse_count_list(const std::string& text);

}  // namespace cobuild::sim
