// `mpirun -np N rolldem run` (docs/mpi.md), ROLLDEM_MPI builds only: the MPI session and the
// communicator every Simulation of the run shares, and what the ranks other than 0 do with the
// files every rank computes alike: they write them into a scratch folder of their own (removed at
// the end), seeded with the packs of the real output folder so that every rank makes the same
// reuse decisions, and their messages go to a log there. An error on any rank aborts them all.
#pragma once
#include "parallel/mpi_context.hpp"

#include <memory>
#include <string>
#include <vector>

namespace rolldem {

class MpiRun {
public:
  MpiRun(int& argc, char**& argv);
  ~MpiRun();
  MpiRun(const MpiRun&) = delete;
  MpiRun& operator=(const MpiRun&) = delete;

  parallel::Communicator& comm() { return *comm_; }
  int rank() const { return session_.rank(); }
  int size() const { return session_.size(); }
  //! Rank 0: `out_dir` itself; the others: their scratch folder, holding copies of the files
  //! `seed_files` (paths relative to out_dir) that exist there.
  std::string output_folder(const std::string& out_dir, const std::vector<std::string>& seed_files);
  //! Prints `message` (on rank 0 as it is, on the others prefixed "rank k: " to the original
  //! stderr) and aborts every rank with `status`.
  [[noreturn]] void fail(int status, const std::string& message);

private:
  parallel::MpiSession session_;
  std::unique_ptr<parallel::MpiCommunicator> comm_;
  std::string scratch_;
  int stderr_fd_ = -1; // the original stderr of a rank > 0
};

} // namespace rolldem
