// Helpers shared by the server tests: temporary directories and file comparison.
#pragma once
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "gsph/io/snapshot.hpp"

namespace gsph::testing {

// A fresh directory under the system temp dir, removed at destruction.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("gsph-test-" + std::to_string(rd()) + "-" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string readBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Every dataset of a equals b's bit for bit (doubles compared as values read back).
inline void expectSameDatasets(const std::filesystem::path& a, const std::filesystem::path& b) {
  const auto names = io::datasetNames(a);
  ASSERT_EQ(names, io::datasetNames(b));
  ASSERT_FALSE(names.empty());
  for (const auto& n : names) {
    const io::Dataset da = io::readDataset(a, n), db = io::readDataset(b, n);
    EXPECT_EQ(da.shape, db.shape) << n;
    ASSERT_EQ(da.values.size(), db.values.size()) << n;
    for (std::size_t i = 0; i < da.values.size(); ++i)
      ASSERT_EQ(std::memcmp(&da.values[i], &db.values[i], sizeof(double)), 0) << n << "[" << i << "]";
  }
}

}  // namespace gsph::testing
