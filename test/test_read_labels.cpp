// Labels files (io/read_labels.h) and shape normalisation (geometry/normalize.h): the collection
// metadata a database is built with.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "scratch.h"
#include "shapeprint/geometry/normalize.h"
#include "shapeprint/io/read_labels.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/util/error.h"
#include "test_support.h"

using namespace shapeprint;

namespace {

std::string labels_file(const std::string& name, const std::string& text) {
  const std::string path = (fixtures::scratch_dir() / name).string();
  std::ofstream(path) << text;
  return path;
}

void expect_error(const std::string& path, const std::string& what) {
  try {
    read_labels(path);
    FAIL() << "no error for " << path;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(ReadLabels, NamesAreFileStemsInEitherColumnOrderAndLineEnding) {
  const auto labels = read_labels(
      labels_file("labels.tsv",
                  "label\tname\textra\r\ncup\tdata/cup_033.off\tx\r\n\r\nfourleg\tdog.ply\t\r\n"));
  ASSERT_EQ(labels.size(), 2u);
  EXPECT_EQ(labels.at("cup_033"), "cup");
  EXPECT_EQ(labels.at("dog"), "fourleg");
}

TEST(ReadLabels, TheSharedLabelsFileCoversItsMeshes) {
  SHAPEPRINT_REQUIRE_DATA(path, "labels.tsv");
  const auto labels = read_labels(path);
  EXPECT_EQ(labels.at("horse_ref"), "horse");
  EXPECT_EQ(labels.at("teddy_162"), "teddy");
  EXPECT_GE(labels.size(), 63u);
}

TEST(ReadLabels, BadFilesAreErrorsNamingFileAndLine) {
  expect_error((fixtures::scratch_dir() / "missing.tsv").string(), "cannot open");
  expect_error(labels_file("empty.tsv", ""), "empty");
  expect_error(labels_file("columns.tsv", "path\tkind\na.off\tcup\n"), "'file' and 'class'");
  expect_error(labels_file("short.tsv", "file\tclass\na.off\tcup\nb.off\n"), "line 3");
  expect_error(labels_file("twice.tsv", "file\tclass\nx/a.off\tcup\ny/a.ply\tvase\n"),
               "labelled both 'cup' and 'vase'");
}

TEST(Normalize, ScalesToUnitDiagonalOrAreaAndRefusesWhatHasNoSize) {
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/cup_033.off");
  const Surface cup = read_surface(path);
  const Surface by_diagonal = normalized(cup, Normalization::Diagonal);
  EXPECT_NEAR(bounding_box_diagonal(by_diagonal), 1.0, 1e-9);
  EXPECT_NEAR(mesh_area(normalized(cup, Normalization::Area)), 1.0, 1e-9);
  EXPECT_EQ(normalized(cup, Normalization::None).vertices, cup.vertices);
  EXPECT_EQ(by_diagonal.triangles, cup.triangles);
  // A pure scale about the origin: directions from the origin are unchanged.
  EXPECT_NEAR(by_diagonal.vertices[5].normalized().dot(cup.vertices[5].normalized()), 1.0, 1e-12);

  Surface cloud = as_oriented_cloud(cup);
  EXPECT_NEAR(bounding_box_diagonal(normalized(cloud, Normalization::Diagonal)), 1.0, 1e-9);
  EXPECT_THROW(normalized(cloud, Normalization::Area), InputError);
  Surface point;
  point.name = "point";
  point.vertices.assign(12, Eigen::Vector3d(1, 2, 3));
  EXPECT_THROW(normalized(point, Normalization::Diagonal), InputError);
  // A flat sheet spans two dimensions, which Qhull's plain mode refuses: it still has a size.
  Surface sheet;
  sheet.name = "sheet";
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) sheet.vertices.emplace_back(i / 9.0, j / 9.0, 0);
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 9; ++j) {
      const int a = 10 * i + j;
      sheet.triangles.emplace_back(a, a + 1, a + 10);
      sheet.triangles.emplace_back(a + 1, a + 11, a + 10);
    }
  const double diagonal = bounding_box_diagonal(sheet);
  EXPECT_GE(diagonal, std::sqrt(2.0) - 1e-6);  // a unit square in some in-plane frame
  EXPECT_LE(diagonal, 2.0 + 1e-6);
  EXPECT_EQ(bounding_box_diagonal(sheet), diagonal);
  EXPECT_NEAR(bounding_box_diagonal(normalized(sheet, Normalization::Diagonal)), 1.0, 1e-6);
  for (const char* name : {"none", "diagonal", "area"})
    EXPECT_EQ(to_string(normalization_from_string(name)), name);
  EXPECT_THROW(normalization_from_string("unit"), std::invalid_argument);
}
