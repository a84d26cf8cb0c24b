//! What the sub-domains of a run say to each other (docs/mpi.md), as an interface: MPI-free, so
//! parallel/sub_domain_run.hpp compiles (and links) without MPI; parallel/mpi_context.cpp
//! implements it over MPI_COMM_WORLD. Every call is collective over the ranks that exchange:
//! each rank makes the same calls in the same order.
#pragma once
#include <vector>

namespace rolldem::parallel {

//! Rows received from the adjacent ranks: neighbors[k]'s rows are
//! rows[offset[k] * width .. offset[k + 1] * width).
struct ReceivedRows {
  std::vector<int> offset;
  std::vector<double> rows;
};

class Communicator {
public:
  virtual ~Communicator() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  //! One exchange with the adjacent ranks (neighbors ascending; r lists s exactly when s lists
  //! r): `send` holds the rows for neighbors[k] at send_offset[k] * width .., `width` doubles
  //! each. The counts first, then the rows (a migration, a ghost plan's first exchange).
  virtual ReceivedRows exchange(const std::vector<int>& neighbors,
                                const std::vector<int>& send_offset, const double* send,
                                int width) = 0;
  //! The same when every count is known from an earlier exchange (the ghost updates of every
  //! step): one round of messages, into recv (recv_offset as ReceivedRows::offset).
  virtual void exchange_known(const std::vector<int>& neighbors,
                              const std::vector<int>& send_offset, const double* send,
                              const std::vector<int>& recv_offset, double* recv, int width) = 0;
  virtual double max(double value) = 0;
  virtual double sum(double value) = 0;
  virtual long sum(long value) = 0;
  //! Every rank's rows (width doubles each), concatenated in rank order, on every rank.
  virtual std::vector<double> all_rows(const std::vector<double>& mine, int width) = 0;
  //! Every rank's value, in rank order.
  virtual std::vector<long> all_values(long value) = 0;
};

} // namespace rolldem::parallel
