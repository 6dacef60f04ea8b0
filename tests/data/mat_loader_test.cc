// The data contract for MATLAB .mat input: files written here with libmatio's own API (v5, and
// v7.3 where matio was built with HDF5), in the layout of the seed report's valve data
// (a struct data1 with fields SpoolPOS, QA, ...).

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <matio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "ident/core/input_error.h"
#include "ident/data/experiment.h"
#include "tests/data/temp_files.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;
using testing_data::temp_dir;
using testing_data::write_temp;

struct Field {
  std::string name;
  std::vector<double> values;
};

matvar_t* vector_var(const Field& f) {
  size_t dims[2] = {f.values.size(), 1};
  // matio copies the data (no MAT_F_DONT_COPY_DATA).
  return Mat_VarCreate(f.name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                       const_cast<double*>(f.values.data()), 0);
}

/// Writes structs (name -> fields) and top-level vectors; returns false if matio cannot create `version`.
bool write_mat(const std::string& path, mat_ft version, const std::vector<std::pair<std::string, std::vector<Field>>>& structs,
               const std::vector<Field>& vectors = {}) {
  std::filesystem::remove(path);
  mat_t* file = Mat_CreateVer(path.c_str(), nullptr, version);
  if (file == nullptr) return false;
  for (const auto& [name, fields] : structs) {
    std::vector<const char*> names;
    for (const auto& f : fields) names.push_back(f.name.c_str());
    size_t dims[2] = {1, 1};
    matvar_t* s = Mat_VarCreateStruct(name.c_str(), 2, dims, names.data(), static_cast<unsigned>(names.size()));
    for (const auto& f : fields) Mat_VarSetStructFieldByName(s, f.name.c_str(), 0, vector_var(f));
    EXPECT_EQ(Mat_VarWrite(file, s, MAT_COMPRESSION_NONE), 0);
    Mat_VarFree(s);
  }
  for (const auto& f : vectors) {
    matvar_t* v = vector_var(f);
    EXPECT_EQ(Mat_VarWrite(file, v, MAT_COMPRESSION_NONE), 0);
    Mat_VarFree(v);
  }
  Mat_Close(file);
  return true;
}

std::vector<Field> valve_fields(std::size_t n) {
  Field t{"t", {}}, spool{"SpoolPOS", {}}, qa{"QA", {}};
  for (std::size_t i = 0; i < n; ++i) {
    t.values.push_back(0.001 * static_cast<double>(i));
    spool.values.push_back(-1.0 + 2.0 * static_cast<double>(i) / static_cast<double>(n - 1));
    qa.values.push_back(30.0 * spool.values.back());  // l/min
  }
  return {t, spool, qa};
}

/// The bytes of a file written by write_mat, to be edited into a corrupt header.
std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void rewrite(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

std::string message_of(const std::string& path, const LoadOptions& options = {}) {
  try {
    load_experiment(path, options);
  } catch (const InputError& error) {
    return error.what();
  }
  return "<no error>";
}

void expect_valve_struct_loads(const std::string& path) {
  const std::string sidecar = std::filesystem::path(path).replace_extension(".json").string();
  write_temp(std::filesystem::path(sidecar).filename().string(),
             R"({"description": "valve flow sweep", "units": {"QA": "l/min"}, "columns": {"SpoolPOS": "x", "QA": "qA"}})");
  const Experiment e = load_experiment(path);
  ASSERT_EQ(e.size(), 101u);
  EXPECT_TRUE(e.uniform_sampling);
  EXPECT_NEAR(e.sample_period, 0.001, 1e-15);
  EXPECT_EQ(e.description, "valve flow sweep");
  EXPECT_EQ(e.header_line, 0);
  const Signal* x = e.find("x");
  ASSERT_NE(x, nullptr);
  EXPECT_EQ(x->source_column, "data1.SpoolPOS");
  EXPECT_EQ(x->values.front(), -1.0);
  EXPECT_EQ(x->values.back(), 1.0);
  const Signal* q = e.find("qA");
  ASSERT_NE(q, nullptr);
  EXPECT_EQ(q->file_unit, "l/min");
  EXPECT_NEAR(q->values.back(), 30.0 / 60000.0, 1e-18);  // 30 l/min = 5e-4 m^3/s, factor exact to 1 ulp
  EXPECT_EQ(e.time_column, "t");
}

TEST(MatLoader, Version5StructLikeTheReportsValveData) {
  const std::string path = (temp_dir() / "valve_v5.mat").string();
  ASSERT_TRUE(write_mat(path, MAT_FT_MAT5, {{"data1", valve_fields(101)}}));
  expect_valve_struct_loads(path);
}

TEST(MatLoader, AStructWithoutNumericVectorsSaysWhatItHoldsAndHowToSaveIt) {
  // data1 = struct('signals', struct('x', [1 2 3]), 'name', 'run1'): a nested struct and a string,
  // a layout hydroid does not read.
  const std::string path = (temp_dir() / "nested_v5.mat").string();
  std::filesystem::remove(path);
  mat_t* file = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  ASSERT_NE(file, nullptr);
  size_t one[2] = {1, 1};
  const char* outer_names[] = {"signals", "name"};
  const char* inner_names[] = {"x"};
  matvar_t* outer = Mat_VarCreateStruct("data1", 2, one, outer_names, 2);
  matvar_t* inner = Mat_VarCreateStruct("signals", 2, one, inner_names, 1);
  Mat_VarSetStructFieldByName(inner, "x", 0, vector_var({"x", {1.0, 2.0, 3.0}}));
  Mat_VarSetStructFieldByName(outer, "signals", 0, inner);
  char text[] = "run1";
  size_t text_dims[2] = {1, 4};
  Mat_VarSetStructFieldByName(outer, "name", 0, Mat_VarCreate("name", MAT_C_CHAR, MAT_T_UINT8, 2, text_dims, text, 0));
  ASSERT_EQ(Mat_VarWrite(file, outer, MAT_COMPRESSION_NONE), 0);
  Mat_VarFree(outer);
  Mat_Close(file);
  const std::string message = message_of(path);
  EXPECT_THAT(message, HasSubstr("nested_v5.mat: no numeric vectors found in struct 'data1'; found: data1.signals "
                                 "(struct 1x1), data1.name (char 1x4). This layout is not supported: hydroid reads a "
                                 "1x1 struct whose fields are real numeric vectors"));
  EXPECT_THAT(message, HasSubstr("save('flat.mat', '-struct', 's', '-v7')"));
}

TEST(MatLoader, Version73ViaHdf5) {
  const std::string path = (temp_dir() / "valve_v73.mat").string();
  if (!write_mat(path, MAT_FT_MAT73, {{"data1", valve_fields(101)}})) {
    GTEST_SKIP() << "this libmatio was built without HDF5 (Mat_CreateVer(MAT_FT_MAT73) returned NULL)";
  }
  expect_valve_struct_loads(path);
}

TEST(MatLoader, TopLevelVectorsWithTimeNamedTime) {
  const std::string path = (temp_dir() / "vectors.mat").string();
  ASSERT_TRUE(write_mat(path, MAT_FT_MAT5, {},
                        {{"time", {0.0, 0.5, 1.0}}, {"pA", {1e5, 2e5, 3e5}}, {"theta_deg", {0.0, 90.0, 180.0}}}));
  LoadOptions options;
  options.column_map["theta_deg"] = "theta";
  options.units["theta_deg"] = "deg";
  const Experiment e = load_experiment(path, options);
  EXPECT_EQ(e.time_column, "time");
  EXPECT_EQ(e.time[2], 1.0);
  EXPECT_EQ(e.find("pA")->values[1], 2e5);
  EXPECT_NEAR(e.find("theta")->values[2], std::acos(-1.0), 1e-15);
}

TEST(MatLoader, SeveralStructsNeedMatVariable) {
  const std::string path = (temp_dir() / "two_structs.mat").string();
  ASSERT_TRUE(write_mat(path, MAT_FT_MAT5, {{"data1", valve_fields(11)}, {"data2", valve_fields(21)}}));
  const std::string message = message_of(path);
  EXPECT_THAT(message, HasSubstr("two_structs.mat: the file holds several struct variables (data1, data2)"));
  EXPECT_THAT(message, HasSubstr("--mat-variable"));
  LoadOptions options;
  options.mat_variable = "data2";
  EXPECT_EQ(load_experiment(path, options).size(), 21u);
  options.mat_variable = "data9";
  EXPECT_THAT(message_of(path, options), HasSubstr("two_structs.mat: no variable 'data9'"));
}

TEST(MatLoader, InspectCommandReadsAChosenStruct) {
  const std::string path = (temp_dir() / "inspect_two.mat").string();
  ASSERT_TRUE(write_mat(path, MAT_FT_MAT5, {{"data1", valve_fields(11)}, {"data2", valve_fields(21)}}));
  const std::string command = std::string(HYDROID_BINARY) + " inspect " + path +
                              " --mat-variable data2 --map SpoolPOS=x --unit QA=l/min 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
  EXPECT_EQ(pclose(pipe), 0) << output;
  EXPECT_THAT(output, HasSubstr("samples:     21"));
  EXPECT_THAT(output, HasSubstr("x     data2.SpoolPOS  1"));
  EXPECT_THAT(output, HasSubstr("QA    data2.QA        l/min -> m^3/s  -0.0005       0.0005"));
}

TEST(MatLoader, BadContentsAreNamedByFieldAndElement) {
  const std::string unequal = (temp_dir() / "unequal.mat").string();
  ASSERT_TRUE(write_mat(unequal, MAT_FT_MAT5, {{"data1", {{"t", {0, 1, 2}}, {"QA", {1, 2}}}}}));
  EXPECT_THAT(message_of(unequal), HasSubstr("unequal.mat: data1.QA: 2 elements, expected 3 (as data1.t)"));

  const std::string no_time = (temp_dir() / "no_time.mat").string();
  ASSERT_TRUE(write_mat(no_time, MAT_FT_MAT5, {{"data1", {{"SpoolPOS", {0, 1}}, {"QA", {1, 2}}}}}));
  EXPECT_THAT(message_of(no_time), HasSubstr("no_time.mat: no time vector: expected a field or variable named 't' or 'time'"));

  const std::string nan = (temp_dir() / "nan.mat").string();
  ASSERT_TRUE(write_mat(nan, MAT_FT_MAT5, {{"data1", {{"t", {0, 1, 2}}, {"QA", {1, std::nan(""), 2}}}}}));
  EXPECT_THAT(message_of(nan), HasSubstr("nan.mat: data1.QA(2): non-finite value"));

  const std::string backwards = (temp_dir() / "backwards.mat").string();
  ASSERT_TRUE(write_mat(backwards, MAT_FT_MAT5, {{"data1", {{"t", {0, 2, 1}}, {"QA", {1, 2, 3}}}}}));
  EXPECT_THAT(message_of(backwards),
              HasSubstr("backwards.mat: time not strictly increasing (element 3 of data1.t): t = 1 s after t = 2 s"));

  const std::string not_mat = write_temp("not_really.mat", "t,u\n0,1\n");
  EXPECT_THAT(message_of(not_mat), HasSubstr("not_really.mat: not a MATLAB .mat file"));
  EXPECT_THAT(message_of((temp_dir() / "absent.mat").string()), HasSubstr("absent.mat: cannot open data file"));
}

TEST(MatLoader, AStructDeclaringMoreFieldsThanTheFileCanHoldIsRefusedAtOnce) {
  // Found by fuzz/mat_reader_fuzz.cc: libmatio counts a struct's fields from the size its header
  // gives the field-name block (size / name length), not from the fields stored, so an 848-byte
  // file declared 68 million and the reader spent minutes describing fields that were not there.
  // Here the valve struct's name block is made to claim 1 MiB (tens of thousands of fields).
  const std::string path = (temp_dir() / "field_count_claim.mat").string();
  std::filesystem::remove(path);
  ASSERT_TRUE(write_mat(path, MAT_FT_MAT5, {{"data1", valve_fields(11)}}));
  std::string bytes = file_bytes(path);
  // MAT v5 struct: the field-name length is a small int32 element (tag 05 00 04 00, then the
  // value), followed by the names as an int8 element (type 01 00 00 00, then its size in bytes).
  const std::string name_length_tag("\x05\x00\x04\x00", 4);
  const std::size_t at = bytes.find(name_length_tag, 128);
  ASSERT_NE(at, std::string::npos);
  ASSERT_EQ(bytes.substr(at + 8, 4), std::string("\x01\x00\x00\x00", 4));
  const std::string one_mebibyte("\x00\x00\x10\x00", 4);  // little-endian 0x00100000
  bytes.replace(at + 12, 4, one_mebibyte);
  rewrite(path, bytes);
  // Refused from the file's own tags before libmatio reads the header (ident/data/mat_v5_claims.h).
  EXPECT_THAT(message_of(path), HasSubstr("field_count_claim.mat: struct 'data1' declares a field-name block of "
                                          "1048576 bytes (65536 fields), more than the "));
}

TEST(MatLoader, FieldNameBlocksClaimingMillionsOfFieldsAreRefusedBeforeLibmatioAllocatesThem) {
  // Found by fuzz/mat_reader_fuzz.cc, kept as found: libmatio's Mat_VarReadNextInfo allocates one
  // matvar per field a struct header declares, before hydroid could look at the count. The
  // uncompressed 431-byte file cost 5.5 s and 1.3 GB before it was refused; the compressed 622-byte
  // one (the declaration inside its deflate stream) more than 60 s and 12 GB (killed).
  const std::string cases = std::string(HYDROID_SOURCE_DIR) + "/tests/data/mat_fuzz_cases/";
  EXPECT_THAT(message_of(cases + "struct_field_names_claim_uncompressed.mat"),
              HasSubstr("struct_field_names_claim_uncompressed.mat: struct 'data1' declares a field-name block of "
                        "1280590157 bytes (128059015 fields), more than the 239 bytes left in its variable: the file "
                        "is corrupt"));
  EXPECT_THAT(message_of(cases + "struct_field_names_claim_compressed.mat"),
              HasSubstr("struct_field_names_claim_compressed.mat: struct 'data1' declares a field-name block of "
                        "673720360 bytes (67372036 fields), more than the 9 bytes left in its variable: the file "
                        "is corrupt"));
}

TEST(MatLoader, CompressedStructsWithNestedStructsAndCellsPassTheHeaderCheck) {
  // The claim check walks every level (fields, cells, nested structs) of compressed and plain
  // variables; files libmatio writes must pass it and load as before.
  for (const matio_compression compression : {MAT_COMPRESSION_NONE, MAT_COMPRESSION_ZLIB}) {
    const std::string path = (temp_dir() / ("nested_cells_" + std::to_string(compression) + ".mat")).string();
    std::filesystem::remove(path);
    mat_t* file = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
    ASSERT_NE(file, nullptr);
    size_t one[2] = {1, 1};
    size_t two[2] = {1, 2};
    const char* names[] = {"t", "QA", "notes", "meta"};
    const char* meta_names[] = {"rig"};
    matvar_t* data = Mat_VarCreateStruct("data1", 2, one, names, 4);
    const auto fields = valve_fields(101);
    Mat_VarSetStructFieldByName(data, "t", 0, vector_var(fields[0]));
    Mat_VarSetStructFieldByName(data, "QA", 0, vector_var(fields[2]));
    matvar_t* notes = Mat_VarCreate("notes", MAT_C_CELL, MAT_T_CELL, 2, two, nullptr, 0);
    Mat_VarSetCell(notes, 0, vector_var({"", {1.0, 2.0}}));
    Mat_VarSetCell(notes, 1, vector_var({"", {3.0}}));
    Mat_VarSetStructFieldByName(data, "notes", 0, notes);
    matvar_t* meta = Mat_VarCreateStruct("meta", 2, one, meta_names, 1);
    Mat_VarSetStructFieldByName(meta, "rig", 0, vector_var({"rig", {7.0}}));
    Mat_VarSetStructFieldByName(data, "meta", 0, meta);
    ASSERT_EQ(Mat_VarWrite(file, data, compression), 0);
    Mat_VarFree(data);
    Mat_Close(file);
    const Experiment e = load_experiment(path);
    EXPECT_EQ(e.size(), 101u) << path;
    ASSERT_NE(e.find("QA"), nullptr) << path;
    EXPECT_EQ(e.find("QA")->values.back(), 30.0) << path;
  }
}

TEST(MatLoader, AVectorDeclaringMoreDataThanTheFileCanHoldIsRefusedBeforeItIsRead) {
  // Found by fuzz/mat_reader_fuzz.cc: a 483-byte file whose header declared a vector of gigabytes
  // made `hydroid inspect` take 60 s and 5.4 GB (libmatio allocates what the header says). Here
  // the time vector's first dimension is made 1 000 000 (7.63 MiB of doubles) in a file of a few
  // hundred bytes; deflate expands at most 1032-fold, so no .mat file of that size holds it.
  const std::string path = (temp_dir() / "dims_claim.mat").string();
  std::filesystem::remove(path);
  ASSERT_TRUE(write_mat(path, MAT_FT_MAT5, {}, {{"time", {0.0, 0.1, 0.2}}, {"u", {1.0, 2.0, 3.0}}}));
  std::string bytes = file_bytes(path);
  // MAT v5 array: the dimensions are an int32 element (type 05 00 00 00, size 08 00 00 00), then
  // rows and columns, little-endian.
  const std::string dims_tag("\x05\x00\x00\x00\x08\x00\x00\x00", 8);
  const std::size_t at = bytes.find(dims_tag, 128);
  ASSERT_NE(at, std::string::npos);
  ASSERT_EQ(bytes.substr(at + 8, 4), std::string("\x03\x00\x00\x00", 4));  // 3 rows
  bytes.replace(at + 8, 4, std::string("\x40\x42\x0f\x00", 4));             // 1 000 000 rows
  rewrite(path, bytes);
  EXPECT_THAT(message_of(path), HasSubstr("dims_claim.mat: time: declares a 1000000x1 array (7.63 MiB), more than "
                                          "a file of " + std::to_string(bytes.size()) +
                                          " bytes can hold: the file is corrupt"));
  // Found by fuzz/mat_reader_fuzz.cc (UndefinedBehaviorSanitizer): 4294967295 x 4294967295 doubles
  // are 2^67 bytes, beyond any integer size; the message converted the claim to one (undefined
  // behaviour) and said "0 bytes". It is given in GiB from the double now.
  bytes.replace(at + 8, 8, std::string("\xff\xff\xff\xff\xff\xff\xff\xff", 8));
  rewrite(path, bytes);
  EXPECT_THAT(message_of(path), HasSubstr("dims_claim.mat: time: declares a 4294967295x4294967295 array (1.37e+11 "
                                          "GiB), more than a file of " + std::to_string(bytes.size()) +
                                          " bytes can hold: the file is corrupt"));
}

TEST(MatLoader, AStructWithoutDimensionsIsRefusedNotIndexed) {
  // Found by fuzz/mat_reader_fuzz.cc (the file, 297 bytes, is kept as it was found): a struct whose
  // header has no dimensions (rank 0). The empty product counted it as 1x1 and libmatio was asked
  // for fields it never read: a segmentation fault in Mat_VarGetStructFieldByIndex.
  const std::string path = std::string(HYDROID_SOURCE_DIR) + "/tests/data/mat_fuzz_cases/struct_without_dimensions.mat";
  // Its dimensions are a small data element declaring 42 bytes (at most 4 fit): refused from the
  // tags now, before libmatio reads them (ident/data/mat_v5_claims.h).
  EXPECT_THAT(message_of(path), HasSubstr("struct_without_dimensions.mat: the variable at byte 128: its dimensions "
                                          "element is a small data element declaring 42 bytes, more than the 4 it "
                                          "can hold: the file is corrupt"));
}

TEST(MatLoader, AFieldNameBlockInASmallElementIsRefusedNotReadPastTheFile) {
  // Found by fuzz/mat_reader_fuzz.cc (the file, 413 bytes, is kept as it was found): the struct's
  // field-name block is a small data element (type and size in one word) declaring 256 bytes. The
  // claim check read the names from its data word on, 2 bytes past the end of the file's buffer
  // (AddressSanitizer: heap-buffer-overflow in mat_v5_claims.cc); a Release build read what lay
  // beyond and went on to libmatio's "could not read its fields".
  const std::string path =
      std::string(HYDROID_SOURCE_DIR) + "/tests/data/mat_fuzz_cases/field_names_small_element.mat";
  EXPECT_THAT(message_of(path), HasSubstr("field_names_small_element.mat: struct 'data1': its field-name block is a "
                                          "small data element declaring 256 bytes, more than the 4 it can hold: "
                                          "the file is corrupt"));
}

TEST(MatLoader, AStructWhoseDimensionsOverflowADoubleIsCheckedWithoutUndefinedBehaviour) {
  // Found by fuzz/mat_reader_fuzz.cc (UndefinedBehaviorSanitizer; 1018 bytes, kept as found): a
  // struct whose dimensions multiply past the largest double and that declares no fields. The claim
  // check's element count became inf x 0 = NaN and was converted to an integer (undefined
  // behaviour, seen only under the sanitizers). The count is NaN-free now; the file itself is
  // refused before it since its dimensions element is not miINT32 (the next finding's check).
  const std::string path =
      std::string(HYDROID_SOURCE_DIR) + "/tests/data/mat_fuzz_cases/struct_dimensions_overflow.mat";
  EXPECT_THAT(message_of(path), HasSubstr("struct_dimensions_overflow.mat: the variable at byte 128: its dimensions "
                                          "element has data type 4096, not miINT32 (5): the file is corrupt"));
}

TEST(MatLoader, AnArrayFlagsElementOfAnotherSizeThanEightBytesIsRefused) {
  // Found by fuzz/mat_reader_fuzz.cc (out of memory; 521 bytes, kept as found): the struct's
  // array-flags element declares 24 bytes. libmatio reads two words of flags and the dimensions'
  // tag right after them (dimensions 1 x 536870913 here, and callocs 16 GiB of field pointers);
  // the claim check followed the declared size and checked other dimensions.
  const std::string path =
      std::string(HYDROID_SOURCE_DIR) + "/tests/data/mat_fuzz_cases/array_flags_declaring_24_bytes.mat";
  EXPECT_THAT(message_of(path), HasSubstr("array_flags_declaring_24_bytes.mat: the variable at byte 128: its "
                                          "array-flags element declares 24 bytes, not the 8 of the format: the "
                                          "file is corrupt"));
}

TEST(MatLoader, DimensionsOfAnotherTypeThanInt32AreRefused) {
  // Found by fuzz/mat_reader_fuzz.cc (out of memory; 251 bytes, kept as found): a struct whose
  // dimensions element has data type 1280 instead of miINT32. libmatio read its dimensions its own
  // way and allocated and filled 4 GB (3.7 s and 4.2 GB resident for `hydroid inspect`, Release).
  const std::string path = std::string(HYDROID_SOURCE_DIR) + "/tests/data/mat_fuzz_cases/dimensions_of_type_1280.mat";
  EXPECT_THAT(message_of(path), HasSubstr("dimensions_of_type_1280.mat: the variable at byte 128: its dimensions "
                                          "element has data type 1280, not miINT32 (5): the file is corrupt"));
}

TEST(MatLoader, Version4VectorsLoadAndHeadersClaimingMoreThanTheFileAreRefusedBeforeLibmatioReadsThem) {
  // v4 (no level-5 header; libmatio reads a variable header of five int32 and allocates the name it
  // declares): files libmatio writes, little- and big-endian, still load.
  const std::string path = (temp_dir() / "vectors_v4.mat").string();
  const std::vector<Field> vectors{{"time", {0.0, 0.5, 1.0}}, {"pA", {1e5, 2e5, 3e5}}};
  ASSERT_TRUE(write_mat(path, MAT_FT_MAT4, {}, vectors));
  Experiment e = load_experiment(path);
  EXPECT_EQ(e.time[2], 1.0);
  EXPECT_EQ(e.find("pA")->values[1], 2e5);
  // The same file big-endian (M = 1: every int32 and double byte-swapped).
  std::string bytes = file_bytes(path);
  auto swap_words = [&](std::size_t at, std::size_t count, std::size_t width) {
    for (std::size_t k = 0; k < count; ++k) std::reverse(bytes.begin() + at + k * width, bytes.begin() + at + (k + 1) * width);
  };
  std::size_t at = 0;
  for (const Field& f : vectors) {
    const std::size_t name = f.name.size() + 1;
    bytes[at] = static_cast<char>(1000 % 256);  // MOPT 1000: big-endian doubles, full matrix
    bytes[at + 1] = static_cast<char>(1000 / 256);
    swap_words(at, 5, 4);
    swap_words(at + 20 + name, f.values.size(), 8);
    at += 20 + name + 8 * f.values.size();
  }
  const std::string big = (temp_dir() / "vectors_v4_big_endian.mat").string();
  rewrite(big, bytes);
  e = load_experiment(big);
  EXPECT_EQ(e.find("pA")->values[2], 3e5);

  // Found by fuzz/mat_reader_fuzz.cc (317 bytes, kept as found): text where the header should be,
  // read as v4 with a name of 1.7e9 bytes; libmatio allocated it (3.7 s, 1.6 GB) before refusing.
  const std::string found = std::string(HYDROID_SOURCE_DIR) + "/tests/data/mat_fuzz_cases/v4_name_claim.mat";
  EXPECT_THAT(message_of(found), HasSubstr("v4_name_claim.mat: the v4 variable at byte 0 declares a name of 1667580960 "
                                           "bytes, more than the 297 left in the file: the file is corrupt"));
  // A data claim: pA's 3 x 1 doubles declared 3 x 100000000.
  bytes = file_bytes(path);
  const std::size_t second = 20 + 5 + 24;  // "time": header, name with its NUL, 3 doubles
  const std::int32_t columns = 100000000;
  std::memcpy(&bytes[second + 8], &columns, 4);
  rewrite(path, bytes);
  EXPECT_THAT(message_of(path), HasSubstr("vectors_v4.mat: the v4 variable at byte 49 declares 3 x 100000000 elements "
                                          "of 8 bytes, more than the 24 bytes left in the file: the file is corrupt"));
}

}  // namespace
}  // namespace hydroid
