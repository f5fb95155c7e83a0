#include "common/results_writer.h"
#include "tests/test_files.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace fs = std::filesystem;

using fdem::test_files::slurp;
const auto fresh_dir = fdem::test_files::fresh_temp_dir;

TEST(ResultsWriter, WritesJsonAndLeavesNoTemporaryFile) {
  const fs::path dir = fresh_dir("json");
  const fs::path file = dir / "sub" / "summary.json";
  fdem::write_json_atomically(file, {{"peak_load_N", 21600.0}, {"scene", "plate_hole"}});
  const auto parsed = nlohmann::json::parse(slurp(file));
  EXPECT_EQ(parsed["peak_load_N"].get<double>(), 21600.0);
  int n_files = 0;
  for (const auto& e : fs::directory_iterator(file.parent_path())) {
    (void)e;
    ++n_files;
  }
  EXPECT_EQ(n_files, 1);
  fs::remove_all(dir);
}

TEST(ResultsWriter, ReplacesAnExistingFileWhole) {
  const fs::path dir = fresh_dir("replace");
  const fs::path file = dir / "a.txt";
  fdem::write_file_atomically(file, std::string(10000, 'x'));
  fdem::write_file_atomically(file, "short\n");
  EXPECT_EQ(slurp(file), "short\n");
  fs::remove_all(dir);
}

TEST(ResultsWriter, ReportsAnUnwritablePath) {
  const fs::path dir = fresh_dir("unwritable");
  fs::create_directories(dir);
  fdem::write_file_atomically(dir / "plain_file", "x");
  // a path *under* a regular file cannot be created
  EXPECT_THROW(fdem::write_file_atomically(dir / "plain_file" / "summary.json", "y"),
               std::exception);
  fs::remove_all(dir);
}
