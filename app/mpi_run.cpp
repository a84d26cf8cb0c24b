#include "app/mpi_run.hpp"

#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <unistd.h>

namespace rolldem {

MpiRun::MpiRun(int& argc, char**& argv)
    : session_(argc, argv), comm_(std::make_unique<parallel::MpiCommunicator>()) {}

MpiRun::~MpiRun() {
  if (!scratch_.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(scratch_, ec);
  }
}

std::string MpiRun::output_folder(const std::string& out_dir,
                                  const std::vector<std::string>& seed_files) {
  if (rank() == 0)
    return out_dir;
  char name[] = "/tmp/rolldem-rank-XXXXXX";
  if (!mkdtemp(name))
    fail(1, "cannot make a scratch folder in /tmp");
  scratch_ = name;
  namespace fs = std::filesystem;
  for (const auto& f : seed_files) {
    const fs::path from = fs::path(out_dir) / f;
    std::error_code ec;
    if (!fs::is_regular_file(from, ec))
      continue;
    const fs::path to = fs::path(scratch_) / f;
    fs::create_directories(to.parent_path(), ec);
    fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  }
  // Its messages repeat rank 0's: into the scratch log, the original stderr kept for errors.
  std::fflush(stderr);
  stderr_fd_ = dup(STDERR_FILENO);
  if (!std::freopen((scratch_ + "/stderr.log").c_str(), "w", stderr))
    fail(1, "cannot write " + scratch_ + "/stderr.log");
  return scratch_;
}

void MpiRun::fail(int status, const std::string& message) {
  if (rank() == 0 || stderr_fd_ < 0) {
    std::fprintf(stderr, "%s\n", message.c_str());
    std::fflush(stderr);
  } else {
    const std::string line = "rank " + std::to_string(rank()) + ": " + message + "\n";
    if (write(stderr_fd_, line.data(), line.size()) < 0) {
      // nowhere left to say it
    }
  }
  if (!scratch_.empty()) { // MPI_Abort runs no destructor
    std::error_code ec;
    std::filesystem::remove_all(scratch_, ec);
  }
  MPI_Abort(MPI_COMM_WORLD, status);
  std::_Exit(status);
}

} // namespace rolldem
