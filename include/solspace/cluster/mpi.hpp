#pragma once
// Evaluation across machines with MPI (docs/cluster.md). Under a launcher
// (mpirun, srun), rank 0 runs the command, the algorithm and the store; every
// other rank serves evaluations: it rebuilds the model from its problem file
// (and checks that it has rank 0's identity), evaluates the chunks it is
// handed on its own threads, and sends the results back. Started without a
// launcher, nothing here touches MPI: a plain single-process run.
#include <memory>

#include "solspace/models/cluster.hpp"

namespace solspace::cluster {

// True when a launcher started this process (OMPI_COMM_WORLD_SIZE, PMIX_RANK,
// PMI_RANK or PMI_SIZE is set).
bool started_by_launcher();

// The MPI session of one process, for main(): MPI_Init_thread when started by
// a launcher; at the end (any exit path of rank 0) the workers are stopped
// and MPI_Finalize is called.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  // Ranks other than 0: evaluate what rank 0 sends until it says stop;
  // returns the process's exit code.
  int serve();
  // Rank 0 of more than one rank: the other ranks as an EvaluationCluster
  // for EvaluatorOptions::cluster; nullptr otherwise.
  std::shared_ptr<EvaluationCluster> cluster() const;

 private:
  class Workers;
  bool initialized_ = false;
  int rank_ = 0;
  int size_ = 1;
  std::shared_ptr<Workers> workers_;
};

}  // namespace solspace::cluster
