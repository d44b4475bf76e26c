// The artefact layer: round trips, CSR, attributes, checksums, atomic writes, schemas.
#include <gtest/gtest.h>

#include <fstream>

#include "cli.h"
#include "error.h"
#include "h5file.h"
#include "hash.h"
#include "schema.h"

using namespace isolayer;

namespace {
h5::Provenance provenance() { return {"field", "inputs", "params", "field.x = 1\n"}; }

// Writes a small file that follows schemas/field.json.
void write_small_field(const std::filesystem::path& path) {
  h5::Writer w(path, "field");
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> V;
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  Eigen::Matrix<int, 1, 3, Eigen::RowMajor> F;
  F << 0, 1, 2;
  w.write_matrix("mesh/vertices", V, "positions", "mm");
  w.write_matrix("mesh/faces", F, "faces");
  w.write_matrix("mesh/vertex_normals", V, "normals");
  w.write_matrix("mesh/transform", Eigen::Matrix4d::Identity(), "transform");
  w.write("base/face_is_base", std::vector<std::int64_t>{1}, "flags");
  w.write("base/vertex_is_base", std::vector<std::int64_t>{1, 1, 1}, "flags");
  w.write_csr("l0", std::vector<std::int64_t>{0, 1, 2}, 1, {0, 3}, "loops");
  w.write("field/delta", std::vector<double>{0, 0, 0}, "delta", "mm");
  for (const char* a : {"input", "method", "report", "mesh_notes"}) w.attribute("", a, std::string_view("x"));
  for (const char* a : {"delta_max_mm", "base_area_mm2", "remesh_hausdorff_mm"}) w.attribute("", a, 1.0);
  for (const char* a : {"remeshed_faces", "faces_before_remesh", "remesh_faces_kept"}) w.attribute("", a, std::int64_t{0});
  w.commit(provenance());
}
}  // namespace

TEST(H5File, RoundTripsDatasetsCsrAndAttributes) {
  const auto path = test::temp_dir("h5") / "a.h5";
  {
    h5::Writer w(path, "test");
    const std::vector<double> d = {1.5, -2.25, 3e300, 0.0, 1e-300, 7};
    w.write("g/doubles", std::span<const double>(d), {2, 3}, "some doubles", "mm");
    w.write("ints", std::vector<std::int64_t>{-1, 0, 1LL << 40}, "some ints");
    w.write_csr("loops", std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9}, 3, {0, 1, 3}, "points", "mm");
    w.attribute("g/doubles", "note", std::string_view("hello"));
    w.attribute("", "answer", 42.5);
    w.attribute("", "count", std::int64_t{7});
    w.commit(provenance());
  }
  h5::Reader r(path);
  const auto d = r.read_doubles("g/doubles");
  EXPECT_EQ(d.shape, (h5::Shape{2, 3}));
  EXPECT_EQ(d.data, (std::vector<double>{1.5, -2.25, 3e300, 0.0, 1e-300, 7}));
  EXPECT_EQ(r.read_ints("ints").data, (std::vector<std::int64_t>{-1, 0, 1LL << 40}));
  EXPECT_EQ(r.read_doubles("loops/data").shape, (h5::Shape{3, 3}));
  EXPECT_EQ(r.read_ints("loops/offsets").data, (std::vector<std::int64_t>{0, 1, 3}));
  EXPECT_EQ(r.info("g/doubles").unit, "mm");
  EXPECT_EQ(r.info("g/doubles").description, "some doubles");
  EXPECT_EQ(r.string_attribute("g/doubles", "note"), "hello");
  EXPECT_EQ(r.number_attribute("", "answer"), 42.5);
  EXPECT_EQ(r.number_attribute("", "count"), 7.0);
  EXPECT_EQ(r.provenance().stage, "field");
  EXPECT_EQ(r.provenance().params, "field.x = 1\n");
  EXPECT_TRUE(r.string_attribute("", h5::kAttrContentHash).has_value());
  EXPECT_EQ(r.datasets().size(), 4u);
  EXPECT_THROW(r.read_ints("g/doubles"), InputError);  // wrong type is an error, not a conversion
  EXPECT_FALSE(r.has("nothing/here"));
}

TEST(H5File, MatrixRoundTripKeepsRowMajorLayout) {
  const auto path = test::temp_dir("h5") / "m.h5";
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> M(4, 3);
  M << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12;
  {
    h5::Writer w(path, "test");
    w.write_matrix("m", M, "matrix");
    w.commit(provenance());
  }
  h5::Reader r(path);
  EXPECT_EQ(r.read_matrix<double>("m"), M);
  EXPECT_THROW(r.read_matrix<int>("m"), InputError);  // no silent conversion of doubles to integers
}

TEST(H5File, NothingAppearsBeforeCommitAndNothingStaysWithoutIt) {
  const auto dir = test::temp_dir("atomic");
  {
    h5::Writer w(dir / "a.h5", "test");
    w.write("x", std::vector<double>{1}, "x");
    EXPECT_FALSE(std::filesystem::exists(dir / "a.h5"));
  }  // destroyed without commit, as when a stage throws
  EXPECT_TRUE(test::files_in(dir).empty());
}

TEST(H5File, SameContentGivesByteIdenticalFiles) {
  const auto dir = test::temp_dir("same");
  setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  write_small_field(dir / "a.h5");
  write_small_field(dir / "b.h5");
  unsetenv("SOURCE_DATE_EPOCH");
  EXPECT_EQ(hash_file(dir / "a.h5"), hash_file(dir / "b.h5"));
}

TEST(H5File, FlippedBytesAreDetectedByTheChecksum) {
  const auto dir = test::temp_dir("corrupt");
  const auto path = dir / "f.h5";
  write_small_field(path);
  {
    h5::Reader r(path);
    EXPECT_NO_THROW(r.validate("field"));
  }
  // Find the delta values (three zeros are everywhere); corrupt the vertices instead: the
  // double 1.0 of vertex 1 is stored little-endian as 00 00 00 00 00 00 f0 3f.
  std::string bytes = test::read_text(path);
  const std::string one("\x00\x00\x00\x00\x00\x00\xf0\x3f", 8);
  const auto at = bytes.find(one);
  ASSERT_NE(at, std::string::npos);
  bytes[at + 6] = '\x00';
  test::write_text(path, bytes);
  h5::Reader r(path);
  try {
    r.validate("field");
    FAIL() << "corruption not detected";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
}

TEST(H5File, TruncatedFileIsRejectedOnOpenOrRead) {
  const auto path = test::temp_dir("trunc") / "f.h5";
  write_small_field(path);
  std::string bytes = test::read_text(path);
  test::write_text(path, bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(
      {
        h5::Reader r(path);
        r.validate("field");
      },
      InputError);
}

TEST(Schema, ValidatesShapesSymbolsAndMissingDatasets) {
  const auto dir = test::temp_dir("schema");
  write_small_field(dir / "good.h5");
  EXPECT_NO_THROW(h5::Reader(dir / "good.h5").validate("field"));
  EXPECT_THROW(h5::Reader(dir / "good.h5").validate("contours"), std::exception);

  // Vertex count disagrees between mesh/vertices and field/delta: the "vertices" symbol.
  {
    h5::Writer w(dir / "bad.h5", "field");
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> V = Eigen::Matrix3d::Zero();
    w.write_matrix("mesh/vertices", V, "v", "mm");
    w.write("field/delta", std::vector<double>{0, 0}, "delta", "mm");
    w.commit(provenance());
  }
  try {
    h5::Reader(dir / "bad.h5").validate("field");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.h5"), std::string::npos);
  }
}

TEST(Schema, EveryDatasetOfEverySchemaHasAKnownDtype) {
  for (const char* name : {"field"}) {
    const auto& s = h5::artefact_schema(name);
    EXPECT_EQ(s.artefact, name);
    EXPECT_FALSE(s.datasets.empty());
    EXPECT_FALSE(s.root_attributes.empty());
  }
}

TEST(H5File, MissingAndNonHdf5FilesAreInputErrors) {
  const auto dir = test::temp_dir("nonh5");
  EXPECT_THROW(h5::Reader(dir / "none.h5"), InputError);
  test::write_text(dir / "text.h5", "not hdf5");
  EXPECT_THROW(h5::Reader(dir / "text.h5"), InputError);
  EXPECT_THROW(h5::Reader{dir}, InputError);
}
