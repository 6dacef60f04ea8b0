// Writes the .mat harness's seed corpus into the folder given as the only argument (the repository
// holds no .mat file): with libmatio, the library the reader uses, the layouts the reader accepts
// (docs/data.md): a v5 struct of vectors (the reports' data1.SpoolPOS form), v5 top-level vectors
// with time named `time`, a compressed v5 struct, and v7.3 (HDF5) when this libmatio has it.
#include <matio.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace {

using Fields = std::vector<std::pair<std::string, std::vector<double>>>;

matvar_t* vector_variable(const std::string& name, std::vector<double>& values) {
  std::size_t dims[2] = {values.size(), 1};
  return Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, values.data(), MAT_F_DONT_COPY_DATA);
}

// A struct variable `struct_name` holding `fields`, or (struct_name empty) each field as a variable.
bool write_seed(const std::string& path, mat_ft version, matio_compression compression,
                const std::string& struct_name, Fields fields) {
  mat_t* file = Mat_CreateVer(path.c_str(), nullptr, version);
  if (file == nullptr) return false;
  bool ok = true;
  if (struct_name.empty()) {
    for (auto& [name, values] : fields) {
      matvar_t* v = vector_variable(name, values);
      ok = ok && Mat_VarWrite(file, v, compression) == 0;
      Mat_VarFree(v);
    }
  } else {
    std::vector<const char*> names;
    for (const auto& field : fields) names.push_back(field.first.c_str());
    std::size_t one[2] = {1, 1};
    matvar_t* s = Mat_VarCreateStruct(struct_name.c_str(), 2, one, names.data(), static_cast<unsigned>(names.size()));
    for (auto& [name, values] : fields) Mat_VarSetStructFieldByName(s, name.c_str(), 0, vector_variable(name, values));
    ok = Mat_VarWrite(file, s, compression) == 0;
    Mat_VarFree(s);
  }
  Mat_Close(file);
  return ok;
}

Fields valve_fields(const std::string& time_name) {
  Fields fields = {{time_name, {}}, {"SpoolPOS", {}}, {"QA", {}}, {"pS", {}}};
  for (int i = 0; i < 16; ++i) {
    const double t = 1e-3 * i;
    fields[0].second.push_back(t);
    fields[1].second.push_back(std::sin(2.0 * M_PI * 20.0 * t));
    fields[2].second.push_back(1e-4 * std::sin(2.0 * M_PI * 20.0 * t));
    fields[3].second.push_back(1e7);
  }
  return fields;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s FOLDER\n", argv[0]);
    return 2;
  }
  const std::string folder = argv[1];
  bool ok = write_seed(folder + "/struct_v5.mat", MAT_FT_MAT5, MAT_COMPRESSION_NONE, "data1", valve_fields("t"));
  ok = write_seed(folder + "/vectors_v5.mat", MAT_FT_MAT5, MAT_COMPRESSION_NONE, "", valve_fields("time")) && ok;
  ok = write_seed(folder + "/struct_v5_compressed.mat", MAT_FT_MAT5, MAT_COMPRESSION_ZLIB, "data1", valve_fields("t")) && ok;
  // v7.3 needs libmatio with HDF5; without it Mat_CreateVer fails and the seed is left out.
  write_seed(folder + "/struct_v73.mat", MAT_FT_MAT73, MAT_COMPRESSION_NONE, "data1", valve_fields("t"));
  return ok ? 0 : 1;
}
