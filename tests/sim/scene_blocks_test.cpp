// Blocks and sites as scene data: named block kinds with colours and blob channels, slots with an
// orientation and an entry direction, turned sites and several sites; each new error is one line
// naming file, line and field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cobuild/physics/slot_reach.hpp"
#include "scene_test_util.hpp"

namespace cobuild::sim {
namespace {

using namespace scene_test;

// The whole error text, exactly.
void expect_exact_error(const std::string& text, const std::string& message) {
  try {
    (void)parse_scene(text, "bad.toml");
    ADD_FAILURE() << "the scene loaded; expected: " << message;
  } catch (const SceneError& error) {
    EXPECT_EQ(std::string(error.what()), message);
  }
}

// kValidScene with the B kind replaced by `kinds` (TOML) and its object of kind `kind`.
std::string with_kinds(const std::string& kinds, const std::string& kind = "B") {
  std::string text =
      replaced(kValidScene, "[block_kind.B]\nmass = 15.0\nrobots_needed = 2\n", kinds);
  return replaced(text, "kind = \"B\"", "kind = \"" + kind + "\"");
}

const std::string kTwoKinds = R"([block_kind.plank]
half_extent = [0.25, 0.5]
mass = 15.0
robots_needed = 2

[block_kind.B]
mass = 15.0
robots_needed = 2
color = [10, 20, 30]
channel = 7
)";

TEST(SceneBlocks, NamedKindsKeepFileOrderAndTakeDefaultColoursAndChannels) {
  const Scene scene = parse_scene(with_kinds(kTwoKinds, "plank"), "good.toml");
  const auto& kinds = scene.world.block_kinds;
  ASSERT_EQ(kinds.size(), 2u);
  // File order, not the TOML table's (alphabetical) key order.
  EXPECT_EQ(kinds[0].name, "plank");
  EXPECT_EQ(kinds[1].name, "B");
  EXPECT_EQ(kinds[0].half_extent.x, 0.25);
  EXPECT_EQ(kinds[0].half_extent.y, 0.5);
  EXPECT_EQ(kinds[0].channel, 0);  // its index
  EXPECT_EQ(kinds[0].color, physics::default_block_color("plank", 0));
  EXPECT_EQ(kinds[1].channel, 7);
  EXPECT_EQ(kinds[1].color, (physics::Rgb{10, 20, 30}));
  EXPECT_EQ(scene.world.objects[0].kind, 0);
}

TEST(SceneBlocks, PaperKindsKeepTheirColoursAndOthersGetDistinctOnes) {
  EXPECT_EQ(physics::default_block_color("A", 5), (physics::Rgb{255, 255, 255}));
  EXPECT_EQ(physics::default_block_color("B", 0), (physics::Rgb{128, 128, 128}));
  EXPECT_EQ(physics::default_block_color("C", 1), (physics::Rgb{0, 0, 0}));
  EXPECT_NE(physics::default_block_color("x", 3), physics::default_block_color("y", 4));
  EXPECT_EQ(physics::default_block_color("x", 3), physics::default_block_color("y", 3));
}

TEST(SceneBlocks, UndeclaredPaperKindsTakeTheDefaults) {
  const std::string text = with_kinds("", "C");
  const Scene scene = parse_scene(replaced(text, "robots = 2", "robots = 1"), "good.toml");
  ASSERT_EQ(scene.world.block_kinds.size(), 1u);
  EXPECT_EQ(scene.world.block_kinds[0].name, "C");
  EXPECT_EQ(scene.world.block_kinds[0].color, (physics::Rgb{0, 0, 0}));
  EXPECT_EQ(scene.world.block_kinds[0].mass, physics::BlockKindSpec{}.mass);
}

TEST(SceneBlocks, UnknownKindNamesTheDeclaredOnes) {
  const std::string text = with_kinds(kTwoKinds, "brick");
  expect_exact_error(text, "bad.toml:" + std::to_string(line_containing(text, "kind = \"brick\"")) +
                               ": object[0].kind: unknown block kind 'brick'; the scene's "
                               "[block_kind.NAME] tables declare 'plank', 'B' (A, B and C may "
                               "be used undeclared)");
}

TEST(SceneBlocks, KindNameMustBeANameOfLettersDigitsUnderscoreOrDash) {
  const std::string text = with_kinds("[block_kind.\"big plank\"]\nmass = 15.0\n", "B");
  expect_exact_error(text, "bad.toml:" + std::to_string(line_containing(text, "big plank")) +
                               ": block_kind.big plank: expected a block kind name of 1-64 "
                               "letters, digits, '_' or '-', got 'big plank'");
}

TEST(SceneBlocks, ColourIsThreeIntegersFrom0To255) {
  std::string text = with_kinds(replaced(kTwoKinds, "[10, 20, 30]", "[10, 20, 300]"));
  expect_exact_error(text, "bad.toml:" + std::to_string(line_containing(text, "[10, 20, 300]")) +
                               ": block_kind.B.color[2]: expected an integer in 0..255, got 300");
  text = with_kinds(replaced(kTwoKinds, "[10, 20, 30]", "[10, 20]"));
  expect_exact_error(text, "bad.toml:" + std::to_string(line_containing(text, "[10, 20]")) +
                               ": block_kind.B.color: expected an array [r, g, b] of 3 integers "
                               "0-255, got 2 elements");
}

TEST(SceneBlocks, TwoKindsOnOneChannelAreAnError) {
  const std::string text = with_kinds(replaced(kTwoKinds, "channel = 7", "channel = 0"));
  expect_exact_error(text, "bad.toml:" + std::to_string(line_containing(text, "channel = 0")) +
                               ": block_kind.B.channel: blob channel 0 of block kind 'B' is block "
                               "kind 'plank''s too; expected one channel per kind (a kind's "
                               "default channel is its index in file order)");
}

TEST(SceneBlocks, ChannelIsBelowTheRobotsChannel) {
  const std::string text = with_kinds(replaced(kTwoKinds, "channel = 7", "channel = 256"));
  expect_exact_error(text, "bad.toml:" + std::to_string(line_containing(text, "channel = 256")) +
                               ": block_kind.B.channel: expected an integer in 0..255, got 256");
}

TEST(SceneBlocks, TooManyKindsAreAnError) {
  std::string kinds;
  for (int k = 0; k <= physics::kMaxBlockKinds; ++k)
    kinds += "[block_kind.k" + std::to_string(k) + "]\n";
  const std::string text = with_kinds(kinds + "[block_kind.B]\nmass = 15.0\nrobots_needed = 2\n");
  expect_exact_error(text,
                     "bad.toml:" + std::to_string(line_containing(text, "[block_kind.k256]")) +
                         ": block_kind.k256: too many block kinds: 258, cobuild's limit is "
                         "256");
}

TEST(SceneBlocks, SlotAngleAndEntryDirectionAreRead) {
  const std::string text = replaced(kValidScene, "position = [0.8, 3.0]\n",
                                    "position = [0.8, 3.0]\nangle = 1.5\nentry = [-3.0, 4.0]\n");
  const Scene scene = parse_scene(text, "good.toml");
  const auto& slot = scene.world.sites.at(0).slots.at(0);
  EXPECT_EQ(slot.angle, 1.5);
  EXPECT_DOUBLE_EQ(slot.entry.x, -0.6);  // a unit direction
  EXPECT_DOUBLE_EQ(slot.entry.y, 0.8);
  const Scene plain = parse_scene(kValidScene, "good.toml");
  EXPECT_EQ(plain.world.sites.at(0).slots.at(0).angle, 0.0);
  EXPECT_EQ(plain.world.sites.at(0).slots.at(0).entry.x, 0.0);  // the backend chooses
  EXPECT_EQ(plain.world.sites.at(0).slots.at(0).entry.y, 0.0);
}

TEST(SceneBlocks, SlotEntryMustBeADirection) {
  const std::string text =
      replaced(kValidScene, "position = [0.8, 3.0]\n", "position = [0.8, 3.0]\nentry = [0, 0]\n");
  expect_exact_error(text, "bad.toml:" + std::to_string(line_containing(text, "entry = [0, 0]")) +
                               ": site.slot[0].entry: expected a non-zero direction [dx, dy], got "
                               "[0, 0]");
}

TEST(SceneBlocks, TurnedSiteHoldsItsSlotsInItsOwnFrame) {
  // The area 1.2 x 1.6 m turned a quarter turn spans x in [0.1, 1.7], y in [2.4, 3.6].
  const std::string turned = replaced(kValidScene, "half_extent = [0.6, 0.8] }",
                                      "half_extent = [0.6, 0.8], angle = 1.5707963267948966 }");
  const Scene scene = parse_scene(replaced(turned, "[0.8, 3.0]", "[1.2, 3.0]"), "good.toml");
  EXPECT_DOUBLE_EQ(scene.world.sites.at(0).angle, std::numbers::pi / 2);
  EXPECT_TRUE(physics::site_contains(scene.world.sites[0], {1.6, 3.0}));
  EXPECT_FALSE(physics::site_contains(scene.world.sites[0], {0.9, 3.7}));
  // Inside the area as drawn unturned, outside it turned.
  const std::string text = replaced(turned, "[0.8, 3.0]", "[0.9, 3.7]");
  expect_exact_error(text, "bad.toml:" + std::to_string(line_containing(text, "[0.9, 3.7]")) +
                               ": site.slot[0].position: slot [0.9, 3.7] must lie inside the "
                               "site area (centre [0.9, 3], half extent [0.6, 0.8] turned by "
                               "1.5707963267948966 rad)");
}

// kValidScene's site as [[site]], plus a second site with one slot, and a second B for it.
std::string two_sites() {
  std::string text = replaced(kValidScene, "[site]\n", "[[site]]\n");
  text = replaced(text, "[[robot_kind]]", R"([[site]]
area = { center = [4.5, 5.0], half_extent = [0.6, 0.6] }
tolerance = 0.2

[[site.slot]]
position = [4.5, 5.0]

[[robot_kind]])");
  return replaced(text, "[[robot]]", R"([[object]]
id = 1
kind = "B"
region = { center = [6.0, 5.0], half_extent = [0.3, 0.3] }
site = 1
slot = 0

[[robot]])");
}

TEST(SceneBlocks, SeveralSitesEachWithTheirSlots) {
  const Scene scene = parse_scene(two_sites(), "good.toml");
  ASSERT_EQ(scene.world.sites.size(), 2u);
  EXPECT_EQ(scene.world.sites[1].tolerance, 0.2);
  EXPECT_EQ(scene.world.objects[0].site, 0);
  EXPECT_EQ(scene.world.objects[1].site, 1);
  EXPECT_EQ(scene.world.objects[1].slot, 0);  // slot 0 of site 1: not object 0's
  EXPECT_EQ(physics::slot_of(scene.world, scene.world.objects[1]).position.x, 4.5);
}

TEST(SceneBlocks, ConstructionOrderIsPerSite) {
  // Site 1's slot (order 0) filled after site 0's order-1 slot: no order between sites.
  std::string text =
      replaced(two_sites(), "position = [0.8, 3.0]\n", "position = [0.8, 3.0]\norder = 1\n");
  text = replaced(text, "[radio]", R"([[task]]
id = 2
kind = "find"
object = 1
capabilities = ["blob_finder", "sonar"]

[[task]]
id = 3
kind = "push"
object = 1
hard = [2, 1]
capabilities = ["blob_finder", "sonar", "prod_b"]
robots = 2

[radio])");
  const Scene scene = parse_scene(text, "good.toml");
  EXPECT_EQ(scene.mission.tasks.size(), 4u);
}

TEST(SceneBlocks, ObjectSiteMustExist) {
  const std::string text = replaced(two_sites(), "site = 1", "site = 2");
  expect_exact_error(text, "bad.toml:" + std::to_string(line_containing(text, "site = 2")) +
                               ": object[1].site: site 2 is out of range: the scene's sites are "
                               "0..1");
}

TEST(SceneBlocks, ObjectSlotIndexesItsSitesSlots) {
  const std::string text = replaced(two_sites(), "site = 1\nslot = 0", "site = 1\nslot = 1");
  expect_exact_error(text, "bad.toml:" + std::to_string(line_containing(text, "slot = 1")) +
                               ": object[1].slot: slot 1 is out of range: site 1's slots are 0..0");
}

TEST(SceneBlocks, SlotsOfASecondSiteLiveInItsArea) {
  const std::string text = replaced(two_sites(), "position = [4.5, 5.0]", "position = [0.8, 3.0]");
  expect_exact_error(text, "bad.toml:" + std::to_string(line_containing(text, "[0.8, 3.0]", 1)) +
                               ": site[1].slot[0].position: slot [0.8, 3] must lie inside the "
                               "site area (x in [3.9, 5.1], y in [4.4, 5.6])");
}

std::string slot_error(const std::string& text, const std::string& message) {
  return "bad.toml:" + std::to_string(line_containing(text, "slot = 0")) +
         ": object[0].slot: " + message;
}

TEST(SceneReach, ASlotWhoseBlockOverlapsAWallIsRejected) {
  const std::string text = replaced(kValidScene, "position = [0.8, 3.0]", "position = [0.5, 3.0]");
  expect_exact_error(text, slot_error(text,
                                      "object 0's block (kind 'B', 0.6 m x 0.6 m) at slot 0 "
                                      "of site 0 ([0.5, 3]) overlaps obstacle[0] (x in [0, "
                                      "0.3], y in [2, 4]): it can never rest in its slot "
                                      "within tolerance"));
}

TEST(SceneReach, ASlotWhoseBlockSticksOutOfTheSiteIsRejected) {
  const std::string text = replaced(kValidScene, "position = [0.8, 3.0]", "position = [1.4, 3.0]");
  expect_exact_error(text, slot_error(text,
                                      "object 0's block (kind 'B', 0.6 m x 0.6 m) at slot 0 "
                                      "of site 0 ([1.4, 3]) sticks out of its site's area: "
                                      "it can never rest in its slot within tolerance"));
}

TEST(SceneReach, ASlotWhoseBlockSticksOutOfTheArenaIsRejected) {
  std::string text = replaced(kValidScene, "center = [0.9, 3.0], half_extent = [0.6, 0.8]",
                              "center = [7.4, 3.0], half_extent = [0.6, 0.8]");
  text = replaced(text, "position = [0.8, 3.0]", "position = [7.9, 3.0]");
  expect_exact_error(text, slot_error(text,
                                      "object 0's block (kind 'B', 0.6 m x 0.6 m) at slot 0 "
                                      "of site 0 ([7.9, 3]) sticks out of the arena [0, 8] "
                                      "x [0, 6]: it can never rest in its slot within "
                                      "tolerance"));
}

// The site's alcove closed by a front wall with a door of `door` m in front of the slot.
std::string alcove_with_door(double door) {
  const double lo = 3.0 - door / 2;
  const double hi = 3.0 + door / 2;
  const auto wall = [](double y0, double y1) {
    return "[[obstacle]]\ncenter = [1.65, " + std::to_string((y0 + y1) / 2) +
           "]\nhalf_extent = [0.15, " + std::to_string((y1 - y0) / 2) + "]\n\n";
  };
  return replaced(kValidScene, "[site]\n",
                  "[[obstacle]]\ncenter = [0.9, 2.05]\nhalf_extent = [0.6, 0.15]\n\n"
                  "[[obstacle]]\ncenter = [0.9, 3.95]\nhalf_extent = [0.6, 0.15]\n\n" +
                      wall(1.9, lo) + wall(hi, 4.1) + "[site]\n");
}

TEST(SceneReach, ASlotBehindADoorNarrowerThanItsBlockIsRejected) {
  EXPECT_NO_THROW(parse_scene(alcove_with_door(0.8), "good.toml"));
  const std::string text = alcove_with_door(0.4);
  expect_exact_error(text, slot_error(text,
                                      "object 0's block (kind 'B', 0.6 m x 0.6 m) cannot be "
                                      "pushed from its region (centre [6, 3]) to slot 0 of "
                                      "site 0 ([0.8, 3]): the walls leave no way wide "
                                      "enough for it on the known map"));
}

TEST(SceneReach, APushWhoseRobotsDoNotFitBehindAnyFaceIsRejected) {
  // Two robots of radius 0.25 m need (2 - 1) x 0.5 m of face: 0.5 m fits, 0.4 m does not.
  EXPECT_NO_THROW(parse_scene(
      replaced(kValidScene, "mass = 15.0\n", "mass = 15.0\nhalf_extent = [0.25, 0.25]\n"),
      "good.toml"));
  const std::string text =
      replaced(kValidScene, "mass = 15.0\n", "mass = 15.0\nhalf_extent = [0.2, 0.2]\n");
  expect_exact_error(text, "bad.toml:" + std::to_string(line_containing(text, "robots = 2")) +
                               ": task[1].robots: 2 robots of radius 0.25 m side by side, 2 "
                               "radius apart with their centres on one face, need a face of at "
                               "least 0.5 m; object 0's block (kind 'B', 0.4 m x 0.4 m) has no "
                               "face that long");
}

TEST(SceneReach, ALongFaceHoldsMoreRobotsThanAShortOne) {
  EXPECT_TRUE(physics::pushers_fit_a_face({0.4, 0.8}, 3, 0.25));   // the construction C
  EXPECT_FALSE(physics::pushers_fit_a_face({0.4, 0.4}, 3, 0.25));  // a B needing 3
  EXPECT_TRUE(physics::pushers_fit_a_face({0.1, 0.1}, 1, 0.25));   // one robot always fits
}

}  // namespace
}  // namespace cobuild::sim
