// Shape files: round trip, normalisation, and one test per kind of bad
// input, each checking the file, line and key of the sg::InputError.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "geometry/input_error.hpp"
#include "geometry/shape_io.hpp"

namespace {
namespace fs = std::filesystem;
using sg::geom::Contour;
using sg::geom::Vec2;

// A fresh path in the test temp dir, unique per test.
std::string temp_path(const std::string& suffix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return (fs::path(::testing::TempDir()) /
          (std::string("sg_shape_io_") + info->name() + suffix + ".toml")).string();
}

std::string write_text(const std::string& text) {
  const std::string path = temp_path("");
  std::ofstream(path) << text;
  return path;
}

// Reading `text` must fail with an InputError at (line, key) whose message
// names the file and contains `what`.
void expect_input_error(const std::string& text, long line, const std::string& key,
                        const std::string& what) {
  const std::string path = write_text(text);
  try {
    sg::geom::read_shape_file(path);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const sg::InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), line) << msg;
    EXPECT_EQ(e.key(), key) << msg;
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    if (line > 0) {
      EXPECT_NE(msg.find(":" + std::to_string(line) + ":"), std::string::npos) << msg;
    }
    if (!key.empty()) {
      EXPECT_NE(msg.find(key), std::string::npos) << msg;
    }
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
  fs::remove(path);
}

// A valid file; `vertices_line` replaces line 6.
std::string shape_text(const std::string& vertices_line) {
  return "# test\n"
         "[shape]\n"
         "name = \"t\"\n"
         "units = \"m\"\n"
         "source = \"hand\"\n" +
         vertices_line + "\n";
}

Contour hexagon() {  // irregular, centroid not at the origin
  return {{0.01, 0.0}, {0.02, 0.004}, {0.021, 0.013}, {0.012, 0.02}, {0.003, 0.016}, {0.0, 0.007}};
}
}  // namespace

TEST(ShapeIo, RoundTripKeepsEverything) {
  sg::geom::ShapeFile s;
  s.name = "hex \"quoted\" \\ name";
  s.source = "hand-made\ttest";
  s.seed = 42;
  s.outline = hexagon();
  const std::string path = temp_path("");
  sg::geom::write_shape_file(path, s);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const auto r = sg::geom::read_shape_file(path);
  EXPECT_EQ(r.name, s.name);
  EXPECT_EQ(r.source, s.source);
  EXPECT_EQ(r.seed, 42u);
  // The writer stores the body frame: centroid at the origin.
  const Vec2 g = sg::geom::polygon_props(s.outline).centroid;
  ASSERT_EQ(r.outline.size(), s.outline.size());
  for (std::size_t i = 0; i < r.outline.size(); ++i)
    EXPECT_LT((r.outline[i] - (s.outline[i] - g)).norm(), 1e-15);  // [m]
  const auto d = sg::geom::describe(r.outline);
  EXPECT_EQ(r.descriptors.roundness, d.roundness);
  EXPECT_EQ(r.descriptors.sphericity, d.sphericity);
  EXPECT_NEAR(r.descriptors.area, sg::geom::polygon_props(s.outline).area, 1e-18);  // [m^2]
  // Rewriting in place replaces the file.
  s.name = "second";
  sg::geom::write_shape_file(path, s);
  EXPECT_EQ(sg::geom::read_shape_file(path).name, "second");
  fs::remove(path);
}

TEST(ShapeIo, ClockwiseOffCentreOutlineIsNormalised) {
  const std::string path = write_text(shape_text(
      "vertices = [[1.0, 1.0], [1.0, 3.0], [3.0, 3.0], [3.0, 1.0]]  # clockwise square"));
  const auto s = sg::geom::read_shape_file(path);
  EXPECT_TRUE(sg::geom::is_counterclockwise(s.outline));
  EXPECT_LT(sg::geom::polygon_props(s.outline).centroid.norm(), 1e-15);
  EXPECT_NEAR(s.descriptors.area, 4.0, 1e-14);
  EXPECT_EQ(s.seed, 0u);
  fs::remove(path);
}

TEST(ShapeIo, MissingNameDefaultsToFileStemAndIntegersAreNumbers) {
  const std::string path = write_text("[shape]\nvertices = [[0, 0], [1, 0], [0, 1]]\n");
  const auto s = sg::geom::read_shape_file(path);
  EXPECT_EQ(s.name, fs::path(path).stem().string());
  EXPECT_NEAR(s.descriptors.area, 0.5, 1e-15);
  fs::remove(path);
}

TEST(ShapeIo, MissingFile) {
  const std::string path = temp_path("_does_not_exist");
  try {
    sg::geom::read_shape_file(path);
    ADD_FAILURE();
  } catch (const sg::InputError& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.key(), "");
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
}

TEST(ShapeIo, TomlParseErrorReportsItsLine) {
  expect_input_error("[shape]\nname = \"t\"\nvertices = [[0, 0], [1, 0], [0, 1]\nunits = \"m\"\n", 4, "",
                     "TOML parse error");
  expect_input_error("[shape]\nname = \"unterminated\n", 2, "", "TOML parse error");
}

TEST(ShapeIo, MissingShapeTable) {
  expect_input_error("[descriptors]\nroundness = 0.3\n", 0, "shape", "missing [shape]");
  expect_input_error("shape = 3\n", 1, "shape", "must be a table");
}

TEST(ShapeIo, MissingVertices) {
  expect_input_error("# c\n[shape]\nname = \"t\"\n", 2, "shape.vertices", "missing");
}

TEST(ShapeIo, WrongTypes) {
  expect_input_error("[shape]\nname = 3\nvertices = [[0, 0], [1, 0], [0, 1]]\n", 2, "shape.name",
                     "must be a string");
  expect_input_error(shape_text("vertices = \"square\""), 6, "shape.vertices", "must be an array");
  expect_input_error(shape_text("vertices = [\n  [0.0, 0.0],\n  [1.0, \"a\"],\n  [0.0, 1.0],\n]"), 8,
                     "shape.vertices[1]", "two numbers");
  expect_input_error(shape_text("vertices = [[0.0, 0.0], [1.0, 0.0, 2.0], [0.0, 1.0]]"), 6,
                     "shape.vertices[1]", "two numbers");
  expect_input_error("[shape]\nseed = -4\nvertices = [[0, 0], [1, 0], [0, 1]]\n", 2, "shape.seed",
                     "non-negative integer");
  expect_input_error("[shape]\nunits = \"mm\"\nvertices = [[0, 0], [1, 0], [0, 1]]\n", 2, "shape.units",
                     "must be \"m\"");
  expect_input_error("descriptors = 1\n[shape]\nvertices = [[0, 0], [1, 0], [0, 1]]\n", 1, "descriptors",
                     "must be a table");
}

TEST(ShapeIo, FewerThanThreeVertices) {
  expect_input_error(shape_text("vertices = [[0.0, 0.0], [1.0, 0.0]]"), 6, "shape.vertices",
                     "fewer than 3 vertices");
}

TEST(ShapeIo, NonFiniteValues) {
  expect_input_error(shape_text("vertices = [\n[0.0, 0.0],\n[1.0, 0.0],\n[nan, 1.0],\n]"), 9,
                     "shape.vertices[2]", "non-finite");
  expect_input_error(shape_text("vertices = [[0.0, 0.0], [1.0, -inf], [0.0, 1.0]]"), 6,
                     "shape.vertices[1]", "non-finite");
}

TEST(ShapeIo, SelfIntersectingOutline) {
  expect_input_error(shape_text("vertices = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]  # bow tie"), 6,
                     "shape.vertices", "outline is not simple");
}

TEST(ShapeIo, ZeroArea) {
  expect_input_error(shape_text("vertices = [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]"), 6, "shape.vertices",
                     "zero area");
  expect_input_error(shape_text("vertices = [[0.5, 0.5], [0.5, 0.5], [0.5, 0.5]]"), 6, "shape.vertices",
                     "zero area");
}

TEST(ShapeIo, UnknownKeys) {
  expect_input_error("[shape]\nvertices = [[0, 0], [1, 0], [0, 1]]\ncolour = \"red\"\n", 3, "shape.colour",
                     "unknown key");
  expect_input_error("[shape]\nvertices = [[0, 0], [1, 0], [0, 1]]\n[extra]\nx = 1\n", 3, "extra",
                     "unknown key");
}

TEST(ShapeIo, WriterRejectsInvalidOutline) {
  sg::geom::ShapeFile s;
  s.outline = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  const std::string path = temp_path("");
  EXPECT_THROW(sg::geom::write_shape_file(path, s), std::invalid_argument);
  EXPECT_FALSE(fs::exists(path));
}
