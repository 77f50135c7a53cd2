#pragma once
// EvaluationStore: every evaluation of an expensive model, kept in an SQLite
// file so that no design is computed twice (a second workflow step, a rerun
// with --resume, verify, the explorer).
//
// A store holds any number of models, each known by its identity (the model's
// type and a hash of everything its results depend on: its table in the
// problem file, the files it names, the problem's constants) and its input and
// output names. Per model and design (the exact doubles) it keeps the QoI
// values or the failure and its reason, and the seconds the evaluation took.
//
// One writer at a time (a lock file beside the store; a second writer gets an
// InputError naming the store and the process that holds it); readers may
// open it at any time. The database runs in WAL mode and each insert() is one
// transaction, so that a kill -9 loses at most the batch being written.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "solspace/core/evaluation.hpp"
#include "solspace/core/files.hpp"
#include "solspace/core/matrix.hpp"

struct sqlite3;

namespace solspace {

enum class StoreAccess { read_write, read_only };

// What a store knows of one model.
struct StoredModel {
  std::int64_t id = 0;
  std::string identity;     // the key: type and fingerprint hash
  std::string description;  // for people: the model's name and the problem file
  std::vector<std::string> inputs;
  std::vector<std::string> outputs;
  std::size_t evaluations = 0;
  std::size_t failed = 0;
  double seconds = 0.0;  // summed over the evaluations
};

// The evaluations of one model, in the order they were stored.
struct StoredEvaluations {
  Matrix designs;
  EvaluationBatch results;
  std::vector<double> seconds;
};

class EvaluationStore {
 public:
  // Opens (read_write: creates) the store at `path`. InputError, naming the
  // path, when it is not a solspace store, is of a newer schema, is locked by
  // another writer, or (read_only) does not exist.
  static std::shared_ptr<EvaluationStore> open(const std::filesystem::path& path, StoreAccess access);
  ~EvaluationStore();
  EvaluationStore(const EvaluationStore&) = delete;
  EvaluationStore& operator=(const EvaluationStore&) = delete;

  const std::filesystem::path& path() const { return path_; }
  bool writable() const { return access_ == StoreAccess::read_write; }

  // The model of this identity; registered (read_write) when new. An
  // InputError when the identity is known with other input or output names.
  std::int64_t model(const std::string& identity, const std::string& description, const std::vector<std::string>& inputs,
                     const std::vector<std::string>& outputs);

  // For each row of `designs`: whether the store holds it for `model`; the
  // rows found are written into `out` (values, status, error). `out` must be
  // sized designs.rows() x outputs.
  std::vector<bool> lookup(std::int64_t model, const Matrix& designs, EvaluationBatch& out) const;

  // Stores rows `rows` of `designs` with their results (row k of `results`
  // belongs to rows[k]) and the seconds each took, in one transaction. A
  // design stored before is replaced.
  void insert(std::int64_t model, const Matrix& designs, const std::vector<std::size_t>& rows,
              const EvaluationBatch& results, const std::vector<double>& seconds);

  std::vector<StoredModel> models() const;
  StoredEvaluations evaluations(std::int64_t model) const;

 private:
  EvaluationStore(std::filesystem::path path, StoreAccess access);
  void exec(const char* sql) const;
  [[noreturn]] void fail(const std::string& what) const;

  std::filesystem::path path_;
  StoreAccess access_;
  sqlite3* db_ = nullptr;
  std::optional<FileLock> lock_;
  mutable std::mutex mutex_;  // one statement at a time: workers insert from their threads
};

// The conventional file name of a run's store: OUTDIR/evaluations.sqlite.
inline constexpr const char* kStoreFileName = "evaluations.sqlite";

}  // namespace solspace
