// The evaluation store: exact round trips, one writer, refusals that name the
// file, and the Evaluator computing only what the store lacks, with results
// identical to a run without it.
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "solspace/core/error.hpp"
#include "solspace/models/evaluator.hpp"
#include "solspace/problem/load.hpp"
#include "solspace/problem/store.hpp"
#include "solspace/store/store.hpp"
#include "temp_dir.hpp"

namespace solspace {
namespace {

// y = x0 + x1 / 3, z = x0 * x1; fails for x0 < 0 ("negative x0"). Counts the
// designs it computes in a counter shared by its copies.
struct CountingModel {
  std::shared_ptr<std::atomic<std::size_t>> computed = std::make_shared<std::atomic<std::size_t>>(0);
  std::vector<std::string> input_names() const { return {"a", "b"}; }
  std::vector<std::string> output_names() const { return {"y", "z"}; }
  ThreadSafety thread_safety() const { return ThreadSafety::constant; }
  std::size_t preferred_batch_size() const { return 7; }
  void evaluate(const Matrix& x, EvaluationBatch& out) const {
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      computed->fetch_add(1);
      if (x(i, 0) < 0.0) {
        out.fail(static_cast<std::size_t>(i), "negative x0");
        continue;
      }
      out.values(i, 0) = x(i, 0) + x(i, 1) / 3.0;
      out.values(i, 1) = x(i, 0) * x(i, 1);
    }
  }
};

Matrix designs(std::size_t n, double offset = 0.0) {
  Matrix x(static_cast<Eigen::Index>(n), 2);
  for (std::size_t i = 0; i < n; ++i) {
    x(static_cast<Eigen::Index>(i), 0) = (i % 5 == 4 ? -1.0 : 0.1) * (static_cast<double>(i) + offset) / 7.0;
    x(static_cast<Eigen::Index>(i), 1) = std::sqrt(static_cast<double>(i) + 0.1 + offset);
  }
  return x;
}

void expect_same(const EvaluationBatch& a, const EvaluationBatch& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.status[i], b.status[i]) << "design " << i;
    EXPECT_EQ(a.errors[i], b.errors[i]) << "design " << i;
    if (!a.ok(i)) continue;
    for (Eigen::Index j = 0; j < a.values.cols(); ++j)  // bit for bit
      EXPECT_EQ(a.values(static_cast<Eigen::Index>(i), j), b.values(static_cast<Eigen::Index>(i), j)) << "design " << i;
  }
}

EvaluatorOptions with_store(std::shared_ptr<EvaluationStore> store, unsigned threads) {
  EvaluatorOptions o;
  o.threads = threads;
  o.store = std::move(store);
  o.model_identity = "test:counting";
  return o;
}

TEST(EvaluationStore, RoundTripIsExactAndSurvivesReopening) {
  test::TempDir dir;
  const auto file = dir / "e.sqlite";
  const Matrix x = designs(30);
  EvaluationBatch r;
  r.resize(30, 2);
  for (std::size_t i = 0; i < 30; ++i) {
    r.values(static_cast<Eigen::Index>(i), 0) = 0.1 + 0.2 * static_cast<double>(i);  // not exact in binary
    r.values(static_cast<Eigen::Index>(i), 1) = std::nextafter(1.0, 2.0) * static_cast<double>(i);
  }
  r.fail(3, "solver diverged at t = 0.25 s");
  std::vector<std::size_t> rows(30);
  for (std::size_t i = 0; i < 30; ++i) rows[i] = i;
  {
    auto store = EvaluationStore::open(file, StoreAccess::read_write);
    const auto id = store->model("test:m", "test model", {"a", "b"}, {"y", "z"});
    store->insert(id, x, rows, r, std::vector<double>(30, 0.5));
    EXPECT_EQ(store->model("test:m", "test model", {"a", "b"}, {"y", "z"}), id);
  }
  const auto store = EvaluationStore::open(file, StoreAccess::read_only);
  const auto models = store->models();
  ASSERT_EQ(models.size(), 1u);
  EXPECT_EQ(models[0].evaluations, 30u);
  EXPECT_EQ(models[0].failed, 1u);
  EXPECT_DOUBLE_EQ(models[0].seconds, 15.0);
  EvaluationBatch found;
  found.resize(30, 2);
  const auto hit = store->lookup(models[0].id, x, found);
  for (bool h : hit) EXPECT_TRUE(h);
  expect_same(found, r);
  EXPECT_EQ(found.errors[3], "solver diverged at t = 0.25 s");

  // A design one ulp away is another design.
  Matrix near = x.topRows(1);
  near(0, 1) = std::nextafter(near(0, 1), 10.0);
  EvaluationBatch none;
  none.resize(1, 2);
  EXPECT_FALSE(store->lookup(models[0].id, near, none)[0]);

  const StoredEvaluations all = store->evaluations(models[0].id);
  EXPECT_EQ(all.designs, x);
  expect_same(all.results, r);
}

TEST(EvaluationStore, OneWriterAtATimeAndReadersAnyTime) {
  test::TempDir dir;
  const auto file = dir / "e.sqlite";
  const auto writer = EvaluationStore::open(file, StoreAccess::read_write);
  try {
    EvaluationStore::open(file, StoreAccess::read_write);
    FAIL() << "a second writer was let in";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("e.sqlite: the evaluation store is in use by process"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(EvaluationStore::open(file, StoreAccess::read_only));
}

TEST(EvaluationStore, RefusesFilesThatAreNoStoreAndModelsThatChangedTheirNames) {
  test::TempDir dir;
  const auto text = dir.write("notes.sqlite", "this is not a database, just some text that is long enough to be checked\n");
  for (const auto access : {StoreAccess::read_write, StoreAccess::read_only}) {
    try {
      EvaluationStore::open(text, access);
      FAIL() << "a text file was opened as a store";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("notes.sqlite"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(EvaluationStore::open(dir / "missing.sqlite", StoreAccess::read_only), InputError);
  EXPECT_THROW(EvaluationStore::open(dir.path(), StoreAccess::read_write), InputError);

  const auto store = EvaluationStore::open(dir / "e.sqlite", StoreAccess::read_write);
  store->model("test:m", "m", {"a", "b"}, {"y"});
  try {
    store->model("test:m", "m", {"a", "c"}, {"y"});
    FAIL() << "the same identity with other inputs was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("other inputs or outputs"), std::string::npos) << e.what();
  }
}

// A store killed before its first transaction committed is an empty file (or
// an SQLite header without tables): a writer starts it afresh, a reader says so.
TEST(EvaluationStore, AnEmptyFileIsANewStoreAndTheStoreRunsInWalMode) {
  test::TempDir dir;
  {
    // An SQLite header and no table: a writer killed before its first commit.
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dir / "header.sqlite").c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "PRAGMA user_version = 7", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
    ASSERT_GT(std::filesystem::file_size(dir / "header.sqlite"), 0u);
    const auto store = EvaluationStore::open(dir / "header.sqlite", StoreAccess::read_write);
    EXPECT_TRUE(store->models().empty());
  }
  const auto empty = dir.write("empty.sqlite", "");
  try {
    EvaluationStore::open(empty, StoreAccess::read_only);
    FAIL() << "an empty file was read as a store";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("empty evaluation store"), std::string::npos) << e.what();
  }
  {
    const auto store = EvaluationStore::open(empty, StoreAccess::read_write);
    const auto id = store->model("test:m", "m", {"a", "b"}, {"y", "z"});
    EvaluationBatch r;
    r.resize(1, 2);
    r.values << 1.0, 2.0;
    store->insert(id, designs(1), {0}, r, {0.1});
    EXPECT_TRUE(std::filesystem::exists(dir / "empty.sqlite-wal"));  // WAL mode
  }
  EXPECT_EQ(EvaluationStore::open(empty, StoreAccess::read_only)->models().at(0).evaluations, 1u);
}

TEST(EvaluatorWithStore, ComputesOnlyWhatTheStoreLacksWithIdenticalResults) {
  test::TempDir dir;
  const Matrix x = designs(50);
  CountingModel plain_model;
  Evaluator plain(Model(plain_model), EvaluatorOptions{});
  const EvaluationBatch expected = plain.evaluate(x);

  const auto store = EvaluationStore::open(dir / "e.sqlite", StoreAccess::read_write);
  CountingModel model;
  Evaluator first(Model(model), with_store(store, 2));
  expect_same(first.evaluate(x), expected);
  EXPECT_EQ(model.computed->load(), 50u);
  EXPECT_EQ(first.store_hits(), 0u);

  // Again, on one thread, with 20 new designs among the old: only those are computed.
  Matrix more(70, 2);
  more << x, designs(20, 0.5);
  CountingModel again_model;
  Evaluator again(Model(again_model), with_store(store, 1));
  const EvaluationBatch r = again.evaluate(more);
  EXPECT_EQ(again_model.computed->load(), 20u);
  EXPECT_EQ(again.store_hits(), 50u);
  EXPECT_EQ(again.evaluations(), 70u);
  CountingModel reference_model;
  expect_same(r, Evaluator(Model(reference_model), EvaluatorOptions{}).evaluate(more));
  // The stored failures come back as failures with their reason: never good.
  for (std::size_t i = 4; i < 50; i += 5) {
    EXPECT_FALSE(r.ok(i));
    EXPECT_EQ(r.errors[i], "negative x0");
  }
}

// Another process's ranks, in this one (no MPI): each chunk of `chunk` rows
// is computed by an Evaluator of its own, as a worker rank does; the calls
// and the jobs are recorded.
class InProcessCluster final : public EvaluationCluster {
 public:
  InProcessCluster(Model model, std::size_t workers, std::size_t chunk)
      : model_(std::move(model)), workers_(workers), chunk_(chunk) {}
  std::size_t workers() const override { return workers_; }
  EvaluationBatch compute(const ClusterJob& job, const Matrix& designs, const ChunkDone& chunk_done,
                          const std::function<void(std::size_t)>& progress) override {
    jobs.push_back(job);
    const auto n = static_cast<std::size_t>(designs.rows());
    EvaluationBatch out;
    out.resize(n, job.outputs);
    Evaluator worker(model_, EvaluatorOptions{});
    for (std::size_t first = 0; first < n; first += chunk_) {
      const std::size_t count = std::min(chunk_, n - first);
      out.assign_rows(first, worker.evaluate(designs.middleRows(static_cast<Eigen::Index>(first), static_cast<Eigen::Index>(count))));
      chunk_done(out, first, count, 0.5);
      progress(first + count);
    }
    return out;
  }
  std::vector<ClusterJob> jobs;

 private:
  Model model_;
  std::size_t workers_, chunk_;
};

// With a cluster that has workers and the model's source, the Evaluator hands
// it only what the store lacks, stores what comes back, and the results are
// those of a plain evaluation; without workers or a source it computes itself.
TEST(EvaluatorWithStore, AClusterComputesOnlyWhatTheStoreLacks) {
  test::TempDir dir;
  const Matrix x = designs(40);
  CountingModel plain_model;
  const EvaluationBatch expected = Evaluator(Model(plain_model), EvaluatorOptions{}).evaluate(x);

  CountingModel remote_model, local_model;
  auto cluster = std::make_shared<InProcessCluster>(Model(remote_model), 3, 6);
  const auto store = EvaluationStore::open(dir / "e.sqlite", StoreAccess::read_write);
  EvaluatorOptions o = with_store(store, 5);
  o.cluster = cluster;
  o.source = {"/somewhere/problem.toml", "test:counting"};
  Evaluator ev(Model(local_model), o);
  EXPECT_TRUE(ev.remote());
  // 25 designs, then all 40: the second call hands out only the 15 new ones.
  ev.evaluate(x.topRows(25));
  expect_same(ev.evaluate(x), expected);
  EXPECT_EQ(local_model.computed->load(), 0u);
  EXPECT_EQ(remote_model.computed->load(), 40u);
  EXPECT_EQ(ev.store_hits(), 25u);
  EXPECT_EQ(store->models().at(0).evaluations, 40u);
  ASSERT_EQ(cluster->jobs.size(), 2u);
  EXPECT_EQ(cluster->jobs[0].source.file, "/somewhere/problem.toml");
  EXPECT_EQ(cluster->jobs[0].source.identity, "test:counting");
  EXPECT_EQ(cluster->jobs[0].threads, 5u);     // each worker's
  EXPECT_EQ(cluster->jobs[0].batch_size, 7u);  // the model's
  EXPECT_EQ(cluster->jobs[0].outputs, 2u);

  // No workers, or no source: this process computes.
  CountingModel alone_model;
  EvaluatorOptions none;
  none.cluster = std::make_shared<InProcessCluster>(Model(alone_model), 0, 6);
  none.source = o.source;
  Evaluator without_workers(Model(alone_model), none);
  EXPECT_FALSE(without_workers.remote());
  expect_same(without_workers.evaluate(x), expected);
  none.cluster = cluster;
  none.source = {};
  EXPECT_FALSE(Evaluator(Model(alone_model), none).remote());
  EXPECT_EQ(cluster->jobs.size(), 2u);
}

// Duplicates within a batch are computed once; a call that ends in
// EvaluationAborted keeps its good designs but none of its failures (they may
// be the environment's: a licence server, a missing program).
TEST(EvaluatorWithStore, DuplicatesOnceAndNoFailuresOfAnAbortedCall) {
  test::TempDir dir;
  const auto store = EvaluationStore::open(dir / "e.sqlite", StoreAccess::read_write);
  Matrix x(6, 2);
  x << 0.1, 1.0, 0.2, 1.0, 0.1, 1.0, 0.1, 1.0, -0.3, 1.0, 0.2, 1.0;
  CountingModel model;
  const EvaluationBatch r = Evaluator(Model(model), with_store(store, 2)).evaluate(x);
  EXPECT_EQ(model.computed->load(), 3u);
  EXPECT_EQ(r.values(0, 0), r.values(2, 0));
  EXPECT_EQ(r.values(3, 1), r.values(0, 1));
  EXPECT_FALSE(r.ok(4));
  EXPECT_EQ(store->models().at(0).evaluations, 3u);

  // A model that fails its first chunk's negative designs, then aborts.
  struct Aborting : CountingModel {
    void evaluate(const Matrix& designs, EvaluationBatch& out) const {
      if (designs(0, 1) > 5.0) throw EvaluationAborted("every design fails the same way: licence server not reachable");
      CountingModel::evaluate(designs, out);
    }
  };
  const auto aborted_store = EvaluationStore::open(dir / "a.sqlite", StoreAccess::read_write);
  Matrix y(14, 2);
  for (Eigen::Index i = 0; i < 14; ++i) y.row(i) << (i % 2 ? -0.5 : 0.5) * static_cast<double>(i + 1), i < 7 ? 1.0 : 9.0;
  EvaluatorOptions o = with_store(aborted_store, 1);
  o.batch_size = 7;
  EXPECT_THROW(Evaluator(Model(Aborting{}), o).evaluate(y), EvaluationAborted);
  const auto kept = aborted_store->models().at(0);
  EXPECT_EQ(kept.evaluations, 4u);  // the first chunk's 4 good designs
  EXPECT_EQ(kept.failed, 0u);
}

TEST(EvaluatorWithStore, AnotherIdentityIsAnotherModel) {
  test::TempDir dir;
  const auto store = EvaluationStore::open(dir / "e.sqlite", StoreAccess::read_write);
  const Matrix x = designs(10);
  CountingModel a;
  Evaluator(Model(a), with_store(store, 1)).evaluate(x);
  CountingModel b;
  EvaluatorOptions o = with_store(store, 1);
  o.model_identity = "test:counting-edited";
  Evaluator(Model(b), o).evaluate(x);
  EXPECT_EQ(b.computed->load(), 10u);
  EXPECT_EQ(store->models().size(), 2u);
  EvaluatorOptions missing = with_store(store, 1);
  missing.model_identity.clear();
  EXPECT_FALSE(missing.IsValid());
}

// The identity of a problem's model changes with what its results depend on
// (the model's table, the files it names, the constants) and not with the
// requirements or the workflow.
TEST(ProblemStore, ModelIdentityFollowsWhatTheResultsDependOn) {
  test::TempDir dir;
  dir.write("sim.sh", "#!/bin/sh\necho one\n");
  auto problem = [&](const std::string& constant, const std::string& limit) {
    return load_problem(dir.write(
        "p.toml",
        "[problem]\nname = \"p\"\n[model]\ntype = \"command\"\ncommand = \"sh sim.sh {input} {output}\"\n[constants]\nk = " +
            constant + "\n[[variable]]\nname = \"x\"\nlower = 0\nupper = 1\n[[qoi]]\nname = \"y\"\n[[requirement]]\nqoi = \"y\"\nmax = " +
            limit + "\n"));
  };
  const std::string base = model_identity(problem("1", "2").problem);
  // An expression model's formulas are in [[qoi]]: editing one is another model.
  const std::string expr = "[problem]\nname = \"p\"\n[model]\ntype = \"expression\"\n[[variable]]\nname = \"x\"\nlower = 0\n"
                           "upper = 1\n[[qoi]]\nname = \"y\"\nexpression = ";
  EXPECT_NE(model_identity(load_problem(dir.write("e.toml", expr + "\"2*x\"\n")).problem),
            model_identity(load_problem(dir.write("e.toml", expr + "\"3*x\"\n")).problem));
  EXPECT_EQ(base.rfind("command:", 0), 0u) << base;
  EXPECT_EQ(model_identity(problem("1", "3").problem), base);  // a requirement: the same results
  EXPECT_NE(model_identity(problem("1.5", "2").problem), base);
  dir.write("sim.sh", "#!/bin/sh\necho two\n");  // the script the command names
  EXPECT_NE(model_identity(problem("1", "2").problem), base);
}

TEST(ProblemStore, StoreSectionIsCheckedAtItsKeys) {
  test::TempDir dir;
  const std::string head = "[problem]\nname = \"p\"\n[model]\ntype = \"expression\"\n";
  const std::string tail = "[[variable]]\nname = \"x\"\nlower = 0\nupper = 1\n[[qoi]]\nname = \"y\"\nexpression = \"x\"\n";
  try {
    const auto lp = load_problem(dir.write("p.toml", head + "[store]\nenabled = 3\n" + tail));
    read_store_settings(lp.problem);
    FAIL() << "enabled = 3 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("enabled"), std::string::npos) << e.what();
  }
  const auto lp = load_problem(dir.write("p.toml", head + "[store]\nenabled = true\nfile = \"s.sqlite\"\n" + tail));
  const StoreSettings s = read_store_settings(lp.problem);
  EXPECT_EQ(s.enabled, std::optional<bool>(true));
  EXPECT_EQ(s.file, dir.path() / "s.sqlite");
  // Enabled for a cheap model by the section; the file from the section.
  const auto store = open_problem_store(lp, "", "");
  ASSERT_TRUE(store);
  EXPECT_EQ(store->path(), dir.path() / "s.sqlite");
}

}  // namespace
}  // namespace solspace
