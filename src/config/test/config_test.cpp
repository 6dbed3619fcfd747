#include "gk/config/config.hpp"

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace gk {
namespace {

// Error tests check parts of the message rather than all of it, so that wording
// can improve without rewriting them; the parts that matter are where (file,
// line, column) and what (the key path).
::testing::AssertionResult failsWith(const std::string& yaml, const std::vector<std::string>& overrides,
                                     const std::vector<std::string>& parts) {
  std::string message;
  try {
    loadConfigFromString(yaml, "my.yaml", overrides);
    return ::testing::AssertionFailure() << "no ConfigError for:\n" << yaml;
  } catch (const ConfigError& e) {
    message = e.what();
  }
  for (const auto& part : parts) {
    if (message.find(part) == std::string::npos) {
      return ::testing::AssertionFailure() << "message\n  " << message << "\nlacks\n  " << part;
    }
  }
  return ::testing::AssertionSuccess() << message;
}

::testing::AssertionResult failsWith(const std::string& yaml, const std::vector<std::string>& parts) {
  return failsWith(yaml, {}, parts);
}

std::string messageOf(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    loadConfigFromString(yaml, "my.yaml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

// Config has no operator==; its YAML covers every key, so equal text is equal configs.
std::string yamlOf(const Config& c) { return writeConfigYaml(c); }

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string tempPath(const std::string& name) { return ::testing::TempDir() + "gk_config_test_" + name; }

const std::string kDefaultYaml = std::string(GK_SOURCE_DIR) + "/config/default.yaml";

// --- Defaults and partial files ----------------------------------------------

// The struct defaults are themselves a consistent configuration.
TEST(Config, DefaultsPassValidation) { EXPECT_NO_THROW(validate(Config{})); }

// A file with no content at all means "change nothing".
TEST(Config, EmptyOrNullDocumentGivesDefaults) {
  for (const std::string yaml : {"", "# only a comment\n", "~\n", "null\n", "---\n"}) {
    SCOPED_TRACE(yaml);
    EXPECT_EQ(yamlOf(loadConfigFromString(yaml, "my.yaml")), yamlOf(Config{}));
  }
}

// No file at all (empty path) is the defaults, and overrides still apply.
TEST(Config, EmptyPathMeansDefaultsPlusOverrides) {
  EXPECT_EQ(yamlOf(loadConfig("")), yamlOf(Config{}));
  EXPECT_EQ(loadConfig("", {"sim.seed=7"}).sim.seed, 7);
}

// Users write small override files: one nested key changes, everything else stays default.
TEST(Config, KeysMissingFromFileKeepDefaults) {
  const Config c = loadConfigFromString("planner:\n  tracker:\n    odds_max: 4\n", "my.yaml");
  Config expected;
  expected.planner.tracker.odds_max = 4.0;
  EXPECT_EQ(yamlOf(c), yamlOf(expected));
}

// A section whose keys are all commented out is an empty section, not an error.
TEST(Config, SectionWithNothingUnderItKeepsDefaults) {
  const Config c = loadConfigFromString("planner:\n  # outer_radius: 0.2\narm:\n", "my.yaml");
  EXPECT_EQ(yamlOf(c), yamlOf(Config{}));
}

// Every kind of schema value reads from a file.
TEST(Config, LoadsEveryKindOfValue) {
  const Config c = loadConfigFromString(
      "camera:\n"
      "  name: side\n"
      "  position: [-0.5, 0.25, 1]\n"
      "planner:\n"
      "  outer_radius: 0.2\n"
      "arm:\n"
      "  elbow:\n"
      "    id: 7\n"
      "    model: ax12a\n"
      "    zero_offset_deg: 150\n"
      "    max_deg: 149.7\n"
      "sim:\n"
      "  colors: [blue, green]\n",
      "my.yaml");
  EXPECT_EQ(c.camera.name, "side");
  EXPECT_EQ(c.camera.position, (std::array<double, 3>{-0.5, 0.25, 1.0}));
  EXPECT_EQ(c.planner.outer_radius, 0.2);
  EXPECT_EQ(c.arm.elbow.id, 7);
  EXPECT_EQ(c.arm.elbow.model, ServoModelId::AX12A);
  EXPECT_EQ(c.sim.colors, (std::vector<std::string>{"blue", "green"}));
}

// YAML's spellings of decimal numbers are all accepted, with their exact values.
TEST(Config, AcceptsYamlNumberSpellings) {
  EXPECT_EQ(loadConfig("", {"planner.outer_radius=+0.2"}).planner.outer_radius, 0.2);
  EXPECT_EQ(loadConfig("", {"planner.outer_radius=2e-1"}).planner.outer_radius, 0.2);
  EXPECT_EQ(loadConfig("", {"planner.outer_radius=.2"}).planner.outer_radius, 0.2);
  EXPECT_EQ(loadConfig("", {"planner.outer_radius=1"}).planner.outer_radius, 1.0);
  EXPECT_EQ(loadConfig("", {"sim.seed=+12"}).sim.seed, 12);
}

// loadConfig reads the named file and reports errors against that name.
TEST(Config, LoadsFileFromDisk) {
  const std::string path = tempPath("disk.yaml");
  std::ofstream(path) << "sim:\n  seed: 42\n  physics_dt: 7\n";
  try {
    loadConfig(path);
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":3:15: sim.physics_dt: 7 is out of range [0.00001, 0.01]");
  }
  std::ofstream(path) << "sim:\n  seed: 42\n";
  EXPECT_EQ(loadConfig(path).sim.seed, 42);
  std::filesystem::remove(path);
}

// An empty file is refused by name: a write cut short, not a wish for the defaults.
TEST(Config, EmptyFileIsRefused) {
  const std::string path = tempPath("empty.yaml");
  std::ofstream(path) << "\n  \n";
  EXPECT_TRUE([&]() -> ::testing::AssertionResult {
    try {
      loadConfig(path);
    } catch (const ConfigError& e) {
      if (std::string(e.what()).find(path + ": the configuration file is empty") != std::string::npos)
        return ::testing::AssertionSuccess();
      return ::testing::AssertionFailure() << e.what();
    }
    return ::testing::AssertionFailure() << "no ConfigError";
  }());
  std::filesystem::remove(path);
}

// A file larger than any configuration (a recording given by mistake, /dev/zero) is refused
// after a bounded read, not read until memory runs out.
TEST(Config, HugeFileIsRefusedAfterABoundedRead) {
  const std::string path = tempPath("huge.yaml");
  {
    std::ofstream out(path);
    const std::string line = "# " + std::string(1000, 'x') + "\n";
    for (int i = 0; i < 5000; ++i) out << line;  // ~5 MB of comments
  }
  try {
    loadConfig(path);
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": is larger than 4 MiB"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  if (std::filesystem::exists("/dev/zero")) {
    EXPECT_THROW(loadConfig("/dev/zero"), ConfigError);
  }
}

// --- Errors in a file --------------------------------------------------------

// The example of the header's documentation, to the letter.
TEST(Config, OutOfRangeDoubleNamesFileLineColumnAndKey) {
  EXPECT_EQ(messageOf("planner:\n  outer_radius: 5\n"),
            "my.yaml:2:17: planner.outer_radius: 5 is out of range [0.01, 2]");
}

// Integers have ranges too, reported the same way.
TEST(Config, OutOfRangeIntIsRejected) {
  EXPECT_TRUE(failsWith("sim:\n  shots:\n    balls_per_shot_max: 4\n",
                        {"my.yaml:3:25", "sim.shots.balls_per_shot_max", "4 is out of range [1, 3]"}));
  EXPECT_TRUE(failsWith("sim:\n  seed: 99999999999999999999\n", {"my.yaml:2:9", "sim.seed", "out of range"}));
}

// A misspelt key is reported where it is written, with the key it probably meant.
TEST(Config, UnknownKeySuggestsCloseKey) {
  EXPECT_TRUE(failsWith("planner:\n  outer_radiuss: 0.2\n",
                        {"my.yaml:2:3", "planner.outer_radiuss", "unknown key", "did you mean planner.outer_radius?"}));
}

// Unknown sections are caught at the top level too.
TEST(Config, UnknownTopLevelKeySuggestsSection) {
  EXPECT_TRUE(failsWith("planer:\n  outer_radius: 0.2\n", {"my.yaml:1:1", "planer", "did you mean planner?"}));
}

// A key put in the wrong section points to where it belongs.
TEST(Config, UnknownKeySuggestsSameKeyInOtherSection) {
  EXPECT_TRUE(failsWith("planner:\n  odds_max: 3\n",
                        {"my.yaml:2:3", "planner.odds_max", "did you mean planner.tracker.odds_max?"}));
}

// With nothing close, the message lists what the section does accept.
TEST(Config, UnknownKeyWithoutCloseMatchListsKnownKeys) {
  const std::string yaml = "sim:\n  ball:\n    zzz: 1\n";
  EXPECT_TRUE(failsWith(yaml, {"my.yaml:3:5", "sim.ball.zzz", "unknown key", "radius, mass"}));
  EXPECT_EQ(messageOf(yaml).find("did you mean"), std::string::npos);
}

// A map or a sequence where a number belongs is a type error, not a silent default.
TEST(Config, MapOrSequenceWhereNumberExpectedIsRejected) {
  EXPECT_TRUE(failsWith("planner:\n  outer_radius: {a: 1}\n",
                        {"my.yaml:2:17", "planner.outer_radius", "expected a number, got a map"}));
  EXPECT_TRUE(failsWith("planner:\n  outer_radius: [1]\n",
                        {"my.yaml:2:17", "planner.outer_radius", "expected a number, got a sequence"}));
}

// Text is not a number.
TEST(Config, TextForDoubleIsRejected) {
  EXPECT_TRUE(failsWith("sim:\n  physics_dt: abc\n", {"my.yaml:2:15", "sim.physics_dt", "expected a number, got abc"}));
  EXPECT_TRUE(failsWith("sim:\n  physics_dt: 0x10\n", {"my.yaml:2:15", "sim.physics_dt", "expected a number"}));
}

// A quoted "5" is a string in YAML; taking it for a number would hide a mistake.
TEST(Config, QuotedNumberIsRejected) {
  EXPECT_TRUE(failsWith("sim:\n  physics_dt: \"0.001\"\n",
                        {"my.yaml:2:15", "sim.physics_dt", "expected a number, got the quoted string \"0.001\""}));
}

// An empty value is an error reported at its key (yaml-cpp marks it at the next line).
TEST(Config, EmptyValueIsRejectedAtItsKey) {
  EXPECT_TRUE(failsWith("sim:\n  physics_dt:\n  seed: 3\n",
                        {"my.yaml:2:3", "sim.physics_dt", "expected a number, got an empty value"}));
}

// Integer keys do not round fractions.
TEST(Config, FractionForIntIsRejected) {
  EXPECT_TRUE(failsWith("sim:\n  seed: 1.5\n", {"my.yaml:2:9", "sim.seed", "expected an integer, got 1.5"}));
  EXPECT_TRUE(failsWith("sim:\n  seed: 1e3\n", {"my.yaml:2:9", "sim.seed", "expected an integer"}));
}

// NaN and infinities pass naive range checks, so they are rejected by name.
TEST(Config, NonFiniteNumbersAreRejected) {
  for (const std::string value : {".nan", ".NaN", ".inf", "-.inf", "+.inf", "1e999"}) {
    SCOPED_TRACE(value);
    EXPECT_TRUE(failsWith("sim:\n  physics_dt: " + value + "\n", {"my.yaml:2:15", "sim.physics_dt", "finite"}));
  }
}

// An unknown choice lists the valid names and suggests the close one (names are case-sensitive).
TEST(Config, UnknownChoiceListsValidNames) {
  EXPECT_TRUE(failsWith("arm:\n  wrist:\n    model: ax18\n",
                        {"my.yaml:3:12", "arm.wrist.model", "unknown value \"ax18\"", "ax12a, mx28"}));
  EXPECT_TRUE(failsWith("arm:\n  wrist:\n    model: AX12A\n", {"my.yaml:3:12", "did you mean ax12a?"}));
  EXPECT_TRUE(failsWith("arm:\n  wrist:\n    model: [mx28]\n", {"my.yaml:3:12", "arm.wrist.model", "a sequence"}));
}

// Fixed-size arrays take exactly their number of elements.
TEST(Config, SequenceOfWrongLengthIsRejected) {
  EXPECT_TRUE(failsWith("camera:\n  position: [1, 2]\n",
                        {"my.yaml:2:13", "camera.position", "expected a sequence of 3 numbers, got a sequence of 2"}));
  EXPECT_TRUE(failsWith("camera:\n  position: [1, 2, 3, 4]\n", {"my.yaml:2:13", "camera.position", "of 4"}));
  EXPECT_TRUE(failsWith("camera:\n  position: 5\n", {"my.yaml:2:13", "camera.position", "got 5"}));
}

// A bad element is reported at the element, with its index in the path.
TEST(Config, BadSequenceElementNamesItsIndex) {
  EXPECT_TRUE(
      failsWith("camera:\n  position: [0, x, 0]\n", {"my.yaml:2:17", "camera.position[1]", "expected a number"}));
  EXPECT_TRUE(
      failsWith("camera:\n  position: [0, 11, 0]\n", {"my.yaml:2:17", "camera.position[1]", "out of range [-10, 10]"}));
}

// String lists must be sequences of names.
TEST(Config, StringListRejectsOtherShapes) {
  EXPECT_TRUE(failsWith("sim:\n  colors: orange\n", {"my.yaml:2:11", "sim.colors", "expected a sequence"}));
  EXPECT_TRUE(failsWith("sim:\n  colors: [[orange]]\n", {"my.yaml:2:12", "sim.colors[0]", "expected a name"}));
}

// A section given a value is reported with the keys it should contain.
TEST(Config, SectionSetToScalarInFileIsRejected) {
  EXPECT_TRUE(
      failsWith("planner:\n  tracker: 5\n", {"my.yaml:2:12", "planner.tracker", "is a section", "coordinate_history"}));
}

// yaml-cpp keeps both copies of a repeated key; silently using one would surprise.
TEST(Config, DuplicateKeyIsRejected) {
  EXPECT_TRUE(failsWith("planner:\n  outer_radius: 0.2\n  outer_radius: 0.3\n",
                        {"my.yaml:3:3", "planner.outer_radius", "duplicate key", "my.yaml:2:3"}));
}

// A section of 100 000 keys with the first repeated at the end is refused naming both
// places, and each key is looked up by hash: the search of the keys before it took 9.6 s
// here (32 s on the issue's machine; minutes under the sanitizers), the index 0.7 s.
TEST(Config, DuplicateAmongManyKeysIsRejected) {
  std::string yaml = "planner:\n";
  for (int i = 0; i < 100000; ++i) yaml += "  k" + std::to_string(i) + ": 1\n";
  yaml += "  k0: 2\n";
  EXPECT_TRUE(failsWith(yaml, {"my.yaml:100002:3", "planner.k0", "duplicate key", "my.yaml:2:3"}));
}

// Keys are names; a sequence used as a key is rejected.
TEST(Config, NonScalarKeyIsRejected) {
  EXPECT_TRUE(failsWith("planner:\n  ? [a, b]\n  : 1\n", {"my.yaml:2:5", "planner", "keys must be names"}));
}

// The document itself must be a map of sections.
TEST(Config, NonMapDocumentIsRejected) {
  EXPECT_TRUE(failsWith("5\n", {"my.yaml:1:1", "expected a map of sections", "planner"}));
  EXPECT_TRUE(failsWith("- planner\n", {"my.yaml:1:1", "got a sequence"}));
}

// A YAML syntax error names the file and the line yaml-cpp stopped at.
TEST(Config, SyntaxErrorNamesFileAndLine) {
  EXPECT_TRUE(failsWith("planner:\n  outer_radius: 0.2\n inner_radius: 0.1\n", {"my.yaml:3:", "invalid YAML"}));
  EXPECT_TRUE(failsWith("planner: {outer_radius: 0.2\n", {"my.yaml:2:", "invalid YAML"}));
}

// Only the first document of a multi-document stream would be read, so a second is an error.
TEST(Config, SecondDocumentIsRejected) {
  EXPECT_TRUE(failsWith("sim:\n  seed: 1\n---\nsim:\n  seed: 2\n", {"my.yaml:4:1", "one YAML document"}));
}

// A missing file is named, not mistaken for an empty one.
TEST(Config, MissingFileIsNamed) {
  const std::string path = tempPath("does_not_exist.yaml");
  try {
    loadConfig(path);
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot read the configuration file: it does not exist");
  }
}

// A path that cannot be read as a file (here a directory) is named.
TEST(Config, UnreadableFileIsNamed) {
  const std::string path = ::testing::TempDir();
  try {
    loadConfig(path);
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": cannot read the configuration file"), std::string::npos) << e.what();
  }
}

// --- Lists of sections -------------------------------------------------------

const std::string kTwoCameras =
    "extra_cameras:\n"
    "  - name: side\n"
    "    position: [0.5, 1.0, 0.4]\n"
    "    yaw_deg: -90\n"
    "  - name: top\n"
    "    pitch_deg: 90\n"
    "    color:\n"
    "      fx: 600\n";

// A sequence of maps loads one element per map, in order.
TEST(ConfigList, LoadsSequenceOfMaps) {
  const Config c = loadConfigFromString(kTwoCameras, "my.yaml");
  ASSERT_EQ(c.extra_cameras.size(), 2U);
  EXPECT_EQ(c.extra_cameras[0].name, "side");
  EXPECT_EQ(c.extra_cameras[0].position, (std::array<double, 3>{0.5, 1.0, 0.4}));
  EXPECT_EQ(c.extra_cameras[0].yaw_deg, -90.0);
  EXPECT_EQ(c.extra_cameras[1].name, "top");
  EXPECT_EQ(c.extra_cameras[1].pitch_deg, 90.0);
  EXPECT_EQ(c.extra_cameras[1].color.fx, 600.0);
  EXPECT_EQ(c.camera.name, "front");  // the list leaves `camera` alone
}

// Every element starts from the struct's defaults, so it needs only the keys it changes.
TEST(ConfigList, ElementsStartFromDefaults) {
  const Config c = loadConfigFromString(kTwoCameras, "my.yaml");
  const CameraConfig defaults;
  for (const CameraConfig& camera : c.extra_cameras) {
    SCOPED_TRACE(camera.name);
    EXPECT_EQ(camera.rate, defaults.rate);
    EXPECT_EQ(camera.roll_deg, defaults.roll_deg);
    EXPECT_EQ(camera.max_range, defaults.max_range);
    EXPECT_EQ(camera.depth.fx, defaults.depth.fx);
    EXPECT_EQ(camera.depth_to_color, defaults.depth_to_color);
  }
  EXPECT_EQ(c.extra_cameras[0].pitch_deg, defaults.pitch_deg);
  EXPECT_EQ(c.extra_cameras[1].position, defaults.position);
  EXPECT_EQ(c.extra_cameras[1].color.fy, defaults.color.fy);
  // Flow style reads the same; an element written as {} is all defaults.
  const Config flow = loadConfigFromString("extra_cameras: [{name: side, pitch_deg: 5}, {name: top}]\n", "my.yaml");
  ASSERT_EQ(flow.extra_cameras.size(), 2U);
  EXPECT_EQ(flow.extra_cameras[0].pitch_deg, 5.0);
  EXPECT_EQ(flow.extra_cameras[1].pitch_deg, defaults.pitch_deg);
}

// A file's list replaces the default list rather than being merged with it.
TEST(ConfigList, EmptySequenceIsAnEmptyList) {
  EXPECT_TRUE(loadConfigFromString("extra_cameras: []\n", "my.yaml").extra_cameras.empty());
  EXPECT_TRUE(loadConfig("", {"extra_cameras=[{name: side}]", "extra_cameras=[]"}).extra_cameras.empty());
  EXPECT_EQ(yamlOf(loadConfigFromString("extra_cameras: []\n", "my.yaml")), yamlOf(Config{}));
}

// The example of the task, to the letter: file, line and column of the value, index in the path.
TEST(ConfigList, OutOfRangeValueNamesElementIndexAndLine) {
  EXPECT_EQ(messageOf("extra_cameras:\n  - name: side\n  - name: top\n    pitch_deg: 95\n"),
            "my.yaml:4:16: extra_cameras[1].pitch_deg: 95 is out of range [-90, 90]");
}

// Unknown keys, wrong types and bad nested values inside elements are reported with the index.
TEST(ConfigList, ElementErrorsNameTheIndex) {
  EXPECT_TRUE(failsWith("extra_cameras:\n  - name: side\n  - name: top\n    pich_deg: 5\n",
                        {"my.yaml:4:5", "extra_cameras[1].pich_deg", "unknown key",
                         "did you mean extra_cameras[1].pitch_deg?"}));
  EXPECT_TRUE(failsWith("extra_cameras:\n  - name: side\n    rate: fast\n",
                        {"my.yaml:3:11", "extra_cameras[0].rate", "expected a number, got fast"}));
  EXPECT_TRUE(failsWith("extra_cameras:\n  - name: side\n    color:\n      width: 8\n",
                        {"my.yaml:4:14", "extra_cameras[0].color.width", "out of range [16, 8192]"}));
  EXPECT_TRUE(failsWith("extra_cameras:\n  - name: side\n    position: [0, 11, 0]\n",
                        {"my.yaml:3:19", "extra_cameras[0].position[1]", "out of range"}));
  EXPECT_TRUE(failsWith("extra_cameras:\n  - name: side\n    name: top\n",
                        {"my.yaml:3:5", "extra_cameras[0].name", "duplicate key"}));
  EXPECT_TRUE(failsWith("extra_cameras:\n  - name: side\n  - 5\n",
                        {"my.yaml:3:5", "extra_cameras[1]", "expected a map of its keys", "pitch_deg", "got 5"}));
}

// More elements than the schema allows is an error naming the count and the limit.
TEST(ConfigList, TooManyElementsAreRejected) {
  EXPECT_TRUE(failsWith("extra_cameras:\n  - name: a\n  - name: b\n  - name: c\n",
                        {"my.yaml:4:5", "extra_cameras: ", "has 3 elements", "at most 2"}));
  EXPECT_TRUE(failsWith("", {"extra_cameras=[{name: a}, {name: b}, {name: c}]"},
                        {"--set extra_cameras=", "extra_cameras: ", "has 3 elements", "at most 2"}));
  EXPECT_EQ(loadConfigFromString("extra_cameras: [{name: a}, {name: b}]\n", "my.yaml").extra_cameras.size(), 2U);
}

// A list takes a sequence: a scalar, a map or nothing at all is a mistake.
TEST(ConfigList, NonSequenceIsRejected) {
  EXPECT_TRUE(failsWith("extra_cameras: 5\n", {"my.yaml:1:16", "extra_cameras", "expected a sequence", "got 5"}));
  EXPECT_TRUE(failsWith("extra_cameras: {name: side}\n",
                        {"my.yaml:1:16", "extra_cameras", "expected a sequence", "got a map"}));
  EXPECT_TRUE(failsWith("extra_cameras:\nsim:\n  seed: 2\n",
                        {"my.yaml:1:1", "extra_cameras", "got an empty value", "write []"}));
  EXPECT_TRUE(failsWith("", {"extra_cameras=side"}, {"--set extra_cameras=side", "extra_cameras", "got side"}));
}

// --set with a flow sequence replaces the whole list, whatever the file had.
TEST(ConfigList, OverrideReplacesWholeList) {
  const Config c = loadConfigFromString(kTwoCameras, "my.yaml",
                                        {"extra_cameras=[{name: side, position: [0.5, 1.0, 0.4]}]"});
  ASSERT_EQ(c.extra_cameras.size(), 1U);
  EXPECT_EQ(c.extra_cameras[0].name, "side");
  EXPECT_EQ(c.extra_cameras[0].position, (std::array<double, 3>{0.5, 1.0, 0.4}));
  EXPECT_EQ(c.extra_cameras[0].yaw_deg, CameraConfig{}.yaw_deg);  // not the file's -90: a new element
}

// --set with an index in the path edits one existing element; the rest stays.
TEST(ConfigList, OverrideEditsElementByIndex) {
  const Config c = loadConfigFromString(kTwoCameras, "my.yaml",
                                        {"extra_cameras.1.pitch_deg=30", "extra_cameras.0.color.fx=610",
                                         "extra_cameras.0={roll_deg: 2}"});
  ASSERT_EQ(c.extra_cameras.size(), 2U);
  EXPECT_EQ(c.extra_cameras[1].pitch_deg, 30.0);
  EXPECT_EQ(c.extra_cameras[1].name, "top");
  EXPECT_EQ(c.extra_cameras[1].color.fx, 600.0);
  EXPECT_EQ(c.extra_cameras[0].color.fx, 610.0);
  EXPECT_EQ(c.extra_cameras[0].roll_deg, 2.0);
  EXPECT_EQ(c.extra_cameras[0].yaw_deg, -90.0);
  // An element added by one --set can be edited by the next.
  EXPECT_EQ(loadConfig("", {"extra_cameras=[{name: side}]", "extra_cameras.0.pitch_deg=30"}).extra_cameras[0].pitch_deg,
            30.0);
}

// An index the list does not have is named; so is a path that gives no index, or a bad value.
TEST(ConfigList, OverrideWithBadIndexIsRejected) {
  EXPECT_TRUE(failsWith("", {"extra_cameras.0.pitch_deg=30"},
                        {"--set extra_cameras.0.pitch_deg=30", "extra_cameras: ", "index 0", "has 0 elements"}));
  EXPECT_TRUE(failsWith(kTwoCameras, {"extra_cameras.2.pitch_deg=30"},
                        {"--set extra_cameras.2.pitch_deg=30", "index 2", "has 2 elements", "extra_cameras=["}));
  EXPECT_TRUE(failsWith(kTwoCameras, {"extra_cameras.pitch_deg=30"},
                        {"--set extra_cameras.pitch_deg=30", "extra_cameras: ", "element index", "\"pitch_deg\""}));
  EXPECT_TRUE(failsWith(kTwoCameras, {"extra_cameras.1.pitch_deg=95"},
                        {"--set extra_cameras.1.pitch_deg=95", "extra_cameras[1].pitch_deg: 95 is out of range"}));
  EXPECT_TRUE(failsWith(kTwoCameras, {"extra_cameras.1.pich_deg=5"},
                        {"extra_cameras[1].pich_deg", "did you mean extra_cameras[1].pitch_deg?"}));
  EXPECT_TRUE(failsWith(kTwoCameras, {"extra_cameras.1=5"}, {"extra_cameras[1]", "expected a map", "got 5"}));
  // Index paths are only for --set: in YAML a list is a sequence, not a map of indices.
  EXPECT_TRUE(failsWith("", {"extra_cameras={0: {name: side}}"}, {"extra_cameras", "expected a sequence"}));
}

// Lists are written as block sequences of commented maps; an empty one as [] with its doc.
TEST(ConfigList, WritesBlockSequenceOfCommentedMaps) {
  EXPECT_NE(writeConfigYaml(Config{}).find(
                "\n\n# more cameras (up to two), each calibrated into the same world frame\nextra_cameras: []\n\n# "),
            std::string::npos);
  Config c;
  c.extra_cameras.resize(2);
  c.extra_cameras[0].name = "side";
  c.extra_cameras[1].name = "top";
  const std::string yaml = writeConfigYaml(c);
  EXPECT_NE(yaml.find("\n# more cameras (up to two), each calibrated into the same world frame\n"
                      "extra_cameras:\n"
                      "  - name: side  # label used in logs and messages\n"
                      "    rate: 60.0  # frames per second\n"),
            std::string::npos)
      << yaml;
  EXPECT_NE(yaml.find("\n    # colour stream intrinsics (a real D435 at 640x480)\n    color:\n      width: 640  # pixels\n"),
            std::string::npos);
  EXPECT_NE(yaml.find("    depth_to_color: [0.01431, 0.0006, 0.00061]  # m, depth-to-colour translation [x, y, z]\n\n"
                      "  - name: top  #"),
            std::string::npos);
}

// A written list loads back to the same list, and writes the same again.
TEST(ConfigList, WriteLoadWriteRoundTrips) {
  const Config c = loadConfigFromString(kTwoCameras, "my.yaml", {"extra_cameras.0.name=side cam"});
  const std::string once = writeConfigYaml(c);
  const Config back = loadConfigFromString(once, "written.yaml");
  ASSERT_EQ(back.extra_cameras.size(), 2U);
  EXPECT_EQ(back.extra_cameras[0].name, "side cam");
  EXPECT_EQ(back.extra_cameras[1].color.fx, 600.0);
  EXPECT_EQ(writeConfigYaml(back), once);
}

// Every camera, in `camera` and `extra_cameras`, needs its own name; the message
// points at the line of the repeated name (or of the element that kept the default).
TEST(ConfigList, DuplicateCameraNamesAreRejected) {
  EXPECT_EQ(messageOf("extra_cameras:\n  - name: side\n  - name: front\n"),
            "my.yaml:3:11: extra_cameras[1].name: \"front\" is also camera.name; each camera needs its own name");
  EXPECT_TRUE(failsWith("extra_cameras:\n  - name: side\n  - name: side\n",
                        {"my.yaml:3:11", "extra_cameras[1].name", "extra_cameras[0].name", "my.yaml:2:11"}));
  EXPECT_TRUE(failsWith("extra_cameras:\n  - pitch_deg: 30\n",
                        {"my.yaml:2:5", "extra_cameras[0].name: \"front\" is also camera.name"}));
  EXPECT_TRUE(failsWith(kTwoCameras, {"camera.name=top"},
                        {"extra_cameras[1].name", "\"top\" is also camera.name", "--set camera.name=top"}));
  EXPECT_TRUE(failsWith(kTwoCameras, {"extra_cameras.1.name=side"},
                        {"--set extra_cameras.1.name=side: extra_cameras[1].name", "extra_cameras[0].name"}));
  Config c;
  c.extra_cameras.resize(1);
  try {
    validate(c);
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "extra_cameras[0].name: \"front\" is also camera.name; each camera needs its own name");
  }
  c.extra_cameras[0].name = "side";
  EXPECT_NO_THROW(validate(c));
}

// Each extra camera is checked as `camera` is, with its index in the key paths.
TEST(ConfigList, ExtraCameraRelationsAreChecked) {
  EXPECT_EQ(messageOf("extra_cameras:\n  - name: side\n    min_range: 5\n"),
            "my.yaml:3:16: extra_cameras[0].min_range: 5 must be less than extra_cameras[0].max_range (4)");
}

// Replacing a list forgets where its old elements were written, so a later
// error does not point at a line whose value was replaced.
TEST(ConfigList, ReplacedListForgetsOldLocations) {
  const std::string message = messageOf("extra_cameras:\n  - name: side\n", {"extra_cameras=[{pitch_deg: 3}]"});
  EXPECT_EQ(message.rfind("--set extra_cameras=[{pitch_deg: 3}]: extra_cameras[0].name: \"front\"", 0), 0U)
      << message;
  EXPECT_EQ(message.find("my.yaml"), std::string::npos) << message;
}

// A key put in the wrong section points to the cameras' keys too.
TEST(ConfigList, UnknownKeySuggestsListElementKey) {
  EXPECT_TRUE(failsWith("planner:\n  pitch_deg: 3\n",
                        {"my.yaml:2:3", "did you mean camera.pitch_deg or extra_cameras[i].pitch_deg?"}));
}

// --- Overrides ---------------------------------------------------------------

// --set reaches keys nested several sections deep.
TEST(Config, OverrideSetsNestedKey) {
  const Config c = loadConfig("", {"planner.tracker.odds_max=4", "arm.shoulder.min_deg=-90"});
  EXPECT_EQ(c.planner.tracker.odds_max, 4.0);
  EXPECT_EQ(c.arm.shoulder.min_deg, -90.0);
}

// An override value is YAML, so arrays are flow sequences.
TEST(Config, OverrideSetsArray) {
  EXPECT_EQ(loadConfig("", {"camera.position=[1, -2, 0.5]"}).camera.position, (std::array<double, 3>{1.0, -2.0, 0.5}));
  EXPECT_EQ(loadConfig("", {"sim.colors=[green,blue]"}).sim.colors, (std::vector<std::string>{"green", "blue"}));
}

// Choices are set by name.
TEST(Config, OverrideSetsChoice) {
  EXPECT_EQ(loadConfig("", {"arm.wrist.model=mx28"}).arm.wrist.model, ServoModelId::MX28);
  EXPECT_EQ(loadConfig("", {"planner.kind=seed"}).planner.kind, PlannerKind::Seed);
}

// A flow map sets several keys of a section at once; the others keep their values.
TEST(Config, OverrideSetsSectionFromFlowMap) {
  const Config c = loadConfig("", {"planner.tracker={odds_max: 4, odds_hit: 2}"});
  EXPECT_EQ(c.planner.tracker.odds_max, 4.0);
  EXPECT_EQ(c.planner.tracker.odds_hit, 2.0);
  EXPECT_EQ(c.planner.tracker.odds_miss, TrackerConfig{}.odds_miss);
}

// Spaces around the key (from quoting on a shell) do not matter.
TEST(Config, OverrideToleratesSpacesAroundKey) {
  EXPECT_EQ(loadConfig("", {" planner.outer_radius = 0.2"}).planner.outer_radius, 0.2);
}

// Overrides apply in order, so the last one for a key wins.
TEST(Config, LaterOverrideWinsOverEarlier) {
  const Config c = loadConfig("", {"planner.outer_radius=0.2", "planner.outer_radius=0.3"});
  EXPECT_EQ(c.planner.outer_radius, 0.3);
}

// Overrides apply after the file, and only to the keys they name.
TEST(Config, OverrideWinsOverFile) {
  const Config c = loadConfigFromString("planner:\n  outer_radius: 0.2\n  inner_radius: 0.05\n", "my.yaml",
                                        {"planner.outer_radius=0.3"});
  EXPECT_EQ(c.planner.outer_radius, 0.3);
  EXPECT_EQ(c.planner.inner_radius, 0.05);
}

// A bad override value names the --set argument as its source.
TEST(Config, OverrideErrorNamesTheArgument) {
  EXPECT_EQ(messageOf("", {"planner.outer_radius=5"}),
            "--set planner.outer_radius=5: planner.outer_radius: 5 is out of range [0.01, 2]");
  EXPECT_TRUE(failsWith("", {"sim.seed=abc"}, {"--set sim.seed=abc", "sim.seed", "expected an integer"}));
}

// An override must be an assignment.
TEST(Config, OverrideWithoutEqualsIsRejected) {
  EXPECT_TRUE(failsWith("", {"planner.outer_radius"}, {"--set planner.outer_radius", "expected key.path=value"}));
}

// Empty components make a key path that cannot name anything.
TEST(Config, OverrideWithMalformedPathIsRejected) {
  EXPECT_TRUE(failsWith("", {"planner..outer_radius=1"}, {"--set planner..outer_radius=1", "not a key path"}));
  EXPECT_TRUE(failsWith("", {"=1"}, {"--set =1", "not a key path"}));
}

// An override of a key that does not exist fails like a misspelt key in a file.
TEST(Config, OverrideOfUnknownKeyIsRejected) {
  EXPECT_TRUE(
      failsWith("", {"planner.outer_radiu=0.2"},
                {"--set planner.outer_radiu=0.2", "planner.outer_radiu", "did you mean planner.outer_radius?"}));
  EXPECT_TRUE(failsWith("", {"nosuch.key=1"}, {"--set nosuch.key=1", "nosuch: unknown key"}));
}

// A section cannot be replaced by a value, not even by nothing.
TEST(Config, OverrideOfSectionWithScalarIsRejected) {
  EXPECT_TRUE(failsWith("", {"planner.tracker=5"}, {"--set planner.tracker=5", "planner.tracker", "is a section"}));
  EXPECT_TRUE(failsWith("", {"planner="}, {"--set planner=", "planner", "is a section"}));
}

// Going through a value as if it were a section is a type error on that value.
TEST(Config, OverridePathThroughValueIsRejected) {
  EXPECT_TRUE(failsWith("", {"planner.outer_radius.x=1"},
                        {"--set planner.outer_radius.x=1", "planner.outer_radius", "expected a number, got a map"}));
}

// An override value that is not YAML is reported as such.
TEST(Config, OverrideValueSyntaxErrorIsRejected) {
  EXPECT_TRUE(failsWith("", {"camera.position=[1, 2"}, {"--set camera.position=[1, 2", "camera.position", "YAML"}));
}

// --- Cross-key checks --------------------------------------------------------

// Each min/max pair and strict ordering is checked, naming both keys and the --set that broke it.
TEST(Config, InconsistentPairsAreRejected) {
  struct Case {
    std::string assignment;
    std::string first;
    std::string second;
  };
  const std::vector<Case> cases{
      {"sim.ball.rolling_decel_min=0.5", "sim.ball.rolling_decel_min", "sim.ball.rolling_decel_max"},
      {"sim.shots.release_distance_min=3", "sim.shots.release_distance_min", "sim.shots.release_distance_max"},
      {"sim.shots.speed_min=5", "sim.shots.speed_min", "sim.shots.speed_max"},
      {"sim.shots.balls_per_shot_min=2", "sim.shots.balls_per_shot_min", "sim.shots.balls_per_shot_max"},
      {"sim.shots.release_slip_min=0.5", "sim.shots.release_slip_min", "sim.shots.release_slip_max"},
      {"sim.shots.hand_time_min=0.1", "sim.shots.hand_time_min", "sim.shots.hand_time_max"},
      {"sim.shots.lying_balls_min=1", "sim.shots.lying_balls_min", "sim.shots.lying_balls_max"},
      {"sim.shots.lying_distance_min=3", "sim.shots.lying_distance_min", "sim.shots.lying_distance_max"},
      {"sim.ball.seam_x_min=3", "sim.ball.seam_x_min", "sim.ball.seam_x_max"},
      {"vision.volume.x_min=4", "vision.volume.x_min", "vision.volume.x_max"},
      {"vision.volume.y_max=-2", "vision.volume.y_min", "vision.volume.y_max"},
      {"vision.volume.z_min=0.2", "vision.volume.z_min", "vision.volume.z_max"},
      {"arm.shoulder.min_deg=120", "arm.shoulder.min_deg", "arm.shoulder.max_deg"},
      {"arm.wrist.max_deg=-160", "arm.wrist.min_deg", "arm.wrist.max_deg"},
      {"planner.inner_radius=0.175", "planner.inner_radius", "planner.outer_radius"},
      {"planner.tracker.odds_remove=5", "planner.tracker.odds_remove", "planner.tracker.odds_max"},
      {"planner.tracker.odds_confirm=6", "planner.tracker.odds_confirm", "planner.tracker.odds_max"},
      {"camera.min_range=4", "camera.min_range", "camera.max_range"},
      {"sim.shots.goal_half_width=0.2", "planner.intercept.goal_half_width", "sim.shots.goal_half_width"},
      {"planner.intercept.ball_radius=0.02", "planner.intercept.ball_radius", "sim.ball.radius"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.assignment);
    EXPECT_TRUE(failsWith("", {c.assignment}, {"--set " + c.assignment, c.first + ": ", c.second}));
  }
}

// With arrival timestamps the filter's latency is the camera's: a mismatch names both.
TEST(Config, ArrivalLatencyMustMatchTheCamera) {
  EXPECT_NO_THROW(loadConfigFromString("", "my.yaml", {"planner.filter.timestamps=arrival"}));
  EXPECT_TRUE(failsWith("", {"planner.filter.timestamps=arrival", "camera.latency=0.06"},
                        {"planner.filter.camera_latency: ", "camera.latency"}));
}

// A cross-key error points at the line in the file that set the key.
TEST(Config, CrossKeyErrorPointsAtFileLine) {
  EXPECT_EQ(messageOf("planner:\n  inner_radius: 0.2\n"),
            "my.yaml:2:17: planner.inner_radius: 0.2 must be less than planner.outer_radius (0.175)");
}

// When the two keys come from different places, both places are named.
TEST(Config, CrossKeyErrorNamesEverySource) {
  EXPECT_TRUE(
      failsWith("planner:\n  inner_radius: 0.15\n", {"planner.outer_radius=0.1"},
                {"my.yaml:2:17", "planner.inner_radius", "planner.outer_radius", "--set planner.outer_radius=0.1"}));
}

// Direction is a sign; 0 would freeze the joint, and the range [-1, 1] alone allows it.
TEST(Config, ZeroJointDirectionIsRejected) {
  EXPECT_TRUE(failsWith("arm:\n  elbow:\n    direction: 0\n", {"my.yaml:3:16", "arm.elbow.direction", "+1 or -1"}));
  EXPECT_EQ(loadConfig("", {"arm.elbow.direction=-1"}).arm.elbow.direction, -1);
}

// Two joints on one id would both obey the same goal position.
TEST(Config, SharedServoIdIsRejected) {
  EXPECT_TRUE(failsWith("", {"arm.wrist.id=1"}, {"--set arm.wrist.id=1", "arm.wrist.id", "arm.shoulder.id"}));
}

// Colours must be a non-empty set of the detector's colours, at least one per ball of a shot.
TEST(Config, BadColoursAreRejected) {
  EXPECT_TRUE(failsWith("sim:\n  colors: []\n", {"my.yaml:2:11", "sim.colors", "at least one"}));
  EXPECT_TRUE(failsWith("sim:\n  colors: [orange, red]\n",
                        {"my.yaml:2:11", "sim.colors[1]", "\"red\"", "green, blue, orange"}));
  EXPECT_TRUE(failsWith("sim:\n  colors: [green, green]\n", {"my.yaml:2:11", "sim.colors[1]", "repeats \"green\""}));
  EXPECT_TRUE(failsWith("sim:\n  colors: [green, blue]\n  shots:\n    balls_per_shot_max: 3\n",
                        {"my.yaml:4:25", "sim.shots.balls_per_shot_max", "sim.colors", "my.yaml:2:11"}));
  EXPECT_NO_THROW(loadConfig("", {"sim.shots.balls_per_shot_min=3", "sim.shots.balls_per_shot_max=3"}));
}

// Keys the renderer, the detector or the arm would refuse only at run time are refused when
// the configuration loads, naming the key (issue 18 items 3, 6 and 7).
TEST(Config, RunTimeRefusalsAreLoadErrors) {
  struct Case {
    std::vector<std::string> set;
    std::vector<std::string> expected;
  };
  const Case cases[] = {
      {{"sim.render.felt_x_min=3.0"}, {"sim.render.felt_x_min: 3 must be less than sim.render.felt_x_max"}},
      {{"sim.render.felt_y_max=-1.0"}, {"sim.render.felt_y_min", "sim.render.felt_y_max"}},
      {{"sim.render.light_direction=[0, 0, 0]"}, {"sim.render.light_direction", "no direction"}},
      {{"sim.render.hole_cluster_mean_pixels=10"}, {"sim.render.hole_cluster_min_pixels", "hole_cluster_mean_pixels"}},
      {{"vision.detector.erode_2=4"}, {"vision.detector.erode_2: 4 px is even"}},
      {{"vision.detector.orange.s_min=200", "vision.detector.orange.s_max=100"},
       {"vision.detector.orange.s_min: 200 must not exceed vision.detector.orange.s_max"}},
      {{"vision.detector.blue.v_min=90", "vision.detector.blue.v_max=80"}, {"vision.detector.blue.v_min"}},
      {{"arm.home.shoulder_deg=170"}, {"arm.home.shoulder_deg: 170 deg is outside the joint's limits"}},
      // Issue 18 item 6: a zero offset that puts the limits beyond the servo's ticks failed
      // only when the driver opened the bus (exit 1, no key).
      {{"arm.shoulder.zero_offset_deg=60"}, {"arm.shoulder.zero_offset_deg: put the servo at -50 .. 170 deg", "MX-28"}},
      {{"arm.wrist.zero_offset_deg=151"}, {"arm.wrist.zero_offset_deg", "1 .. 300.7 deg", "AX-12A's 0 .. 299.71 deg"}},
      {{"arm.elbow.direction=-1", "arm.elbow.zero_offset_deg=350"}, {"arm.elbow.zero_offset_deg", "200 .. 500 deg"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.set.front());
    EXPECT_TRUE(failsWith("", c.set, c.expected));
  }
  // Hue wraps through red: h_min above h_max is a range, not an empty one.
  EXPECT_NO_THROW(loadConfig("", {"vision.detector.orange.h_min=170", "vision.detector.orange.h_max=10"}));
  // A reversed joint whose limits still fit, and the AX-12A's last tick, are fine.
  EXPECT_NO_THROW(loadConfig("", {"arm.elbow.direction=-1"}));
  EXPECT_NO_THROW(loadConfig("", {"arm.wrist.min_deg=-150", "arm.wrist.max_deg=149.7", "arm.wrist.zero_offset_deg=150"}));
  // Within a tick of the end the driver rounds the limit inwards, as here.
  EXPECT_NO_THROW(loadConfig("", {"arm.wrist.max_deg=149.9", "arm.wrist.zero_offset_deg=150"}));
}

// A range-dependent subpixel needs a camera subpixel to grow from: 0 would make NaN noise.
TEST(Config, SubpixelSlopeNeedsACameraSubpixel) {
  EXPECT_TRUE(failsWith("", {"camera.subpixel=0", "sim.camera_model.depth_subpixel_slope=0.05"},
                        {"sim.camera_model.depth_subpixel_slope", "camera.subpixel"}));
  EXPECT_TRUE(failsWith("", {"camera.subpixel=0", "sim.render.depth_subpixel_slope=0.05"},
                        {"sim.render.depth_subpixel_slope", "camera.subpixel"}));
  EXPECT_NO_THROW(loadConfig("", {"camera.subpixel=0"}));
}

// Lying balls are placed beyond the arm's sweep, so a range wholly inside it is refused
// (a long arm with a near lying_distance_min is not); only when there are lying balls.
TEST(Config, LyingBallsInsideArmSweepAreRejected) {
  EXPECT_TRUE(failsWith("", {"sim.shots.lying_balls_max=1", "sim.shots.lying_distance_min=0.1", "sim.shots.lying_distance_max=0.25"},
                        {"sim.shots.lying_distance_max", "within the arm's sweep"}));
  EXPECT_NO_THROW(loadConfig("", {"sim.shots.lying_balls_max=1", "sim.shots.lying_distance_min=0.2"}));
  EXPECT_NO_THROW(loadConfig("", {"sim.shots.lying_balls_max=1", "arm.upper_length=0.3", "arm.fore_length=0.3"}));
  EXPECT_NO_THROW(loadConfig("", {"sim.shots.lying_distance_min=0.1", "sim.shots.lying_distance_max=0.25"}));
  EXPECT_NO_THROW(loadConfig("", {"sim.shots.lying_balls_max=1", "sim.shots.lying_distance_min=1.5",
                                  "sim.shots.lying_distance_max=1.5"}));
}

// validate() on its own checks a struct built in code, with key paths in the message.
TEST(Config, ValidateChecksStructBuiltInCode) {
  Config c;
  c.arm.elbow.min_deg = 10.0;
  c.arm.elbow.max_deg = -10.0;
  try {
    validate(c);
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "arm.elbow.min_deg: 10 must not exceed arm.elbow.max_deg (-10)");
  }
}

// --- Writing -----------------------------------------------------------------

// The defaults are written with a header, section docs above sections and key docs beside keys.
TEST(Config, WritesHeaderSectionDocsAndKeyDocs) {
  const std::string yaml = writeConfigYaml(Config{});
  EXPECT_EQ(yaml.rfind("# goalkeeper configuration", 0), 0U) << yaml;
  EXPECT_NE(yaml.find("`goalkeeper config defaults`"), std::string::npos);
  EXPECT_NE(yaml.find("struct defaults"), std::string::npos);
  EXPECT_NE(yaml.find("\n# central planner\nplanner:\n  kind: kalman  # kalman (filter + intercept), seed (the report's), oracle (true ball "
                      "states, sim only) or none\n"),
            std::string::npos);
  EXPECT_NE(yaml.find("\n  # ball tracker (report II.B.2); kalman uses its odds and first-sighting gate\n  tracker:\n"
                      "    coordinate_history: 5  # samples"),
            std::string::npos);
}

// Doubles come out in their shortest exact form, with a decimal point to mark them as reals.
TEST(Config, WritesShortestRoundTripDoubles) {
  Config c;
  c.planner.outer_radius = 0.1 + 0.2;  // not 0.3: needs all 17 digits to read back
  const std::string yaml = writeConfigYaml(c);
  EXPECT_NE(yaml.find("  goal_half_width: 0.175  #"), std::string::npos);
  EXPECT_NE(yaml.find("  outer_radius: 0.30000000000000004  #"), std::string::npos);
  EXPECT_NE(yaml.find("  control_rate: 200.0  #"), std::string::npos);
  EXPECT_NE(yaml.find("  physics_dt: 0.001  #"), std::string::npos);
  EXPECT_NE(yaml.find("  seed: 1  #"), std::string::npos);
  EXPECT_EQ(loadConfigFromString(yaml, "written.yaml").planner.outer_radius, 0.1 + 0.2);
}

// Arrays, string lists and choices take their YAML flow and name forms.
TEST(Config, WritesArraysListsAndChoices) {
  const std::string yaml = writeConfigYaml(Config{});
  EXPECT_NE(yaml.find("  position: [-0.33, 0.0, 0.35]  #"), std::string::npos);
  EXPECT_NE(yaml.find("  colors: [orange, green, blue]  #"), std::string::npos);
  EXPECT_NE(yaml.find("    model: ax12a  #"), std::string::npos);
}

// Strings a YAML reader would take for something else are quoted, so they read back as written.
TEST(Config, QuotesStringsThatWouldNotReadBack) {
  for (const std::string name :
       {"true", "", "42", "a: b", "x # y", "say \"hi\"", "back\\slash", "-dash", "tab\there"}) {
    SCOPED_TRACE(name);
    Config c;
    c.camera.name = name;
    EXPECT_EQ(loadConfigFromString(writeConfigYaml(c), "written.yaml").camera.name, name);
  }
}

// Only the defaults claim to be the defaults.
TEST(Config, NonDefaultConfigDoesNotClaimToBeDefaults) {
  Config c;
  c.sim.seed = 2;
  EXPECT_EQ(writeConfigYaml(c).find("Written by `goalkeeper config defaults` from the struct defaults"),
            std::string::npos);
}

// Written YAML loads back to the same configuration, values of every kind included.
TEST(Config, WriteLoadWriteRoundTrips) {
  const Config c = loadConfig(
      "", {"camera.name=side cam", "camera.position=[0.1, -1e-3, 0.30000000000000004]",
           "planner.outer_radius=0.123456789012345", "sim.physics_dt=1e-5", "sim.colors=[blue, orange]",
           "arm.elbow.model=ax12a", "arm.elbow.zero_offset_deg=150", "arm.elbow.max_deg=149.7", "arm.wrist.direction=-1", "arm.wrist.zero_offset_deg=149.7", "sim.seed=2147483647", "vision.volume.z_min=-0.0",
           "extra_cameras=[{name: side, position: [0.5, 1.0, 0.4]}, {name: \"top #2\", pitch_deg: 90}]"});
  const std::string once = writeConfigYaml(c);
  const std::string twice = writeConfigYaml(loadConfigFromString(once, "written.yaml"));
  EXPECT_EQ(once, twice);
}

// --- config/default.yaml ------------------------------------------------------

// The shipped default.yaml is exactly what the struct defaults produce, so they cannot drift apart.
TEST(Config, DefaultYamlMatchesStructDefaults) {
  ASSERT_TRUE(std::filesystem::exists(kDefaultYaml)) << kDefaultYaml << " is missing";
  EXPECT_EQ(readFile(kDefaultYaml), writeConfigYaml(Config{}))
      << "config/default.yaml differs from the struct defaults (include/gk/*/config.hpp).\n"
         "Regenerate it with `goalkeeper config defaults > config/default.yaml` and review the diff.";
}

// Loading default.yaml gives back the defaults.
TEST(Config, DefaultYamlLoadsBackToDefaults) {
  EXPECT_EQ(writeConfigYaml(loadConfig(kDefaultYaml)), writeConfigYaml(Config{}));
}

}  // namespace
}  // namespace gk

namespace gk {

// Every preset loads and passes validation, and says which it is.
TEST(ConfigPreset, EveryPresetLoads) {
  for (const auto& [name, preset] : kSimPresetChoices) {
    const Config c = loadConfigFromString("", "test", {"sim.preset=" + std::string(name)});
    EXPECT_EQ(c.sim.preset, preset) << name;
    EXPECT_NO_THROW(validate(c)) << name;
  }
}

// A preset is a layer beneath the file and --set: it sets its keys, and what the file or --set says wins.
TEST(ConfigPreset, FileAndSetWinOverThePreset) {
  const Config hard = loadConfigFromString("sim:\n  preset: hard\n", "test");
  EXPECT_DOUBLE_EQ(hard.sim.shots.speed_max, 6.0);
  EXPECT_DOUBLE_EQ(hard.camera.latency, 0.1);
  EXPECT_GT(hard.sim.model_error.servo_speed, 0.0);
  // The file's own key wins, wherever it stands relative to the preset key.
  const Config file_wins = loadConfigFromString("sim:\n  shots:\n    speed_max: 3.0\n  preset: hard\n", "test");
  EXPECT_DOUBLE_EQ(file_wins.sim.shots.speed_max, 3.0);
  EXPECT_DOUBLE_EQ(file_wins.camera.latency, 0.1);
  const Config set_wins = loadConfigFromString("", "test", {"sim.preset=hard", "camera.latency=0.05"});
  EXPECT_DOUBLE_EQ(set_wins.camera.latency, 0.05);
  // --set can choose the preset a file names another one than.
  const Config chosen = loadConfigFromString("sim:\n  preset: hard\n", "test", {"sim.preset=ideal"});
  EXPECT_EQ(yamlOf(chosen), yamlOf(Config{}));
}

// A relation across keys is checked with the preset applied: speed_min above the hard preset's maximum is refused.
TEST(ConfigPreset, RelationsSeeThePreset) {
  EXPECT_NO_THROW(loadConfigFromString("", "test", {"sim.preset=hard", "sim.shots.speed_min=5"}));
  EXPECT_THROW(loadConfigFromString("", "test", {"sim.shots.speed_min=5"}), ConfigError);
}

} // namespace gk

namespace gk {

// A command's own defaults lie beneath the file and --set: its preset runs unless they name another.
TEST(ConfigPreset, CommandDefaultsLieBeneath) {
  const std::vector<std::string> beneath{"sim.preset=realistic"};
  EXPECT_EQ(loadConfigFromString("", "test", {}, beneath).sim.preset, SimPreset::Realistic);
  EXPECT_DOUBLE_EQ(loadConfigFromString("", "test", {}, beneath).camera.latency, 0.085);
  EXPECT_EQ(loadConfigFromString("sim:\n  preset: hard\n", "test", {}, beneath).sim.preset, SimPreset::Hard);
  EXPECT_EQ(loadConfigFromString("", "test", {"sim.preset=ideal"}, beneath).sim.preset, SimPreset::Ideal);
  EXPECT_DOUBLE_EQ(loadConfigFromString("", "test", {"sim.preset=ideal"}, beneath).camera.latency, 0.04);
}

} // namespace gk

namespace gk {

// The loader says which of the preset's keys the file or --set set instead, so a run can say its preset was not all applied.
TEST(ConfigPreset, OverriddenKeysAreListed) {
  EXPECT_TRUE(loadConfigFromString("", "test", {"sim.preset=hard"}).preset_overridden.empty());
  const Config c = loadConfigFromString("camera:\n  latency: 0.05\n", "test", {"sim.preset=hard", "sim.shots.speed_max=3"});
  EXPECT_EQ(c.preset_overridden, (std::vector<std::string>{"sim.shots.speed_max", "camera.latency"}));
  EXPECT_TRUE(loadConfigFromString("camera:\n  latency: 0.05\n", "test").preset_overridden.empty());
  // hard sets blur_exposure twice (its colour layer refines the measured one): named once.
  const Config d = loadConfigFromString("", "test", {"sim.preset=hard", "sim.camera_model.blur_exposure=0.01"});
  EXPECT_EQ(d.preset_overridden, (std::vector<std::string>{"sim.camera_model.blur_exposure"}));
}

} // namespace gk
