#include "solspace/store/store.hpp"

#include <sqlite3.h>

#include <cstring>
#include <ctime>

#include <fmt/format.h>

#include "solspace/core/clock.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/json.hpp"

namespace solspace {
namespace fs = std::filesystem;

namespace {

// Bumped when the tables change; a store of a newer schema is refused.
constexpr int kSchemaVersion = 1;
constexpr const char* kApplication = "solspace evaluation store";

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS models (
  id INTEGER PRIMARY KEY,
  identity TEXT NOT NULL UNIQUE,
  description TEXT NOT NULL,
  inputs TEXT NOT NULL,   -- JSON array of names
  outputs TEXT NOT NULL,  -- JSON array of names
  created TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS evaluations (
  model INTEGER NOT NULL REFERENCES models(id),
  design BLOB NOT NULL,   -- the inputs, native doubles
  ok INTEGER NOT NULL,    -- 1: values hold the QoIs; 0: failed with error
  qois BLOB,              -- the QoIs, native doubles
  error TEXT NOT NULL,
  seconds REAL NOT NULL,
  seq INTEGER NOT NULL,   -- insertion order, for export
  PRIMARY KEY (model, design)) WITHOUT ROWID;
CREATE INDEX IF NOT EXISTS evaluations_seq ON evaluations(seq);
)sql";

// A prepared statement, finalized when it goes out of scope.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) stmt_ = nullptr;
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  bool ok() const { return stmt_ != nullptr; }
  sqlite3_stmt* get() const { return stmt_; }
  void reset() const {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  void bind(int i, std::int64_t v) const { sqlite3_bind_int64(stmt_, i, v); }
  void bind(int i, double v) const { sqlite3_bind_double(stmt_, i, v); }
  void bind(int i, const std::string& v) const { sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT); }
  void bind_blob(int i, const double* data, std::size_t n) const {
    sqlite3_bind_blob(stmt_, i, data, static_cast<int>(n * sizeof(double)), SQLITE_TRANSIENT);
  }
  int step() const { return sqlite3_step(stmt_); }
  std::string text(int col) const {
    const auto* p = sqlite3_column_text(stmt_, col);
    return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col))) : "";
  }
  // A blob column of doubles; false when its size is not `n` doubles.
  bool doubles(int col, double* out, std::size_t n) const {
    const void* p = sqlite3_column_blob(stmt_, col);
    if (static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col)) != n * sizeof(double)) return false;
    if (n > 0) std::memcpy(out, p, n * sizeof(double));
    return true;
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

std::vector<std::string> names_from_json(const std::string& text) {
  std::vector<std::string> names;
  const Json j = Json::parse(text, nullptr, false);
  if (j.is_array())
    for (const auto& n : j)
      if (n.is_string()) names.push_back(n.get<std::string>());
  return names;
}

fs::path lock_file(const fs::path& store) { return fs::path(store.string() + ".lock"); }

}  // namespace

EvaluationStore::EvaluationStore(fs::path path, StoreAccess access) : path_(std::move(path)), access_(access) {}

std::shared_ptr<EvaluationStore> EvaluationStore::open(const fs::path& path, StoreAccess access) {
  std::shared_ptr<EvaluationStore> s(new EvaluationStore(path, access));
  std::error_code ec;
  const bool exists = fs::exists(path, ec);
  if (access == StoreAccess::read_only && !exists)
    throw InputError(fmt::format("{}: no such evaluation store", path.string()));
  if (exists && !fs::is_regular_file(path, ec))
    throw InputError(fmt::format("{}: an evaluation store must be a regular file", path.string()));
  if (access == StoreAccess::read_write) {
    if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
    s->lock_.emplace(lock_file(path), path, "the evaluation store");
  }
  const int flags = access == StoreAccess::read_write ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE : SQLITE_OPEN_READONLY;
  if (sqlite3_open_v2(path.c_str(), &s->db_, flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK)
    s->fail("cannot open the evaluation store");
  sqlite3_busy_timeout(s->db_, 5000);  // a reader may briefly hold the WAL while the writer checkpoints

  // A file that is not a database, a database that is not a store, or an
  // empty one (new, or killed before its first transaction committed). The
  // statements end before anything is written.
  bool has_meta = false;
  {
    Statement app(s->db_, "SELECT value FROM meta WHERE key = 'application'");
    has_meta = app.ok() && app.step() == SQLITE_ROW;
    if (has_meta && app.text(0) != kApplication)
      throw InputError(fmt::format("{}: an SQLite database, but not a solspace evaluation store", path.string()));
  }
  if (!has_meta) {
    Statement tables(s->db_, "SELECT count(*) FROM sqlite_master");
    if (!tables.ok()) s->fail("not an SQLite database (is it an evaluation store?)");
    const bool empty = tables.step() == SQLITE_ROW && sqlite3_column_int64(tables.get(), 0) == 0;
    if (!empty) throw InputError(fmt::format("{}: an SQLite database, but not a solspace evaluation store", path.string()));
    if (access == StoreAccess::read_only)
      throw InputError(fmt::format("{}: an empty evaluation store (no evaluation was ever stored)", path.string()));
  } else {
    Statement v(s->db_, "SELECT value FROM meta WHERE key = 'schema'");
    const int version = v.ok() && v.step() == SQLITE_ROW ? std::atoi(v.text(0).c_str()) : 0;
    if (version > kSchemaVersion)
      throw InputError(fmt::format("{}: an evaluation store of schema {}, newer than this solspace's ({}); use a newer solspace",
                                   path.string(), version, kSchemaVersion));
  }
  if (access == StoreAccess::read_write) {
    // The tables first, in one transaction (a kill leaves none or all);
    // then WAL: readers do not block the writer, and a killed writer leaves
    // the last committed transaction intact. NORMAL sync is durable across a
    // process kill (not a power cut), at a fraction of FULL's cost.
    if (!has_meta) {
      s->exec("BEGIN");
      s->exec(kSchema);
      Statement meta(s->db_, "INSERT OR REPLACE INTO meta(key, value) VALUES (?1, ?2)");
      for (const auto& [k, v] : {std::pair<std::string, std::string>{"application", kApplication},
                                 {"schema", std::to_string(kSchemaVersion)},
                                 {"created", now_iso()}}) {
        meta.reset();
        meta.bind(1, k);
        meta.bind(2, v);
        if (meta.step() != SQLITE_DONE) s->fail("cannot initialise the evaluation store");
      }
      s->exec("COMMIT");
    }
    {
      Statement wal(s->db_, "PRAGMA journal_mode = WAL");
      if (!wal.ok() || wal.step() != SQLITE_ROW || wal.text(0) != "wal")
        s->fail("cannot switch the evaluation store to WAL mode (is its folder on a file system without shared memory?)");
    }
    s->exec("PRAGMA synchronous = NORMAL");
  }
  return s;
}

EvaluationStore::~EvaluationStore() {
  if (db_) sqlite3_close_v2(db_);
}

void EvaluationStore::exec(const char* sql) const {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string m = message ? message : sqlite3_errmsg(db_);
    sqlite3_free(message);
    throw RuntimeError(fmt::format("{}: {}", path_.string(), m));
  }
}

void EvaluationStore::fail(const std::string& what) const {
  const std::string reason = db_ ? sqlite3_errmsg(db_) : "out of memory";
  throw InputError(fmt::format("{}: {}: {}", path_.string(), what, reason));
}

std::int64_t EvaluationStore::model(const std::string& identity, const std::string& description,
                                    const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
  const std::lock_guard<std::mutex> guard(mutex_);
  Statement find(db_, "SELECT id, inputs, outputs FROM models WHERE identity = ?1");
  if (!find.ok()) fail("cannot read the models");
  find.bind(1, identity);
  if (find.step() == SQLITE_ROW) {
    const std::int64_t id = sqlite3_column_int64(find.get(), 0);
    if (names_from_json(find.text(1)) != inputs || names_from_json(find.text(2)) != outputs)
      throw InputError(fmt::format("{}: the store knows this model ({}) with other inputs or outputs ({} -> {}); use another store",
                                   path_.string(), description, find.text(1), find.text(2)));
    return id;
  }
  if (!writable()) return 0;  // unknown to a read-only store: nothing to find
  Statement add(db_, "INSERT INTO models(identity, description, inputs, outputs, created) VALUES (?1, ?2, ?3, ?4, ?5)");
  add.bind(1, identity);
  add.bind(2, description);
  add.bind(3, Json(inputs).dump());
  add.bind(4, Json(outputs).dump());
  add.bind(5, now_iso());
  if (add.step() != SQLITE_DONE) fail("cannot register the model");
  return sqlite3_last_insert_rowid(db_);
}

std::vector<bool> EvaluationStore::lookup(std::int64_t model, const Matrix& designs, EvaluationBatch& out) const {
  const std::lock_guard<std::mutex> guard(mutex_);
  const auto n = static_cast<std::size_t>(designs.rows());
  std::vector<bool> found(n, false);
  if (model == 0 || n == 0) return found;
  Statement q(db_, "SELECT ok, qois, error FROM evaluations WHERE model = ?1 AND design = ?2");
  if (!q.ok()) fail("cannot read the evaluations");
  const auto d = static_cast<std::size_t>(designs.cols());
  const auto outputs = static_cast<std::size_t>(out.values.cols());
  std::vector<double> x(d), y(outputs);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < d; ++j) x[j] = designs(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    q.reset();
    q.bind(1, model);
    q.bind_blob(2, x.data(), d);
    const int rc = q.step();
    if (rc == SQLITE_DONE) continue;  // not stored
    if (rc != SQLITE_ROW) fail("cannot read the evaluations");
    if (sqlite3_column_int(q.get(), 0) == 1) {
      if (!q.doubles(1, y.data(), outputs)) continue;  // a row of another shape: evaluate again
      for (std::size_t j = 0; j < outputs; ++j) out.values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = y[j];
    } else {
      out.fail(i, q.text(2));
    }
    found[i] = true;
  }
  return found;
}

void EvaluationStore::insert(std::int64_t model, const Matrix& designs, const std::vector<std::size_t>& rows,
                             const EvaluationBatch& results, const std::vector<double>& seconds) {
  if (!writable()) throw RuntimeError(fmt::format("{}: the store is open read-only", path_.string()));
  if (rows.empty()) return;
  const std::lock_guard<std::mutex> guard(mutex_);
  exec("BEGIN IMMEDIATE");
  try {
    Statement seq(db_, "SELECT coalesce(max(seq), 0) FROM evaluations");
    if (!seq.ok() || seq.step() != SQLITE_ROW) fail("cannot read the evaluations");
    std::int64_t next = sqlite3_column_int64(seq.get(), 0) + 1;
    Statement put(db_, "INSERT OR REPLACE INTO evaluations(model, design, ok, qois, error, seconds, seq) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)");
    if (!put.ok()) fail("cannot write the evaluations");
    const auto d = static_cast<std::size_t>(designs.cols());
    const auto q = static_cast<std::size_t>(results.values.cols());
    std::vector<double> x(d), y(q);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      for (std::size_t j = 0; j < d; ++j) x[j] = designs(static_cast<Eigen::Index>(rows[k]), static_cast<Eigen::Index>(j));
      for (std::size_t j = 0; j < q; ++j) y[j] = results.values(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j));
      put.reset();
      put.bind(1, model);
      put.bind_blob(2, x.data(), d);
      put.bind(3, static_cast<std::int64_t>(results.ok(k) ? 1 : 0));
      put.bind_blob(4, y.data(), q);
      put.bind(5, results.errors[k]);
      put.bind(6, k < seconds.size() ? seconds[k] : 0.0);
      put.bind(7, next++);
      if (put.step() != SQLITE_DONE) fail("cannot write the evaluations");
    }
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::vector<StoredModel> EvaluationStore::models() const {
  const std::lock_guard<std::mutex> guard(mutex_);
  std::vector<StoredModel> out;
  Statement q(db_,
              "SELECT m.id, m.identity, m.description, m.inputs, m.outputs, count(e.model), coalesce(sum(1 - e.ok), 0), "
              "coalesce(sum(e.seconds), 0) FROM models m LEFT JOIN evaluations e ON e.model = m.id GROUP BY m.id ORDER BY m.id");
  if (!q.ok()) fail("cannot read the models");
  int rc = SQLITE_ROW;
  while ((rc = q.step()) == SQLITE_ROW) {
    StoredModel m;
    m.id = sqlite3_column_int64(q.get(), 0);
    m.identity = q.text(1);
    m.description = q.text(2);
    m.inputs = names_from_json(q.text(3));
    m.outputs = names_from_json(q.text(4));
    m.evaluations = static_cast<std::size_t>(sqlite3_column_int64(q.get(), 5));
    m.failed = static_cast<std::size_t>(sqlite3_column_int64(q.get(), 6));
    m.seconds = sqlite3_column_double(q.get(), 7);
    out.push_back(std::move(m));
  }
  if (rc != SQLITE_DONE) fail("cannot read the models");
  return out;
}

StoredEvaluations EvaluationStore::evaluations(std::int64_t model) const {
  std::size_t d = 0, q = 0, n = 0;
  for (const auto& m : models())
    if (m.id == model) d = m.inputs.size(), q = m.outputs.size(), n = m.evaluations;
  const std::lock_guard<std::mutex> guard(mutex_);
  StoredEvaluations out;
  out.designs.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(d));
  out.results.resize(n, q);
  Statement s(db_, "SELECT design, ok, qois, error, seconds FROM evaluations WHERE model = ?1 ORDER BY seq");
  if (!s.ok()) fail("cannot read the evaluations");
  s.bind(1, model);
  std::vector<double> x(d), y(q);
  std::size_t i = 0;
  int rc = SQLITE_ROW;
  while (i < n && (rc = s.step()) == SQLITE_ROW) {
    if (!s.doubles(0, x.data(), d)) throw InputError(fmt::format("{}: a stored design of the wrong size", path_.string()));
    for (std::size_t j = 0; j < d; ++j) out.designs(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = x[j];
    if (sqlite3_column_int(s.get(), 1) == 1 && s.doubles(2, y.data(), q)) {
      for (std::size_t j = 0; j < q; ++j) out.results.values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = y[j];
    } else {
      out.results.fail(i, s.text(3));
    }
    out.seconds.push_back(sqlite3_column_double(s.get(), 4));
    ++i;
  }
  if (i < n && rc != SQLITE_DONE) fail("cannot read the evaluations");
  if (i < n) {  // fewer rows than counted (a writer replaced some meanwhile): keep those read
    out.designs.conservativeResize(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(d));
    EvaluationBatch kept;
    kept.resize(i, q);
    for (std::size_t k = 0; k < i; ++k) {
      kept.values.row(static_cast<Eigen::Index>(k)) = out.results.values.row(static_cast<Eigen::Index>(k));
      kept.status[k] = out.results.status[k];
      kept.errors[k] = out.results.errors[k];
    }
    out.results = std::move(kept);
  }
  return out;
}

}  // namespace solspace
