//! The MPI session of a run (built only with ROLLDEM_MPI; the one place MPI is initialised).
//! Everything MPI-free (the decomposition, ghost plans, packing) is in the other parallel/ files.
#pragma once
#include "parallel/communicator.hpp"

#include <string>
#include <vector>

namespace rolldem::parallel {

//! The MPI library, as `rolldem --version` names it ("Open MPI v4.1.4 (MPI 3.1)"); callable
//! before MPI_Init.
std::string mpi_library_version();

//! Initialises MPI on construction (unless it is already) and finalises it on destruction when it
//! initialised it; rank and size of MPI_COMM_WORLD.
class MpiSession {
public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

private:
  int rank_ = 0, size_ = 1;
  bool finalize_ = false;
};

//! One exchange with the adjacent ranks on MPI_COMM_WORLD (a ghost update, or a migration):
//! neighbors ascending, and rank r lists s exactly when s lists r (adjacency is symmetric);
//! `send` holds the rows for neighbors[k] at send_offset[k] * width .., each `width` doubles
//! (a packed host buffer: parallel/ghost_plan.hpp). First the row counts, then the rows: every
//! message nonblocking, posted at once, then waited for.
ReceivedRows exchange_rows(const std::vector<int>& neighbors, const std::vector<int>& send_offset,
                           const double* send, int width);

//! Sum of a value over all ranks (the reductions of docs/mpi.md: one per output row).
long sum_over_ranks(long value);
//! Every rank's value, on every rank, in rank order.
std::vector<long> gather_all(long value);

//! The Communicator of MPI_COMM_WORLD (parallel/communicator.hpp).
class MpiCommunicator final : public Communicator {
public:
  MpiCommunicator();
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  ReceivedRows exchange(const std::vector<int>& neighbors, const std::vector<int>& send_offset,
                        const double* send, int width) override;
  void exchange_known(const std::vector<int>& neighbors, const std::vector<int>& send_offset,
                      const double* send, const std::vector<int>& recv_offset, double* recv,
                      int width) override;
  double max(double value) override;
  double sum(double value) override;
  long sum(long value) override;
  std::vector<double> all_rows(const std::vector<double>& mine, int width) override;
  std::vector<long> all_values(long value) override;

private:
  int rank_ = 0, size_ = 1;
};

} // namespace rolldem::parallel
