//! The MPI session (mpi_context.hpp).
#include "parallel/mpi_context.hpp"

#include <mpi.h>

#include <stdexcept>

namespace rolldem::parallel {

std::string mpi_library_version() {
  char text[MPI_MAX_LIBRARY_VERSION_STRING];
  int length = 0;
  MPI_Get_library_version(text, &length);
  std::string name(text, static_cast<std::size_t>(length));
  name = name.substr(0, name.find_first_of(",\n")); // "Open MPI v4.1.4, package: ..." -> name
  int version = 0, subversion = 0;
  MPI_Get_version(&version, &subversion);
  return name + " (MPI " + std::to_string(version) + "." + std::to_string(subversion) + ")";
}

MpiSession::MpiSession(int& argc, char**& argv) {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) {
    MPI_Init(&argc, &argv);
    finalize_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalize_ && !finalized)
    MPI_Finalize();
}

namespace {
constexpr int kCountTag = 2701, kRowsTag = 2702;

void check(int status, const char* what) {
  if (status != MPI_SUCCESS)
    throw std::runtime_error(std::string("MPI: ") + what + " failed");
}
} // namespace

ReceivedRows exchange_rows(const std::vector<int>& neighbors, const std::vector<int>& send_offset,
                           const double* send, int width) {
  const int n = static_cast<int>(neighbors.size());
  std::vector<int> send_count(n), recv_count(n);
  std::vector<MPI_Request> req(2 * static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    send_count[k] = send_offset[k + 1] - send_offset[k];
    check(
        MPI_Irecv(&recv_count[k], 1, MPI_INT, neighbors[k], kCountTag, MPI_COMM_WORLD, &req[2 * k]),
        "MPI_Irecv");
    check(MPI_Isend(&send_count[k], 1, MPI_INT, neighbors[k], kCountTag, MPI_COMM_WORLD,
                    &req[2 * k + 1]),
          "MPI_Isend");
  }
  check(MPI_Waitall(2 * n, req.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
  ReceivedRows out;
  out.offset.assign(n + 1, 0);
  for (int k = 0; k < n; ++k)
    out.offset[k + 1] = out.offset[k] + recv_count[k];
  out.rows.resize(static_cast<std::size_t>(out.offset[n]) * width);
  for (int k = 0; k < n; ++k) {
    check(MPI_Irecv(out.rows.data() + static_cast<std::size_t>(out.offset[k]) * width,
                    recv_count[k] * width, MPI_DOUBLE, neighbors[k], kRowsTag, MPI_COMM_WORLD,
                    &req[2 * k]),
          "MPI_Irecv");
    check(MPI_Isend(send + static_cast<std::size_t>(send_offset[k]) * width, send_count[k] * width,
                    MPI_DOUBLE, neighbors[k], kRowsTag, MPI_COMM_WORLD, &req[2 * k + 1]),
          "MPI_Isend");
  }
  check(MPI_Waitall(2 * n, req.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
  return out;
}

long sum_over_ranks(long value) {
  long sum = 0;
  check(MPI_Allreduce(&value, &sum, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD), "MPI_Allreduce");
  return sum;
}

std::vector<long> gather_all(long value) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  std::vector<long> out(size);
  check(MPI_Allgather(&value, 1, MPI_LONG, out.data(), 1, MPI_LONG, MPI_COMM_WORLD),
        "MPI_Allgather");
  return out;
}

MpiCommunicator::MpiCommunicator() {
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

ReceivedRows MpiCommunicator::exchange(const std::vector<int>& neighbors,
                                       const std::vector<int>& send_offset, const double* send,
                                       int width) {
  return exchange_rows(neighbors, send_offset, send, width);
}

void MpiCommunicator::exchange_known(const std::vector<int>& neighbors,
                                     const std::vector<int>& send_offset, const double* send,
                                     const std::vector<int>& recv_offset, double* recv, int width) {
  const int n = static_cast<int>(neighbors.size());
  std::vector<MPI_Request> req(2 * static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    check(MPI_Irecv(recv + static_cast<std::size_t>(recv_offset[k]) * width,
                    (recv_offset[k + 1] - recv_offset[k]) * width, MPI_DOUBLE, neighbors[k],
                    kRowsTag, MPI_COMM_WORLD, &req[2 * k]),
          "MPI_Irecv");
    check(MPI_Isend(send + static_cast<std::size_t>(send_offset[k]) * width,
                    (send_offset[k + 1] - send_offset[k]) * width, MPI_DOUBLE, neighbors[k],
                    kRowsTag, MPI_COMM_WORLD, &req[2 * k + 1]),
          "MPI_Isend");
  }
  check(MPI_Waitall(2 * n, req.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
}

double MpiCommunicator::max(double value) {
  double out = 0;
  check(MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce");
  return out;
}

double MpiCommunicator::sum(double value) {
  double out = 0;
  check(MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD), "MPI_Allreduce");
  return out;
}

long MpiCommunicator::sum(long value) {
  return sum_over_ranks(value);
}

std::vector<double> MpiCommunicator::all_rows(const std::vector<double>& mine, int width) {
  const std::vector<long> rows = gather_all(static_cast<long>(mine.size() / width));
  std::vector<int> count(rows.size()), offset(rows.size() + 1, 0);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    count[r] = static_cast<int>(rows[r]) * width;
    offset[r + 1] = offset[r] + count[r];
  }
  std::vector<double> out(static_cast<std::size_t>(offset.back()));
  check(MPI_Allgatherv(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, out.data(),
                       count.data(), offset.data(), MPI_DOUBLE, MPI_COMM_WORLD),
        "MPI_Allgatherv");
  return out;
}

std::vector<long> MpiCommunicator::all_values(long value) {
  return gather_all(value);
}

} // namespace rolldem::parallel
