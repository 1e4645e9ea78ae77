// SQLite job table (see job_store.hpp).
#include "job_store.hpp"

#include <sqlite3.h>

#include <cstdio>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>

namespace gsph::server {

const char* toString(JobState s) {
  switch (s) {
    case JobState::Queued: return "QUEUED";
    case JobState::Running: return "RUNNING";
    case JobState::Succeeded: return "SUCCEEDED";
    case JobState::Failed: return "FAILED";
    case JobState::Cancelled: return "CANCELLED";
  }
  return "UNKNOWN";
}

namespace {
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("sqlite prepare: ") + sqlite3_errmsg(db));
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt& bind(int i, std::int64_t v) { return check(sqlite3_bind_int64(s_, i, v)); }
  Stmt& bind(int i, double v) { return check(sqlite3_bind_double(s_, i, v)); }
  Stmt& bind(int i, const std::string& v) { return check(sqlite3_bind_text(s_, i, v.c_str(), int(v.size()), SQLITE_TRANSIENT)); }
  Stmt& bindNull(int i) { return check(sqlite3_bind_null(s_, i)); }
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw std::runtime_error(std::string("sqlite step: ") + sqlite3_errmsg(db_));
  }
  std::int64_t i64(int c) const { return sqlite3_column_int64(s_, c); }
  double f64(int c) const { return sqlite3_column_double(s_, c); }
  bool isNull(int c) const { return sqlite3_column_type(s_, c) == SQLITE_NULL; }
  std::string text(int c) const {
    const auto* p = sqlite3_column_text(s_, c);
    return p ? reinterpret_cast<const char*>(p) : "";
  }

 private:
  Stmt& check(int rc) {
    if (rc != SQLITE_OK) throw std::runtime_error(std::string("sqlite bind: ") + sqlite3_errmsg(db_));
    return *this;
  }
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

// The verdict as one text value: a header line "covered;dimension;eta;kappa;p0;field;note" and
// one line per sign "sign;met;interpolation;auto;stable;growth;e-folding;branch;k;tolerated" (doubles to
// 17 digits; the texts are the engine's names and notes, which hold no ';' or newline).
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string encodeVerdict(const RunVerdict& v) {
  std::ostringstream out;
  out << (v.covered ? 1 : 0) << ';' << v.dimension << ';' << num(v.eta) << ';' << num(v.kappa) << ';' << num(v.p0)
      << ';' << v.field << ';' << v.note;
  for (const SignVerdict& s : v.signs)
    out << '\n' << s.sign << ';' << (s.met ? 1 : 0) << ';' << s.interpolation << ';' << (s.chosenByAuto ? 1 : 0) << ';'
        << (s.stable ? 1 : 0) << ';' << num(s.growthRate) << ';' << num(s.eFoldingTime) << ';' << s.branch << ';'
        << num(s.kAtMin) << ';' << (s.tolerated ? 1 : 0);
  return out.str();
}

std::vector<std::string> splitOn(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, sep)) parts.push_back(part);
  if (!text.empty() && text.back() == sep) parts.emplace_back();
  return parts;
}

// nullopt for a value it cannot read (it is then left unset, as for an older row).
std::optional<RunVerdict> decodeVerdict(const std::string& text) {
  try {
    const std::vector<std::string> lines = splitOn(text, '\n');
    if (lines.empty()) return std::nullopt;
    const std::vector<std::string> h = splitOn(lines[0], ';');
    if (h.size() != 7) return std::nullopt;
    RunVerdict v;
    v.covered = h[0] == "1";
    v.dimension = std::stoi(h[1]);
    v.eta = std::stod(h[2]);
    v.kappa = std::stod(h[3]);
    v.p0 = std::stod(h[4]);
    v.field = h[5];
    v.note = h[6];
    for (std::size_t i = 1; i < lines.size(); ++i) {
      const std::vector<std::string> f = splitOn(lines[i], ';');
      if (f.size() != 10) return std::nullopt;
      SignVerdict s;
      s.sign = std::stoi(f[0]);
      s.met = f[1] == "1";
      s.interpolation = f[2];
      s.chosenByAuto = f[3] == "1";
      s.stable = f[4] == "1";
      s.growthRate = std::stod(f[5]);
      s.eFoldingTime = std::stod(f[6]);
      s.branch = f[7];
      s.kAtMin = std::stod(f[8]);
      s.tolerated = f[9] == "1";
      v.signs.push_back(s);
    }
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// The health summary as one text value: "sampled" then per indicator (noise, bonds, pairs)
// ";crossed;firstT;firstStep;worst;worstT;underTension" (doubles to 17 digits).
std::string encodeHealth(const HealthSummary& h) {
  std::ostringstream out;
  out << (h.sampled ? 1 : 0);
  for (const IndicatorHistory* i : {&h.noise, &h.bonds, &h.pairs})
    out << ';' << (i->crossed ? 1 : 0) << ';' << num(i->firstT) << ';' << i->firstStep << ';' << num(i->worst) << ';'
        << num(i->worstT) << ';' << (i->underTension ? 1 : 0);
  return out.str();
}

std::optional<HealthSummary> decodeHealth(const std::string& text) {
  try {
    const std::vector<std::string> f = splitOn(text, ';');
    if (f.size() != 19) return std::nullopt;
    HealthSummary h;
    h.sampled = f[0] == "1";
    std::size_t k = 1;
    for (IndicatorHistory* i : {&h.noise, &h.bonds, &h.pairs}) {
      i->crossed = f[k++] == "1";
      i->firstT = std::stod(f[k++]);
      i->firstStep = std::stoll(f[k++]);
      i->worst = std::stod(f[k++]);
      i->worstT = std::stod(f[k++]);
      i->underTension = f[k++] == "1";
    }
    return h;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// Binds the mutable columns in the order of kColumns below, starting at index first.
int bindRow(Stmt& s, const JobRecord& j, int first) {
  int i = first;
  // One bind per statement (chained bind(i++).bind(i++) is sequenced since C++17, but GCC warns).
  s.bind(i++, std::int64_t(static_cast<int>(j.state)));
  s.bind(i++, j.created);
  s.bind(i++, j.started);
  s.bind(i++, j.finished);
  s.bind(i++, j.step);
  s.bind(i++, j.t);
  s.bind(i++, j.tEnd);
  s.bind(i++, std::int64_t(j.particles));
  s.bind(i++, std::int64_t(j.dimension));
  s.bind(i++, j.message);
  s.bind(i++, j.failureStep);
  s.bind(i++, j.failureTime);
  s.bind(i++, std::int64_t(j.resumes));
  s.bind(i++, j.maxWallTime);
  // The interpolation rule: NULL while unknown (rows of databases from before the columns).
  if (j.interpolation) {
    s.bind(i++, std::string(toString(j.interpolation->positive)));
    s.bind(i++, std::string(toString(j.interpolation->nonPositive)));
    s.bind(i++, std::int64_t(j.interpolation->safeguard ? 1 : 0));
  } else {
    for (int k = 0; k < 3; ++k) s.bindNull(i++);
  }
  if (j.verdict) s.bind(i++, encodeVerdict(*j.verdict));
  else s.bindNull(i++);
  if (j.health) s.bind(i++, encodeHealth(*j.health));
  else s.bindNull(i++);
  s.bind(i++, j.finalVerdict);
  return i;
}

// The interpolation of a stored name (toString(Interpolation)); nullopt for one it does not know.
std::optional<Interpolation> interpolationNamed(const std::string& name) {
  for (Interpolation i : {Interpolation::Linear, Interpolation::Cubic, Interpolation::Quintic})
    if (toString(i) == name) return i;
  return std::nullopt;
}

// Columns added after the first schema, with their types; old databases gain them (NULL in their rows).
struct AddedColumn {
  const char* name;
  const char* type;
};
constexpr AddedColumn kAddedColumns[] = {
    {"interp_positive", "TEXT"}, {"interp_non_positive", "TEXT"}, {"interp_safeguard", "INTEGER"},
    {"verdict", "TEXT"}, {"health", "TEXT"}, {"final_verdict", "TEXT"}};
}  // namespace

JobStore::JobStore(const std::filesystem::path& file) {
  if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw std::runtime_error("cannot open job database " + file.string() + ": " + msg);
  }
  sqlite3_busy_timeout(db_, 5000);
  exec("PRAGMA journal_mode=WAL");
  exec("PRAGMA synchronous=NORMAL");
  exec(
      "CREATE TABLE IF NOT EXISTS jobs ("
      " num INTEGER PRIMARY KEY, id TEXT UNIQUE NOT NULL, request_id TEXT NOT NULL, spec_json TEXT NOT NULL,"
      " state INTEGER NOT NULL, created REAL, started REAL, finished REAL, step INTEGER, t REAL, t_end REAL,"
      " particles INTEGER, dimension INTEGER, message TEXT, failure_step INTEGER, failure_time REAL,"
      " resumes INTEGER, max_wall_time REAL)");
  exec("CREATE UNIQUE INDEX IF NOT EXISTS jobs_request_id ON jobs(request_id) WHERE request_id <> ''");
  migrate();
}

void JobStore::migrate() {
  std::vector<std::string> present;
  {
    Stmt info(db_, "PRAGMA table_info(jobs)");
    while (info.step()) present.push_back(info.text(1));
  }
  for (const AddedColumn& c : kAddedColumns) {
    bool has = false;
    for (const std::string& p : present) has = has || p == c.name;
    if (has) continue;
    std::string sql = "ALTER TABLE jobs ADD COLUMN ";
    sql += c.name;
    sql += ' ';
    sql += c.type;
    exec(sql.c_str());
  }
}

JobStore::~JobStore() { sqlite3_close(db_); }

void JobStore::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "?";
    sqlite3_free(err);
    throw std::runtime_error(std::string("sqlite: ") + msg);
  }
}

void JobStore::insert(JobRecord& job) {
  std::lock_guard lock(mu_);
  Stmt next(db_, "SELECT COALESCE(MAX(num), 0) + 1 FROM jobs");
  next.step();
  job.num = next.i64(0);
  // Random ids: a client cannot guess the ids of other clients' jobs.
  std::random_device rd;
  static constexpr char kHex[] = "0123456789abcdef";
  job.id = "job-";
  for (int i = 0; i < 4; ++i) {  // 4 words of 4 bytes: 32 hex digits
    const std::uint32_t w = rd();
    for (int k = 0; k < 4; ++k) job.id += kHex[(w >> (8 * k + 4)) & 15], job.id += kHex[(w >> (8 * k)) & 15];
  }
  Stmt s(db_,
         "INSERT INTO jobs (num, id, request_id, spec_json, state, created, started, finished, step, t, t_end,"
         " particles, dimension, message, failure_step, failure_time, resumes, max_wall_time,"
         " interp_positive, interp_non_positive, interp_safeguard, verdict, health, final_verdict)"
         " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22,"
         " ?23, ?24)");
  s.bind(1, job.num).bind(2, job.id).bind(3, job.requestId).bind(4, job.specJson);
  bindRow(s, job, 5);
  s.step();
}

void JobStore::update(const JobRecord& job) {
  std::lock_guard lock(mu_);
  Stmt s(db_,
         "UPDATE jobs SET state=?1, created=?2, started=?3, finished=?4, step=?5, t=?6, t_end=?7, particles=?8,"
         " dimension=?9, message=?10, failure_step=?11, failure_time=?12, resumes=?13, max_wall_time=?14,"
         " interp_positive=?15, interp_non_positive=?16, interp_safeguard=?17, verdict=?18, health=?19,"
         " final_verdict=?20 WHERE num=?21");
  const int i = bindRow(s, job, 1);
  s.bind(i, job.num);
  s.step();
}

std::vector<JobRecord> JobStore::loadAll() {
  std::lock_guard lock(mu_);
  Stmt s(db_,
         "SELECT num, id, request_id, spec_json, state, created, started, finished, step, t, t_end, particles,"
         " dimension, message, failure_step, failure_time, resumes, max_wall_time,"
         " interp_positive, interp_non_positive, interp_safeguard, verdict, health, final_verdict FROM jobs ORDER BY num");
  std::vector<JobRecord> out;
  while (s.step()) {
    JobRecord j;
    j.num = s.i64(0);
    j.id = s.text(1);
    j.requestId = s.text(2);
    j.specJson = s.text(3);
    j.state = static_cast<JobState>(s.i64(4));
    j.created = s.f64(5);
    j.started = s.f64(6);
    j.finished = s.f64(7);
    j.step = s.i64(8);
    j.t = s.f64(9);
    j.tEnd = s.f64(10);
    j.particles = std::uint64_t(s.i64(11));
    j.dimension = int(s.i64(12));
    j.message = s.text(13);
    j.failureStep = s.i64(14);
    j.failureTime = s.f64(15);
    j.resumes = int(s.i64(16));
    j.maxWallTime = s.f64(17);
    if (!s.isNull(18) && !s.isNull(19) && !s.isNull(20)) {
      const auto positive = interpolationNamed(s.text(18)), nonPositive = interpolationNamed(s.text(19));
      if (positive && nonPositive) j.interpolation = InterpolationRule{*positive, *nonPositive, s.i64(20) != 0};
    }
    if (!s.isNull(21)) j.verdict = decodeVerdict(s.text(21));
    if (!s.isNull(22)) j.health = decodeHealth(s.text(22));
    j.finalVerdict = s.text(23);
    out.push_back(std::move(j));
  }
  return out;
}

}  // namespace gsph::server
