// `cobuild generate`: writes a scene from a few parameters (scene_generate.hpp), checked by the
// scene loader before it is written.
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "scene_internal.hpp"

namespace cobuild::sim::cli {
namespace {

const char* const kGenerateHelp =
    "usage: cobuild generate [options]\n"
    "\n"
    "Writes a scene: the construction mission grown to any size. The paper's robot and block\n"
    "kinds A, B, C (1, 2, 3 robots); sites against the left wall, each filled in the paper's "
    "order\n"
    "(A deepest, then B, then C at the mouth; a push soft-depends on its site's level below); the\n"
    "team on a grid in front of them; blocks and pillars on a grid beyond, in a seeded order; a\n"
    "find and a push per block; robots that batch their queries (agent.robust.batch_queries).\n"
    "The scene is checked by the loader before it is written.\n"
    "  --robots N        team size, 1..1024 (default 10)\n"
    "  --mix F,A,B       the team's capability mix, shares of: finders (blob_finder, sonar), A/C\n"
    "                    pushers (+ prod_ac), B pushers (+ prod_b); default 2,4,3 (the paper's)\n"
    "  --blocks A,B,C    blocks of each kind, 1..4096 in all (default 1,3,1: the paper's five)\n"
    "  --sites N         construction sites, 1 to one per block (default 1); blocks go round "
    "robin\n"
    "  --arena WxH       the arena in m, each side up to 1000 (default: the smallest of about 4:3\n"
    "                    that holds the layout)\n"
    "  --obstacles N     pillars among the blocks, 0..4096 (default 0)\n"
    "  --range R         radios that reach R m and no further (radio.range_limited), R in\n"
    "                    [0.01, 1000000]; default: global broadcast\n"
    "  --seed S          where blocks and pillars go, and the pillars' sizes (default 1)\n"
    "  --name NAME       the scene's name, 1-64 letters, digits, '_' or '-' (default generated)\n"
    "  --out FILE.toml   where to write it (default: the standard output)\n"
    "e.g. a scale series: for n in 10 100 1000; do cobuild generate --robots $n --blocks\n"
    "$((n/10)),$((n/5)),$((n/10)) --sites $((n/25+1)) --out team$n.toml; done\n"
    "exit: 0 written; 1 the file cannot be written; 2 a bad flag or value.\n";

// "A,B,C": exactly `count` numbers, each parsed by `parse`.
template <class Parse>
auto parse_list(const std::string& flag, const std::string& text, std::size_t count,
                const std::string& expected, Parse parse) {
  std::vector<decltype(parse(std::string{}))> values;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, ',')) {
    const auto value = parse(part);
    if (!value) break;
    values.push_back(value);
  }
  if (values.size() != count || (!text.empty() && text.back() == ',')) {
    throw UsageError(flag + ": expected " + expected + ", got '" + text + "'");
  }
  return values;
}

std::array<double, 3> parse_mix(const std::string& flag, const std::string& text) {
  const auto values =
      parse_list(flag, text, 3, "three non-negative shares F,A,B", [](const std::string& part) {
        const auto v = parse_number<double>(part);
        return v && *v >= 0.0 ? v : std::nullopt;
      });
  if (*values[0] + *values[1] + *values[2] <= 0.0) {
    throw UsageError(flag + ": expected a share above 0 for some role, got '" + text + "'");
  }
  return {*values[0], *values[1], *values[2]};
}

std::array<int, 3> parse_blocks(const std::string& flag, const std::string& text) {
  const auto values =
      parse_list(flag, text, 3, "three whole numbers A,B,C (blocks of each kind)",
                 [](const std::string& part) {
                   const auto v = parse_number<int>(part);
                   return v && *v >= 0 && *v <= kGenerateMaxBlocks ? v : std::nullopt;
                 });
  const int total = *values[0] + *values[1] + *values[2];
  if (total < 1 || total > kGenerateMaxBlocks) {
    throw UsageError(flag + ": expected 1.." + std::to_string(kGenerateMaxBlocks) +
                     " blocks in all, got '" + text + "'");
  }
  return {*values[0], *values[1], *values[2]};
}

std::array<double, 2> parse_arena(const std::string& flag, const std::string& text) {
  const auto x = text.find('x');
  const auto side = [&](const std::string& part) {
    const auto v = parse_number<double>(part);
    return v && *v > 0.0 && *v <= kGenerateMaxSide ? v : std::nullopt;
  };
  const auto width = x == std::string::npos ? std::nullopt : side(text.substr(0, x));
  const auto height = x == std::string::npos ? std::nullopt : side(text.substr(x + 1));
  if (!width || !height) {
    throw UsageError(flag + ": expected WIDTHxHEIGHT in m, each in (0, 1000], got '" + text + "'");
  }
  return {*width, *height};
}

}  // namespace

std::optional<GenerateRequest> parse_generate_request(const std::vector<std::string>& argv) {
  Args args("generate", argv);
  GenerateRequest request;
  GenerateParams& p = request.params;
  while (!args.done()) {
    const std::string flag = args.next();
    if (flag == "--help" || flag == "-h") {
      return std::nullopt;
    } else if (flag == "--robots") {
      p.robots = static_cast<int>(parse_integer(flag, args.value(flag), 1, kGenerateMaxRobots));
    } else if (flag == "--mix") {
      p.mix = parse_mix(flag, args.value(flag));
    } else if (flag == "--blocks") {
      p.blocks = parse_blocks(flag, args.value(flag));
    } else if (flag == "--sites") {
      p.sites = static_cast<int>(parse_integer(flag, args.value(flag), 1, kGenerateMaxSites));
    } else if (flag == "--arena") {
      p.arena = parse_arena(flag, args.value(flag));
    } else if (flag == "--obstacles") {
      p.obstacles =
          static_cast<int>(parse_integer(flag, args.value(flag), 0, kGenerateMaxObstacles));
    } else if (flag == "--range") {
      const std::string text = args.value(flag);
      const auto value = parse_number<double>(text);
      if (!value || *value < kGenerateMinRange || *value > kGenerateMaxRange) {
        throw UsageError(flag + ": expected a range in m in [0.01, 1000000], got '" + text + "'");
      }
      p.range = *value;
    } else if (flag == "--seed") {
      p.seed = parse_seed(flag, args.value(flag));
    } else if (flag == "--name") {
      p.name = args.value(flag);
      if (!scene_detail::valid_scene_name(p.name)) {
        throw UsageError(flag + ": expected 1-64 letters, digits, '_' or '-', got '" + p.name +
                         "'");
      }
    } else if (flag == "--out") {
      request.out = parse_output_file(flag, args.value(flag), ".toml", "a scene file");
    } else {
      throw UsageError("unknown argument '" + flag + "' (see cobuild generate --help)");
    }
  }
  return request;
}

int generate_command(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  const std::optional<GenerateRequest> request = parse_generate_request(argv);
  if (!request) {
    out << kGenerateHelp;
    return kExitOk;
  }
  GeneratedScene scene;
  try {
    scene = generate_scene(request->params);
  } catch (const GenerateError& e) {
    throw UsageError(e.what());
  }
  const std::string path = request->out.value_or("generated.toml");
  // A scene the loader refuses is a defect of the generator: said, and nothing written.
  const Scene loaded = parse_scene(scene.text, path);
  if (!request->out) {
    out << scene.text;
    return kExitOk;
  }
  std::ofstream file(path, std::ios::binary);
  file << scene.text;
  file.close();
  if (!file) {
    err << "cobuild generate: error: cannot write " << path << '\n';
    return kExitFailure;
  }
  out << "wrote " << path << ": " << loaded.team.size() << " robots (" << scene.team[0]
      << " finders, " << scene.team[1] << " A/C pushers, " << scene.team[2] << " B pushers), "
      << loaded.world.objects.size() << " blocks in " << loaded.world.sites.size() << " site(s), "
      << loaded.world.obstacles.size() << " pillar(s), " << loaded.mission.tasks.size()
      << " tasks, arena " << fixed(scene.width, 1) << " m x " << fixed(scene.height, 1) << " m\n";
  return kExitOk;
}

}  // namespace cobuild::sim::cli
