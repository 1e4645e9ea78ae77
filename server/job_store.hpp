// Persistent job table in SQLite (WAL journal) in the data directory. Databases of an older
// schema are migrated on open: the columns added since (the interpolation rule, the
// stability verdict) are NULL there.
#pragma once
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "job.hpp"

struct sqlite3;

namespace gsph::server {

class JobStore {
 public:
  explicit JobStore(const std::filesystem::path& file);
  ~JobStore();
  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;

  // Assigns num and id, inserts. Throws on a duplicate non-empty request id.
  void insert(JobRecord& job);
  void update(const JobRecord& job);
  // Every job, ordered by num; spec is left default (the caller decodes specJson).
  std::vector<JobRecord> loadAll();

 private:
  void exec(const char* sql);
  void migrate();  // adds the columns a database of an older schema lacks
  std::mutex mu_;
  sqlite3* db_ = nullptr;
};

}  // namespace gsph::server
