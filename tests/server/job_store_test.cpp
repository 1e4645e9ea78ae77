// SQLite job store: rows survive reopening, WAL journal, request ids are unique.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include "job_store.hpp"
#include "test_util.hpp"

namespace gsph::server {
namespace {

TEST(JobStore, RowsSurviveReopening) {
  testing::TempDir dir;
  JobRecord a;
  a.specJson = R"({"scene":"sound_wave"})";
  a.requestId = "r-1";
  a.created = 12.5;
  JobRecord b = a;
  b.requestId = "";
  {
    JobStore store(dir.path() / "jobs.db");
    store.insert(a);
    store.insert(b);
    EXPECT_TRUE(isValidJobId(a.id) && a.id.size() == 36) << a.id;
    EXPECT_TRUE(isValidJobId(b.id) && b.id.size() == 36) << b.id;
    EXPECT_NE(a.id, b.id);
    EXPECT_EQ(a.num, 1);
    EXPECT_EQ(b.num, 2);
    b.state = JobState::Failed;
    b.message = "step 3, t = 0.1: non-finite particle state";
    b.failureStep = 3;
    b.step = 3;
    b.t = 0.1;
    store.update(b);
  }
  JobStore store(dir.path() / "jobs.db");
  const auto all = store.loadAll();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].id, a.id);
  EXPECT_EQ(all[0].requestId, "r-1");
  EXPECT_EQ(all[0].specJson, a.specJson);
  EXPECT_EQ(all[0].created, 12.5);
  EXPECT_EQ(all[1].state, JobState::Failed);
  EXPECT_EQ(all[1].message, b.message);
  EXPECT_EQ(all[1].failureStep, 3);
  EXPECT_EQ(all[1].t, 0.1);
}

TEST(JobStore, DuplicateRequestIdIsRefusedAndJournalIsWal) {
  testing::TempDir dir;
  JobStore store(dir.path() / "jobs.db");
  JobRecord a;
  a.requestId = "same";
  a.specJson = std::string("{}");  // (= "{}" draws a false -Wmaybe-uninitialized of GCC 12 at -O3)
  store.insert(a);
  JobRecord b = a;
  EXPECT_THROW(store.insert(b), std::runtime_error);
  JobRecord c = a;
  c.requestId = "";
  JobRecord d = c;
  store.insert(c);
  store.insert(d);  // empty ids are not keys
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir.path() / "jobs.db").c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &st, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "wal");
  sqlite3_finalize(st);
  sqlite3_close(db);
}

}  // namespace
}  // namespace gsph::server
