// SQLite job store: rows survive reopening, WAL journal, request ids are unique, the interpolation
// rule is kept, databases of the first schema are migrated.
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

// The interpolation rule of a job's setup is a column of its row (NULL while unknown).
TEST(JobStore, InterpolationRuleSurvivesReopening) {
  testing::TempDir dir;
  JobRecord sign, fixed, unknown;
  for (JobRecord* r : {&sign, &fixed, &unknown}) r->specJson = std::string("{}");
  sign.interpolation = InterpolationRule{Interpolation::Cubic, Interpolation::Quintic, true};
  fixed.interpolation = InterpolationRule{Interpolation::Linear, Interpolation::Linear, false};
  {
    JobStore store(dir.path() / "jobs.db");
    store.insert(sign);
    store.insert(unknown);
    store.insert(fixed);
    unknown.interpolation = InterpolationRule{Interpolation::Quintic, Interpolation::Cubic, false};  // built later
    unknown.state = JobState::Running;
    store.update(unknown);
  }
  JobStore store(dir.path() / "jobs.db");
  const auto all = store.loadAll();
  ASSERT_EQ(all.size(), 3u);
  ASSERT_TRUE(all[0].interpolation && all[1].interpolation && all[2].interpolation);
  EXPECT_EQ(*all[0].interpolation, *sign.interpolation);
  EXPECT_EQ(*all[1].interpolation, *unknown.interpolation);
  EXPECT_EQ(all[1].state, JobState::Running);
  EXPECT_EQ(*all[2].interpolation, *fixed.interpolation);
  JobRecord none;
  none.specJson = std::string("{}");
  store.insert(none);
  EXPECT_FALSE(store.loadAll().back().interpolation);
}

// A database written before the rule was stored (the first schema, below as it was) opens, keeps
// its jobs, has no rule for them, and stores the rule of new ones.
TEST(JobStore, OldSchemaDatabaseOpensWithoutRules) {
  testing::TempDir dir;
  const std::filesystem::path file = dir.path() / "jobs.db";
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
    const char* sql =
        "CREATE TABLE jobs ("
        " num INTEGER PRIMARY KEY, id TEXT UNIQUE NOT NULL, request_id TEXT NOT NULL, spec_json TEXT NOT NULL,"
        " state INTEGER NOT NULL, created REAL, started REAL, finished REAL, step INTEGER, t REAL, t_end REAL,"
        " particles INTEGER, dimension INTEGER, message TEXT, failure_step INTEGER, failure_time REAL,"
        " resumes INTEGER, max_wall_time REAL);"
        "CREATE UNIQUE INDEX jobs_request_id ON jobs(request_id) WHERE request_id <> '';"
        "INSERT INTO jobs VALUES (1, 'job-00000000000000000000000000000001', 'old', '{\"scene\":\"sound_wave\"}',"
        " 3, 1.0, 2.0, 3.0, 40, 0.5, 0.5, 100, 1, '', 0, 0, 0, 0);";
    char* err = nullptr;
    ASSERT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
    sqlite3_close(db);
  }
  InterpolationRule rule{Interpolation::Linear, Interpolation::Cubic, true};
  {
    JobStore store(file);
    const auto old = store.loadAll();
    ASSERT_EQ(old.size(), 1u);
    EXPECT_EQ(old[0].id, "job-00000000000000000000000000000001");
    EXPECT_EQ(old[0].requestId, "old");
    EXPECT_EQ(old[0].state, JobState::Succeeded);
    EXPECT_EQ(old[0].step, 40);
    EXPECT_EQ(old[0].particles, 100u);
    EXPECT_FALSE(old[0].interpolation);
    JobRecord added;
    added.specJson = std::string("{}");
    added.interpolation = rule;
    store.insert(added);
    EXPECT_EQ(added.num, 2);
    JobRecord first = old[0];
    first.message = "updated";
    store.update(first);  // an old row takes the new columns' NULLs through update
  }
  JobStore store(file);  // opening a migrated database again changes nothing
  const auto all = store.loadAll();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].message, "updated");
  EXPECT_FALSE(all[0].interpolation);
  ASSERT_TRUE(all[1].interpolation);
  EXPECT_EQ(*all[1].interpolation, rule);
}

// The stability verdict of a job is a column of its row: every field back as stored (doubles to
// the bit), NULL for a job without one.
TEST(JobStore, VerdictSurvivesReopening) {
  testing::TempDir dir;
  RunVerdict v;
  v.dimension = 1;
  v.eta = 1.0;
  v.kappa = 5.0;
  v.field = "scheme.interpolation";
  v.note = "an elastic solid: the analysis judges the pressure term, the shear stress is not in it";
  v.signs.push_back({1, false, "cubic", false, true, false, 0.0, 0.0, "L[1]", 0.19634954084936207});
  v.signs.push_back({-1, true, "cubic", false, false, false, 0.29105612345678912, 0.034357612345678, "L[1]", 3.141592653589793});
  JobRecord with, without;
  with.specJson = without.specJson = std::string("{}");
  with.verdict = v;
  {
    JobStore store(dir.path() / "jobs.db");
    store.insert(with);
    store.insert(without);
  }
  JobStore store(dir.path() / "jobs.db");
  const auto all = store.loadAll();
  ASSERT_EQ(all.size(), 2u);
  ASSERT_TRUE(all[0].verdict);
  EXPECT_FALSE(all[1].verdict);
  const RunVerdict& got = *all[0].verdict;
  EXPECT_EQ(got.covered, v.covered);
  EXPECT_EQ(got.dimension, 1);
  EXPECT_EQ(got.kappa, 5.0);
  EXPECT_EQ(got.field, v.field);
  EXPECT_EQ(got.note, v.note);
  ASSERT_EQ(got.signs.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(got.signs[i].sign, v.signs[i].sign);
    EXPECT_EQ(got.signs[i].met, v.signs[i].met);
    EXPECT_EQ(got.signs[i].interpolation, v.signs[i].interpolation);
    EXPECT_EQ(got.signs[i].stable, v.signs[i].stable);
    EXPECT_EQ(got.signs[i].growthRate, v.signs[i].growthRate);
    EXPECT_EQ(got.signs[i].eFoldingTime, v.signs[i].eFoldingTime);
    EXPECT_EQ(got.signs[i].branch, v.signs[i].branch);
    EXPECT_EQ(got.signs[i].kAtMin, v.signs[i].kAtMin);
  }
  EXPECT_EQ(got.warning(), v.warning());
}

// A database of the schema before the verdict (with the interpolation-rule columns) gains the
// column; its rows keep their rule and have no verdict.
TEST(JobStore, DatabaseWithoutVerdictColumnIsMigrated) {
  testing::TempDir dir;
  const std::filesystem::path file = dir.path() / "jobs.db";
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
    const char* sql =
        "CREATE TABLE jobs ("
        " num INTEGER PRIMARY KEY, id TEXT UNIQUE NOT NULL, request_id TEXT NOT NULL, spec_json TEXT NOT NULL,"
        " state INTEGER NOT NULL, created REAL, started REAL, finished REAL, step INTEGER, t REAL, t_end REAL,"
        " particles INTEGER, dimension INTEGER, message TEXT, failure_step INTEGER, failure_time REAL,"
        " resumes INTEGER, max_wall_time REAL, interp_positive TEXT, interp_non_positive TEXT, interp_safeguard INTEGER);"
        "INSERT INTO jobs VALUES (1, 'job-00000000000000000000000000000002', '', '{\"scene\":\"sound_wave\"}',"
        " 3, 1.0, 2.0, 3.0, 40, 0.5, 0.5, 100, 1, '', 0, 0, 0, 0, 'linear', 'quintic', 1);";
    char* err = nullptr;
    ASSERT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
    sqlite3_close(db);
  }
  JobStore store(file);
  auto all = store.loadAll();
  ASSERT_EQ(all.size(), 1u);
  ASSERT_TRUE(all[0].interpolation);
  EXPECT_EQ(all[0].interpolation->nonPositive, Interpolation::Quintic);
  EXPECT_FALSE(all[0].verdict);
  EXPECT_FALSE(all[0].health);  // and the health columns, NULL in its row
  EXPECT_EQ(all[0].finalVerdict, "");
  all[0].verdict = RunVerdict{};
  store.update(all[0]);
  ASSERT_TRUE(store.loadAll()[0].verdict);
}

// The health summary and the final verdict are columns of the row (added by the migration to
// older databases, as the verdict above): every field back as stored, doubles to the bit.
TEST(JobStore, HealthSummaryAndFinalVerdictSurviveReopening) {
  testing::TempDir dir;
  const std::filesystem::path file = dir.path() / "jobs.db";
  JobRecord with;
  HealthSummary h;
  h.sampled = true;
  h.noise = {true, 1.1, 4.21e5, 8.337712345678901, 374, true};
  h.pairs = {true, 2.0, 1.37e-8, 2.34, 700, false};
  h.bonds.worst = 1.25;
  with.health = h;
  with.finalVerdict = "SUCCEEDED \u2014 warning: short-wavelength density noise grew 4.21e+05\u00d7 by t = 8.34";
  JobRecord without;
  {
    JobStore store(file);
    store.insert(with);
    store.insert(without);
  }
  JobStore store(file);
  const auto all = store.loadAll();
  ASSERT_EQ(all.size(), 2u);
  ASSERT_TRUE(all[0].health);
  EXPECT_FALSE(all[1].health);
  EXPECT_EQ(all[1].finalVerdict, "");
  EXPECT_EQ(all[0].finalVerdict, with.finalVerdict);
  const HealthSummary& got = *all[0].health;
  EXPECT_TRUE(got.sampled);
  for (auto [a, b] : {std::pair{&got.noise, &h.noise}, {&got.bonds, &h.bonds}, {&got.pairs, &h.pairs}}) {
    EXPECT_EQ(a->crossed, b->crossed);
    EXPECT_EQ(a->firstT, b->firstT);
    EXPECT_EQ(a->firstStep, b->firstStep);
    EXPECT_EQ(a->worst, b->worst);
    EXPECT_EQ(a->worstT, b->worstT);
    EXPECT_EQ(a->underTension, b->underTension);
  }
}

}  // namespace
}  // namespace gsph::server
