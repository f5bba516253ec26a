#include "terrain_io/terrain_file.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "terrain_io/terrain_family.h"
#include "terrain_io/terrain_generator.h"
#include "test_utilities.h"

namespace terrain_io {
namespace {

namespace fs = std::filesystem;

// The tests run in the package's test/ directory (see spot_add_gtest).
const std::string kData = "data/";

void ExpectSameTerrain(const Terrain& a, const Terrain& b) {
  ASSERT_EQ(a.stones.size(), b.stones.size());
  for (std::size_t i = 0; i < a.stones.size(); ++i) {
    EXPECT_EQ(a.stones[i].name(), b.stones[i].name());
    EXPECT_EQ(a.stones[i].z(), b.stones[i].z());
    EXPECT_EQ(a.stones[i].vertices(), b.stones[i].vertices()) << "stone " << i;  // Bitwise.
  }
  EXPECT_EQ(a.start.left, b.start.left);
  EXPECT_EQ(a.start.right, b.start.right);
  EXPECT_EQ(a.goal, b.goal);
  EXPECT_EQ(a.centerline, b.centerline);  // Bitwise.
}

// A fresh empty directory for one test.
fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("terrain_io_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> FilesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  return names;
}

GTEST_TEST(TerrainFileTest, LoadValidFile) {
  const Terrain t = LoadTerrainFile(kData + "valid.json");
  ASSERT_EQ(t.stones.size(), 2u);
  EXPECT_EQ(t.stones[0].name(), "a");
  EXPECT_EQ(t.stones[0].z(), 0.05);
  EXPECT_EQ(t.stones[1].z(), 0.0);  // Default.
  // The clockwise input is stored counter-clockwise, starting at the same vertex.
  EXPECT_GT(t.stones[0].Area(), 0.0);
  EXPECT_EQ(t.stones[0].vertices()[1], Eigen::Vector2d(1, 0));
  EXPECT_EQ(t.start.left, Eigen::Vector2d(0.5, 0.6));
  EXPECT_EQ(t.FindStone(t.start.right), 0);
  ASSERT_EQ(t.goal.size(), 4u);
}

GTEST_TEST(TerrainFileTest, RoundTripIsExact) {
  const fs::path dir = TempDir("file_round_trip");  // not round_trip_test.cc's folder (parallel)
  GridTerrainOptions options;
  options.max_rotation_deg = 30;
  options.size_jitter = 0.3;
  options.missing_probability = 0.2;
  options.seed = 11;
  options.shrink = 0.01;
  for (const Terrain& original :
       {DefaultTerrain(), SymmetricTerrain(), GenerateGridTerrain(options)}) {
    const std::string path = (dir / "t.json").string();
    SaveTerrainFile(original, path);
    const Terrain loaded = LoadTerrainFile(path);
    ExpectSameTerrain(original, loaded);
    EXPECT_EQ(TerrainToJson(loaded), TerrainToJson(original));
  }
  EXPECT_EQ(FilesIn(dir), std::vector<std::string>{"t.json"});  // No temporary files left.
}

GTEST_TEST(TerrainFileTest, ParseTerrainJsonMatchesTerrainToJson) {
  const Terrain t = DefaultTerrain();
  const std::string text = TerrainToJson(t);
  EXPECT_NE(text.find("\"stones\": ["), std::string::npos);
  EXPECT_NE(text.find("\"start\": {\"left\": [0.4, 0.15], \"right\": [0.4, -0.15]}"),
            std::string::npos)
      << text;
  ExpectSameTerrain(t, ParseTerrainJson(text, "<memory>"));
}

GTEST_TEST(TerrainFileTest, CenterlineRoundTripsAndIsOptional) {
  // A course that turns: its centreline is written and read back bit for bit.
  const Terrain course = GenerateCourseTerrain({CourseShape::kL, 3});
  ASSERT_GE(course.centerline.size(), 2u);
  const std::string text = TerrainToJson(course);
  EXPECT_NE(text.find("\"centerline\": [["), std::string::npos);
  ExpectSameTerrain(course, ParseTerrainJson(text, "<memory>"));
  // No centreline: no key, and a file without the key has none.
  EXPECT_EQ(TerrainToJson(DefaultTerrain()).find("centerline"), std::string::npos);
  EXPECT_TRUE(ParseTerrainJson(TerrainToJson(DefaultTerrain()), "<memory>").centerline.empty());
}

GTEST_TEST(TerrainFileTest, BadCenterlinesNameTheirPoint) {
  // The default terrain's text with a centreline key appended.
  const std::string base = TerrainToJson(DefaultTerrain());
  auto with = [&](const std::string& centerline) {
    return base.substr(0, base.rfind('}')) + ", \"centerline\": " + centerline + "}";
  };
  auto expect = [&](const std::string& centerline, const std::string& path, const std::string& what) {
    try {
      (void)ParseTerrainJson(with(centerline), "c.json");
      ADD_FAILURE() << centerline;
    } catch (const TerrainError& e) {
      EXPECT_EQ(e.file(), "c.json");
      EXPECT_EQ(e.json_path(), path) << e.what();
      EXPECT_CONTAINS(e.what(), what);
    }
  };
  EXPECT_EQ(ParseTerrainJson(with("[[0, 0], [1, 0]]"), "c.json").centerline.size(), 2u);
  expect("[[0, 0]]", "/centerline", "at least 2 points, got 1");
  expect("[]", "/centerline", "the centreline is empty");
  expect("\"L\"", "/centerline", "expected an array of points");
  expect("[[0, 0], [1, 0], [1, 0]]", "/centerline/2", "repeats the point before it");
  expect("[[0, 0], [1, 0, 2]]", "/centerline/1", "expected a point [x, y] of 2 numbers");
  expect("[[0, 0], [1, null]]", "/centerline/1/1", "expected a number, got null");
  expect("[[0, 0], [1e308, 0]]", "/centerline/1/0", "is outside");
  std::string many = "[";
  for (std::size_t i = 0; i <= kMaxCenterlinePoints; ++i) many += (i ? ", [" : "[") + std::to_string(i) + ", 0]";
  expect(many + "]", "/centerline", "at most 10000 points, got 10001");
  // The same rules for a terrain built in memory (ValidateTerrain, hence TerrainToJson too).
  Terrain t = DefaultTerrain();
  t.centerline = {{0, 0}, {std::nan(""), 1}};
  try {
    ValidateTerrain(t, "mem");
    ADD_FAILURE();
  } catch (const TerrainError& e) {
    EXPECT_EQ(e.json_path(), "/centerline/1");
    EXPECT_CONTAINS(e.what(), "not finite");
  }
  EXPECT_THROW((void)TerrainToJson(t), TerrainError);
  // ShrinkTerrain keeps it.
  EXPECT_EQ(ShrinkTerrain(GenerateCourseTerrain({CourseShape::kS, 1}), 0.02).centerline,
            GenerateCourseTerrain({CourseShape::kS, 1}).centerline);
}

struct BadFile {
  std::string file;
  std::string json_path;
  std::string problem_part;
};

class BadTerrainFileTest : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadTerrainFileTest, ThrowsTerrainErrorNamingFileAndPath) {
  const BadFile& bad = GetParam();
  const std::string path = kData + bad.file;
  ASSERT_TRUE(fs::exists(path)) << path;
  try {
    (void)LoadTerrainFile(path);
    FAIL() << "no exception for " << path;
  } catch (const TerrainError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.json_path(), bad.json_path) << what;
    EXPECT_CONTAINS(what, path);
    EXPECT_CONTAINS(what, path + ": " + bad.json_path + (bad.json_path.empty() ? "" : ": "));
    EXPECT_CONTAINS(e.problem(), bad.problem_part);
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllBadFiles, BadTerrainFileTest,
    ::testing::Values(
        BadFile{"invalid_json.json", "/stones/0", "invalid JSON at byte 71 (line 3, column 55): "},
        BadFile{"truncated.json", "/start/left/1", "invalid JSON at byte"},
        BadFile{"nan_literal.json", "/stones/0/polygon/1/0", "invalid literal"},
        BadFile{"huge_number.json", "/stones/0/polygon/1/0", "number overflow parsing '1e400'"},
        BadFile{"top_level_array.json", "", "expected a JSON object at the top level, got array"},
        BadFile{"missing_stones.json", "/stones", "missing required key \"stones\""},
        BadFile{"missing_polygon.json", "/stones/1/polygon", "missing required key \"polygon\""},
        BadFile{"missing_goal.json", "/goal", "missing required key \"goal\""},
        BadFile{"missing_right_foot.json", "/start/right", "missing required key \"right\""},
        BadFile{"wrong_type_name.json", "/stones/0/name", "expected a string, got number"},
        BadFile{"wrong_type_stones.json", "/stones", "expected an array of stones, got object"},
        BadFile{"wrong_type_z.json", "/stones/0/z", "expected a number, got string"},
        BadFile{"wrong_type_coordinate.json", "/stones/0/polygon/1/1",
                "expected a number, got boolean"},
        BadFile{"point_three_numbers.json", "/stones/0/polygon/2",
                "expected a point [x, y] of 2 numbers, got an array of 3 elements"},
        BadFile{"foot_not_a_point.json", "/start/left", "expected a point [x, y] of 2 numbers"},
        BadFile{"nonconvex.json", "/stones/1/polygon/3",
                "stone 'arrow': polygon is not convex: reflex vertex 3 (3, 0.5)"},
        BadFile{"degenerate.json", "/stones/0/polygon", "stone 'line': polygon is degenerate"},
        BadFile{"too_few_vertices.json", "/stones/0/polygon", "at least 3 are required"},
        BadFile{"duplicate_names.json", "/stones/2/name",
                "duplicate stone name 'a' (already used by /stones/0)"},
        BadFile{"empty_stones.json", "/stones", "the stone list is empty"},
        BadFile{"start_off_stones.json", "/start/right",
                "right foot (0.6, 0.7) is not on any stone"},
        BadFile{"bad_goal.json", "/goal/polygon/3", "goal polygon is not convex"},
        BadFile{"goal_not_object.json", "/goal", "expected an object"}),
    [](const ::testing::TestParamInfo<BadFile>& param_info) {
      std::string name = param_info.param.file.substr(0, param_info.param.file.find('.'));
      return name;
    });

GTEST_TEST(StoneFileTest, RoundTripAndTerrainFilesAreStoneFiles) {
  GridTerrainOptions g;
  g.max_rotation_deg = 20;
  g.max_height = 0.2;
  const Terrain t = GenerateGridTerrain(g);
  const std::string text = StonesToJson(t.stones);
  EXPECT_EQ(text.find("\"start\""), std::string::npos);
  const std::vector<Stone> back = ParseStonesJson(text, "s.json");
  ASSERT_EQ(back.size(), t.stones.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].name(), t.stones[i].name());
    EXPECT_EQ(back[i].vertices(), t.stones[i].vertices());
    EXPECT_EQ(back[i].z(), t.stones[i].z());
  }
  // A full terrain file is a valid stone file; a stone file is not a terrain file.
  EXPECT_EQ(ParseStonesJson(TerrainToJson(t), "t.json").size(), t.stones.size());
  try {
    (void)ParseTerrainJson(text, "s.json");
    ADD_FAILURE();
  } catch (const TerrainError& e) {
    EXPECT_EQ(e.json_path(), "/start");
  }
  const fs::path dir = TempDir("stones");
  SaveStonesFile(t.stones, (dir / "s.json").string());
  EXPECT_EQ(LoadStonesFile((dir / "s.json").string()).size(), t.stones.size());
  EXPECT_EQ(FilesIn(dir), std::vector<std::string>{"s.json"});
}

GTEST_TEST(StoneFileTest, Errors) {
  auto expect = [](const std::string& text, const std::string& path, const std::string& what) {
    try {
      (void)ParseStonesJson(text, "bad.json");
      ADD_FAILURE() << text;
    } catch (const TerrainError& e) {
      EXPECT_EQ(e.file(), "bad.json");
      EXPECT_EQ(e.json_path(), path) << e.what();
      EXPECT_CONTAINS(e.what(), what);
    }
  };
  expect("{}", "/stones", "missing required key");
  expect("{\"stones\": []}", "/stones", "empty");
  expect("{\"stones\": [{\"name\": \"a\", \"polygon\": [[0,0],[1,0],[1,1],[0.9,0.1]]}]}",
         "/stones/0/polygon/3", "not convex");
  expect("{\"stones\": [{\"name\": \"a\", \"polygon\": [[0,0],[1,0],[1,1]]}, "
         "{\"name\": \"a\", \"polygon\": [[0,0],[1,0],[1,1]]}]}",
         "/stones/1/name", "duplicate stone name");
  expect("{\"stones\": [", "/stones/0", "invalid JSON");
  EXPECT_THROW((void)StonesToJson({}), TerrainError);
  const fs::path dir = TempDir("stones_errors");
  EXPECT_THROW(SaveStonesFile({}, (dir / "s.json").string()), TerrainError);
  EXPECT_THROW(SaveStonesFile({Stone("a", {{0, 0}, {1, 0}, {1, 1}})},
                              (dir / "no_such_dir" / "s.json").string()),
               TerrainError);
  EXPECT_TRUE(FilesIn(dir).empty());
  EXPECT_THROW((void)LoadStonesFile((dir / "missing.json").string()), TerrainError);
}

GTEST_TEST(TerrainFileTest, MissingFile) {
  try {
    (void)LoadTerrainFile("data/no_such_terrain.json");
    FAIL() << "no exception";
  } catch (const TerrainError& e) {
    EXPECT_STREQ(e.what(),
                 "data/no_such_terrain.json: cannot open terrain file: No such file or directory");
  }
  try {
    (void)LoadTerrainFile("data");
    FAIL() << "no exception";
  } catch (const TerrainError& e) {
    EXPECT_CONTAINS(std::string(e.what()), "is a directory");
  }
}

GTEST_TEST(TerrainFileTest, ParseErrorsNameTheGivenFileName) {
  try {
    (void)ParseTerrainJson("{\"stones\": [1e999]}", "inline.json");
    FAIL() << "no exception";
  } catch (const TerrainError& e) {
    EXPECT_EQ(e.file(), "inline.json");
    EXPECT_EQ(e.json_path(), "/stones/0");
    EXPECT_CONTAINS(std::string(e.what()), "inline.json: /stones/0: invalid JSON at byte");
  }
  // Finite but absurd coordinates are rejected too.
  try {
    (void)ParseTerrainJson(
        R"({"stones": [{"name": "a", "polygon": [[0, 0], [1e300, 0], [1, 1]]}]})", "big.json");
    FAIL() << "no exception";
  } catch (const TerrainError& e) {
    EXPECT_EQ(e.json_path(), "/stones/0/polygon/1/0");
    EXPECT_CONTAINS(e.problem(), "coordinate 1e+300 is outside [-1000000.0, 1000000.0] m");
  }
  EXPECT_THROW((void)ParseTerrainJson("", "empty.json"), TerrainError);
  EXPECT_THROW((void)ParseTerrainJson("{} {}", "two.json"), TerrainError);
}

GTEST_TEST(TerrainFileTest, SaveIntoMissingDirectoryLeavesNothing) {
  const fs::path dir = TempDir("missing_dir");
  const std::string path = (dir / "no_such_subdir" / "t.json").string();
  try {
    SaveTerrainFile(DefaultTerrain(), path);
    FAIL() << "no exception";
  } catch (const TerrainError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_CONTAINS(std::string(e.what()), "cannot create a temporary file");
  }
  EXPECT_TRUE(FilesIn(dir).empty());
}

GTEST_TEST(TerrainFileTest, SaveInvalidTerrainKeepsOldFile) {
  const fs::path dir = TempDir("invalid_save");
  const std::string path = (dir / "t.json").string();
  SaveTerrainFile(SymmetricTerrain(), path);
  std::ifstream before_stream(path);
  const std::string before((std::istreambuf_iterator<char>(before_stream)), {});

  Terrain bad = DefaultTerrain();
  bad.start.left = {-5, -5};
  try {
    SaveTerrainFile(bad, path);
    FAIL() << "no exception";
  } catch (const TerrainError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.json_path(), "/start/left");
  }
  std::ifstream after_stream(path);
  const std::string after((std::istreambuf_iterator<char>(after_stream)), {});
  EXPECT_EQ(before, after);
  EXPECT_EQ(FilesIn(dir), std::vector<std::string>{"t.json"});
  EXPECT_THROW((void)TerrainToJson(bad), TerrainError);

  // Overwriting with a valid terrain replaces the contents.
  SaveTerrainFile(DefaultTerrain(), path);
  EXPECT_EQ(LoadTerrainFile(path).stones.size(), DefaultTerrain().stones.size());
  EXPECT_EQ(fs::status(path).permissions() & fs::perms::others_read, fs::perms::others_read);
}

}  // namespace
}  // namespace terrain_io
