// Input files must be regular files under a size cap (ident/io/input_file.h); output folders must
// exist and be writable before any work starts (ident/io/output_file.h).

#include "ident/io/input_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "ident/core/input_error.h"
#include "ident/io/output_file.h"
#include "tests/data/temp_files.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;
using testing_data::temp_dir;
namespace fs = std::filesystem;

const auto message_of = testing_data::input_error_message;

std::string write(const std::string& name, const std::string& text) { return testing_data::write_temp(name, text); }

/// Sets an environment variable for one test and restores the previous state.
class ScopedEnvironment {
 public:
  ScopedEnvironment(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value, 1);
  }
  ~ScopedEnvironment() {
    if (old_.empty()) {
      ::unsetenv(name_);
    } else {
      ::setenv(name_, old_.c_str(), 1);
    }
  }

 private:
  const char* name_;
  std::string old_;
};

TEST(InputFile, ReadsARegularFileAndALinkToOne) {
  const std::string path = write("plain.csv", "t,u\n0,1\n");
  EXPECT_EQ(read_input_file(path, "data file", InputFileKind::data), "t,u\n0,1\n");
  const fs::path link = temp_dir() / "link.csv";
  fs::remove(link);
  fs::create_symlink(path, link);
  EXPECT_EQ(read_input_file(link.string(), "data file", InputFileKind::data), "t,u\n0,1\n");
  EXPECT_EQ(read_input_file(write("empty.json", ""), "sidecar", InputFileKind::json), "");
}

TEST(InputFile, RefusesMissingFilesDirectoriesAndSpecialFilesNamingThePath) {
  const std::string missing = (temp_dir() / "absent.csv").string();
  EXPECT_EQ(message_of([&] { read_input_file(missing, "data file", InputFileKind::data); }),
            missing + ": cannot open data file: No such file or directory");

  const fs::path folder = temp_dir() / "folder.json";
  fs::create_directories(folder);
  EXPECT_EQ(message_of([&] { read_input_file(folder.string(), "sidecar", InputFileKind::json); }),
            folder.string() + ": is a directory; expected a sidecar");

  // A FIFO would block the reader until a writer comes (and then be read as long as it writes).
  const fs::path fifo = temp_dir() / "pipe.csv";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(message_of([&] { read_input_file(fifo.string(), "data file", InputFileKind::data); }),
            fifo.string() + ": is not a regular file (a FIFO (named pipe)); expected a data file");

  // A link to /dev/zero is judged by its target: endless, refused before it is opened.
  const fs::path zero = temp_dir() / "zero.json";
  fs::remove(zero);
  fs::create_symlink("/dev/zero", zero);
  EXPECT_EQ(message_of([&] { check_input_file(zero.string(), "parameter file", InputFileKind::json); }),
            zero.string() + ": is not a regular file (a character device); expected a parameter file");
}

TEST(InputFile, RefusesFilesAboveTheCapWithTheVariableThatRaisesIt) {
  const std::string path = write("twenty.json", "{\"a\": 1234567890123}");  // 20 bytes
  {
    const ScopedEnvironment cap("HYDROID_MAX_JSON_FILE_SIZE", "10");
    EXPECT_EQ(message_of([&] { read_input_file(path, "parameter file", InputFileKind::json); }),
              path + ": is 20 bytes, larger than the 10 bytes limit for a parameter file; set the environment "
                     "variable HYDROID_MAX_JSON_FILE_SIZE (e.g. =8G) to raise it");
    // The data cap is a different variable.
    EXPECT_NO_THROW(read_input_file(path, "data file", InputFileKind::data));
  }
  {
    const ScopedEnvironment cap("HYDROID_MAX_JSON_FILE_SIZE", "20");
    EXPECT_NO_THROW(read_input_file(path, "parameter file", InputFileKind::json));
  }
  // The default data cap (2 GiB) against a sparse 3 GiB file: refused from its size alone.
  const fs::path big = temp_dir() / "big.csv";
  std::ofstream(big).close();
  fs::resize_file(big, 3ull << 30);
  EXPECT_THAT(message_of([&] { read_input_file(big.string(), "data file", InputFileKind::data); }),
              HasSubstr("big.csv: is 3 GiB, larger than the 2 GiB limit for a data file; set the environment "
                        "variable HYDROID_MAX_DATA_FILE_SIZE"));
  fs::remove(big);
}

TEST(InputFile, CapsFromTheEnvironment) {
  EXPECT_EQ(max_input_file_size(InputFileKind::data), 2ull << 30);
  EXPECT_EQ(max_input_file_size(InputFileKind::json), 64ull << 20);
  {
    const ScopedEnvironment cap("HYDROID_MAX_DATA_FILE_SIZE", "512M");
    EXPECT_EQ(max_input_file_size(InputFileKind::data), 512ull << 20);
  }
  {
    const ScopedEnvironment cap("HYDROID_MAX_DATA_FILE_SIZE", "8G");
    EXPECT_EQ(max_input_file_size(InputFileKind::data), 8ull << 30);
  }
  {
    const ScopedEnvironment cap("HYDROID_MAX_JSON_FILE_SIZE", "3k");
    EXPECT_EQ(max_input_file_size(InputFileKind::json), 3072u);
  }
  for (const char* bad : {"12X", "-5", "0", "1.5G", "99999999999999999999999"}) {
    const ScopedEnvironment cap("HYDROID_MAX_DATA_FILE_SIZE", bad);
    EXPECT_EQ(message_of([] { max_input_file_size(InputFileKind::data); }),
              std::string("environment variable HYDROID_MAX_DATA_FILE_SIZE='") + bad +
                  "': expected a positive whole number of bytes with an optional suffix k, M or G (e.g. 8G)");
  }
}

TEST(InputFile, FormatsSizes) {
  EXPECT_EQ(format_file_size(812), "812 bytes");
  EXPECT_EQ(format_file_size(1536), "1.5 KiB");
  EXPECT_EQ(format_file_size(64ull << 20), "64 MiB");
  EXPECT_EQ(format_file_size(3ull << 30), "3 GiB");
}

TEST(OutputFile, OutputsAreCheckedBeforeAnyWork) {
  const std::string missing_folder = (temp_dir() / "no_such_folder" / "out.json").string();
  EXPECT_EQ(message_of([&] { check_may_write(missing_folder, false); }),
            missing_folder + ": cannot write: directory '" + (temp_dir() / "no_such_folder").string() +
                "' does not exist");
  const fs::path folder = temp_dir() / "a_folder";
  fs::create_directories(folder);
  EXPECT_EQ(message_of([&] { check_may_write(folder.string(), true); }),
            folder.string() + ": is a directory; expected an output file name");
  const std::string existing = write("existing.json", "{}");
  EXPECT_THAT(message_of([&] { check_may_write(existing, false); }), HasSubstr("output file exists"));
  EXPECT_NO_THROW(check_may_write(existing, true));
  EXPECT_EQ(message_of([&] { check_may_create_directory((temp_dir() / "x" / "report").string(), false); }),
            (temp_dir() / "x" / "report").string() + ": cannot write: directory '" + (temp_dir() / "x").string() +
                "' does not exist");
  EXPECT_THAT(message_of([&] { check_may_create_directory(existing, true); }),
              HasSubstr("exists and is not a directory"));
}

TEST(OutputFile, AReadOnlyFolderIsRefusedBeforeAnyWork) {
  const fs::path folder = temp_dir() / "read_only";
  fs::create_directories(folder);
  ASSERT_EQ(::chmod(folder.c_str(), 0555), 0);
  if (::access(folder.c_str(), W_OK) == 0) {
    ::chmod(folder.c_str(), 0755);
    GTEST_SKIP() << "permissions are not enforced for this user (root): a read-only folder cannot be made";
  }
  const std::string path = (folder / "out.json").string();
  EXPECT_EQ(message_of([&] { check_may_write(path, false); }),
            path + ": cannot write: directory '" + folder.string() + "' is not writable (Permission denied)");
  ::chmod(folder.c_str(), 0755);
}

}  // namespace
}  // namespace hydroid
