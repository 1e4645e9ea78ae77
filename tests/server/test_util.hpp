// Helpers shared by the server tests: file comparison (temporary directories and file bytes from
// the core io tests' helpers).
#pragma once
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "../core/io/io_test_support.hpp"
#include "gsph/io/snapshot.hpp"

namespace gsph::testing {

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
