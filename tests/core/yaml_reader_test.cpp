// The shared YAML reader: a key given twice, a misspelt required key, and a config path that
// is no regular file (or far too big) each get an exact message naming file, key path and
// problem, instead of a silently kept first value, a vague "missing", a hang or a memory blow-up.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>

#include "config_test_util.hpp"
#include "core/config_error.hpp"
#include "core/workcell_config.hpp"
#include "core/yaml_reader.hpp"

using namespace cellguard;
namespace fs = std::filesystem;

namespace {

// The shared minimal workcell with a timing block (the line numbers below count on it).
const std::string kWorkcell = config_test::replace(config_test::kMinimalWorkcell, "sensors:\n",
                                                   "timing:\n  robot_stop_time_s: 0.25\nsensors:\n");

using config_test::error_of;
using config_test::replace;
using config_test::workcell_error;

std::string parse_error(const std::string& yaml) {
  return error_of([&] { parse_yaml(yaml, "cfg.yaml"); });
}

// The error of reading `key` as required from the top-level map, after reading `read_first`.
std::string required_error(const std::string& yaml, const std::string& key, const std::string& read_first = "") {
  return error_of([&] {
    MapReader m(parse_yaml(yaml, "cfg.yaml"));
    if (!read_first.empty()) (void)m.required(read_first);
    (void)m.required(key);
  });
}

std::string read_error(const fs::path& file) {
  return error_of([&] { (void)read_config_file(file); });
}

class ReadConfigFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string templ = (fs::temp_directory_path() / "cg_yaml_reader_XXXXXX").string();
    ASSERT_NE(::mkdtemp(templ.data()), nullptr);
    dir_ = templ;
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

// --- duplicate keys -------------------------------------------------------------------------

TEST(YamlDuplicateKey, TopLevel) {
  EXPECT_EQ(parse_error("a: 1\nb: 2\na: 3\n"),
            "cfg.yaml: a: duplicate key (first at line 1, column 1; again at line 3, column 1); give each key once");
}

TEST(YamlDuplicateKey, NestedBlockMapNamesTheKeyPath) {
  EXPECT_EQ(workcell_error(replace(kWorkcell, "  robot_stop_time_s: 0.25\n",
                                   "  robot_stop_time_s: 0.25\n  robot_stop_time_s: 0.0\n")),
            "workcell.yaml: timing.robot_stop_time_s: duplicate key (first at line 6, column 3; again at line 7, "
            "column 3); give each key once");
}

TEST(YamlDuplicateKey, FlowMapInsideAList) {
  EXPECT_EQ(workcell_error(replace(kWorkcell, "{fx: 220,", "{fx: 220, fx: 2200,")),
            "workcell.yaml: sensors[0].intrinsics.fx: duplicate key (first at line 11, column 18; again at line 11, "
            "column 27); give each key once");
}

TEST(YamlDuplicateKey, TopLevelOverrideAppendedToAWorkcell) {
  EXPECT_EQ(workcell_error(std::string(kWorkcell) + "voxel_size_m: 0.2\n"),
            "workcell.yaml: voxel_size_m: duplicate key (first at line 4, column 1; again at line 13, column 1); "
            "give each key once");
}

TEST(YamlDuplicateKey, InsideAMapInsideAListInsideAMap) {
  EXPECT_EQ(parse_error("a:\n  - x: 1\n  - {y: 1, z: {q: 1, q: 2}}\n"),
            "cfg.yaml: a[1].z.q: duplicate key (first at line 3, column 16; again at line 3, column 22); give each "
            "key once");
}

TEST(YamlDuplicateKey, SameKeyInDifferentMapsIsFine) {
  EXPECT_EQ(parse_error("a: {x: 1, y: 2}\nb: {x: 1}\nlist:\n  - {id: 1}\n  - {id: 2}\n"), "(no error)");
  EXPECT_EQ(workcell_error(kWorkcell), "(no error)");
}

TEST(YamlDuplicateKey, AliasesAreReadOnceAndCannotLoop) {
  EXPECT_EQ(parse_error("base: &b {x: 1}\nother: *b\n"), "(no error)");
  EXPECT_EQ(parse_error("a: &x [*x]\n"), "(no error)");  // an alias to its own ancestor
  EXPECT_EQ(parse_error("a: &x {b: *x, b: 1}\n"),
            "cfg.yaml: a.b: duplicate key (first at line 1, column 8; again at line 1, column 15); give each key once");
}

TEST(YamlDocuments, AnotherDocumentWithContentIsAnError) {
  EXPECT_EQ(parse_error("a: 1\n---\nb: 2\n"),
            "cfg.yaml:2: another YAML document ('---') starts here; a config file holds one");
  EXPECT_EQ(parse_error("a: 1\n---\n---\nb: 2\n"),
            "cfg.yaml:3: another YAML document ('---') starts here; a config file holds one");
  EXPECT_EQ(parse_error("---\na: 1\n"), "(no error)");         // one explicit document is fine
  EXPECT_EQ(parse_error("a: 1\n---\n# end\n"), "(no error)");  // an empty one ignores nothing
}

// --- a misspelt required key ----------------------------------------------------------------

TEST(YamlRequiredKey, MissingKeyNamesTheLikelyTypo) {
  EXPECT_EQ(required_error("name: x\nvoxel_sise_m: 0.05\n", "voxel_size_m"),
            "cfg.yaml: voxel_size_m: missing required key (is 'voxel_sise_m' on line 2 a typo of it?)");
}

TEST(YamlRequiredKey, NoHintWithoutACloseUnreadKey) {
  EXPECT_EQ(required_error("name: x\ncolour: blue\n", "voxel_size_m"), "cfg.yaml: voxel_size_m: missing required key");
  // 'fy' is one edit from 'fx', but it was read already, so it is no typo.
  EXPECT_EQ(required_error("fy: 1\n", "fx", "fy"), "cfg.yaml: fx: missing required key");
}

TEST(YamlRequiredKey, WorkcellTopLevelTypo) {
  EXPECT_EQ(workcell_error(replace(kWorkcell, "voxel_size_m:", "voxel_sise_m:")),
            "workcell.yaml: voxel_size_m: missing required key (is 'voxel_sise_m' on line 4 a typo of it?)");
}

TEST(YamlRequiredKey, WorkcellNestedTypos) {
  EXPECT_EQ(workcell_error(replace(kWorkcell, "{fx: 220,", "{fxx: 220,")),
            "workcell.yaml: sensors[0].intrinsics.fx: missing required key (is 'fxx' on line 11 a typo of it?)");
  EXPECT_EQ(workcell_error(replace(kWorkcell, "{translation_m:", "{translaton_m:")),
            "workcell.yaml: sensors[0].T_world_sensor.translation_m: missing required key (is 'translaton_m' on "
            "line 12 a typo of it?)");
}

// --- what read_config_file accepts ----------------------------------------------------------

TEST_F(ReadConfigFile, ADirectoryIsNamedAsOne) {
  fs::create_directory(dir_ / "adir.yaml");
  const std::string expected = (dir_ / "adir.yaml").string() + ": is a directory, expected a YAML config file";
  EXPECT_EQ(read_error(dir_ / "adir.yaml"), expected);
  EXPECT_EQ(error_of([&] { load_workcell_file(dir_ / "adir.yaml"); }), expected);  // was "expected a map"
}

TEST_F(ReadConfigFile, ASymlinkToADeviceIsRefused) {
  // /dev/null first, and ASSERT: an unfixed reader returns "" here and never gets to read
  // /dev/zero, which would eat memory without end.
  fs::create_symlink("/dev/null", dir_ / "null.yaml");
  ASSERT_EQ(read_error(dir_ / "null.yaml"),
            (dir_ / "null.yaml").string() + ": is a character device, expected a YAML config file");
  fs::create_symlink("/dev/zero", dir_ / "zero.yaml");
  EXPECT_EQ(read_error(dir_ / "zero.yaml"),
            (dir_ / "zero.yaml").string() + ": is a character device, expected a YAML config file");
}

TEST_F(ReadConfigFile, AFifoIsRefusedWithoutWaitingForAWriter) {
  const fs::path fifo = dir_ / "pipe.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A reader that opens the pipe would wait for a writer; this one lets such a reader finish
  // (and the test fail) instead of hanging.
  std::thread writer([&] { std::ofstream(fifo) << "a: 1\n"; });
  const std::string error = read_error(fifo);
  const int release = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);  // unblocks the writer's open
  writer.join();
  if (release >= 0) ::close(release);
  EXPECT_EQ(error, fifo.string() + ": is a FIFO (named pipe), expected a YAML config file");
}

TEST_F(ReadConfigFile, AMissingFileIsNamed) {
  EXPECT_EQ(read_error(dir_ / "nope.yaml"), (dir_ / "nope.yaml").string() + ": cannot open file (no such file)");
}

TEST_F(ReadConfigFile, SizeCap) {
  const fs::path file = dir_ / "big.yaml";
  std::ofstream(file) << std::string(kMaxConfigFileBytes, '#');
  EXPECT_EQ(read_config_file(file).size(), kMaxConfigFileBytes);  // at the cap: read
  std::ofstream(file, std::ios::app) << "\n";
  EXPECT_EQ(read_error(file), file.string() + ": is 4194305 bytes, more than the 4 MiB a config file may have");
}

// A map that needs one of two keys names the near-miss of either (a scenario step without
// path_m or duration_s, a tool without mesh or box_size_m).
TEST(YamlRequiredKey, OneOfSeveralNamesTheTypo) {
  const YamlValue step = parse_yaml("action: stand\nduraton_s: 3\n", "scenario.yaml");
  MapReader m(step);
  (void)m.optional("action");
  EXPECT_EQ(error_of([&] { m.fail_missing_one_of({"path_m", "duration_s"}); }),
            "scenario.yaml: missing required key: path_m or duration_s (is 'duraton_s' on line 2 a typo of it?)");
  const YamlValue tool = parse_yaml("id: gripper\nlink: tool0\n", "cell.yaml");
  MapReader t(tool);
  (void)t.required("id");
  (void)t.required("link");
  EXPECT_EQ(error_of([&] { t.fail_missing_one_of({"mesh", "box_size_m"}); }),
            "cell.yaml: missing required key: mesh or box_size_m");
}
