// SPDX-License-Identifier: MIT
// Where the shipped data is found at run time (fsd/io/data_files.hpp): $FSD_DATA_DIR when set,
// else share/fsd/data next to the executable (here the build tree's copy beside the test
// binary), never the source tree.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fsd/io/data_files.hpp"
#include "source_dir.hpp"

namespace fsd::io {
namespace {

namespace fs = std::filesystem;

/// Sets or clears FSD_DATA_DIR for one test; the old value comes back afterwards.
class DataDirEnv {
 public:
  explicit DataDirEnv(const char* value) {
    if (const char* old = std::getenv("FSD_DATA_DIR")) old_ = old, had_ = true;
    if (value)
      ::setenv("FSD_DATA_DIR", value, 1);
    else
      ::unsetenv("FSD_DATA_DIR");
  }
  ~DataDirEnv() {
    if (had_)
      ::setenv("FSD_DATA_DIR", old_.c_str(), 1);
    else
      ::unsetenv("FSD_DATA_DIR");
  }

 private:
  std::string old_;
  bool had_ = false;
};

std::string contents(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

const fs::path kSourceData = fs::path(fsd::testing::source_dir()) / "data";

TEST(DataFiles, TheEnvironmentNamesTheDataFolder) {
  DataDirEnv env(kSourceData.c_str());
  const auto p = data_file("can/fsd.dbc");
  ASSERT_TRUE(p) << p.error().message();
  EXPECT_EQ(fs::weakly_canonical(*p), fs::weakly_canonical(kSourceData / "can/fsd.dbc"));
  ASSERT_EQ(data_dirs().size(), 1u) << "with FSD_DATA_DIR set nothing else is searched";
}

TEST(DataFiles, AFileMissingFromTheEnvironmentsFolderIsAnErrorNamingIt) {
  const fs::path empty = fs::temp_directory_path() / "fsd_data_files_test_empty";
  fs::create_directories(empty);
  DataDirEnv env(empty.c_str());
  const auto p = data_file("can/fsd.dbc");
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().code(), StatusCode::not_found);
  EXPECT_NE(p.error().message().find("can/fsd.dbc"), std::string::npos) << p.error().message();
  EXPECT_NE(p.error().message().find(empty.string()), std::string::npos) << p.error().message();
  EXPECT_NE(p.error().message().find("$FSD_DATA_DIR"), std::string::npos) << p.error().message();
}

TEST(DataFiles, WithoutTheEnvironmentTheCopyBesideTheExecutableIsUsedNotTheSources) {
  DataDirEnv env(nullptr);
  const fs::path exe_dir = fs::read_symlink("/proc/self/exe").parent_path();
  for (const char* f : {"can/fsd.dbc", "models/cone_centernet.onnx", "tracks/pacsim/FSG19.yaml"}) {
    const auto p = data_file(f);
    ASSERT_TRUE(p) << p.error().message();
    const fs::path found = fs::weakly_canonical(*p);
    const bool beside = found == fs::weakly_canonical(exe_dir / ".." / "share/fsd/data" / f) ||
                        found == fs::weakly_canonical(exe_dir / "../.." / "share/fsd/data" / f);
    EXPECT_TRUE(beside) << f << " found at " << found;
    EXPECT_NE(found, fs::weakly_canonical(kSourceData / f)) << "the source tree's own file";
    EXPECT_EQ(contents(found), contents(kSourceData / f)) << f << ": the copy differs from the source";
  }
  const auto missing = data_file("no/such.file");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message().find("set FSD_DATA_DIR"), std::string::npos) << missing.error().message();
}

}  // namespace
}  // namespace fsd::io
