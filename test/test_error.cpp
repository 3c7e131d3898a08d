// util/error.h: every error the library throws carries its kind, so that front ends never read
// it from the message.
#include <gtest/gtest.h>

#include <fstream>

#include "scratch.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/pipeline/resource_limits.h"
#include "shapeprint/store/fingerprint_store.h"
#include "shapeprint/util/error.h"
#include "test_support.h"

using namespace shapeprint;

namespace {

template <typename F>
ErrorKind kind_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.kind();
  }
  ADD_FAILURE() << "no shapeprint::Error thrown";
  return ErrorKind::Parameter;
}

}  // namespace

TEST(Error, EachFailureCarriesItsKind) {
  const auto dir = fixtures::scratch_dir();
  const std::string missing = (dir / "missing.off").string();
  EXPECT_EQ(kind_of([&] { read_surface(missing); }), ErrorKind::MissingFile);
  EXPECT_EQ(kind_of([&] { read_fingerprint((dir / "missing.fp").string()); }),
            ErrorKind::MissingFile);
  const std::string garbage = (dir / "garbage.off").string();
  std::ofstream(garbage) << "this is not a mesh\n";
  EXPECT_EQ(kind_of([&] { read_surface(garbage); }), ErrorKind::MalformedInput);
  EXPECT_EQ(kind_of([&] { open_store((dir / "none.db").string()); }), ErrorKind::Store);

  const Surface tetrahedron = make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                                        {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}, "tet");
  ParameterRequest tiny;
  tiny.delta = 1e-5;
  const FingerprintParams params = resolve_parameters(tiny, 1.7);
  EXPECT_EQ(kind_of([&] {
              require_within_limits("tet", estimate_resources(tetrahedron, params), params, {});
            }),
            ErrorKind::Resource);
  ParameterRequest small, large;
  small.base.m = 10;
  large.base.m = 20;
  const Fingerprint a = fingerprint_surface(tetrahedron, resolve_parameters(small, 1.7));
  const Fingerprint b = fingerprint_surface(tetrahedron, resolve_parameters(large, 1.7));
  EXPECT_EQ(kind_of([&] { require_comparable(a, b); }), ErrorKind::Incompatible);
}

TEST(Error, AnInputErrorNamesItsFileFirst) {
  const InputError e("shape.ply", "file is empty", ErrorKind::UnreadableFile);
  EXPECT_STREQ(e.what(), "shape.ply: file is empty");
  EXPECT_EQ(e.file(), "shape.ply");
  EXPECT_EQ(e.kind(), ErrorKind::UnreadableFile);
  EXPECT_STREQ(to_string(ErrorKind::Incompatible), "incompatible fingerprints");
}
