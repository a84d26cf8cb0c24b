// `rolldem bench backends SCENE [--steps N] [--warmup N] [--threads LIST] [--pack FILE]
// [--variant NAME] [--out DIR]`: one piece of work on every backend built into this binary
// (Serial; OpenMP at each thread count of LIST; rolldem instantiates no device backend yet),
// each in a process of its own (a Kokkos process has one thread count). The work is the scene's
// wall-pushing stage from its saved pack when it has both, else the scene from its initial state
// with its first stage's physics. Each backend's final state is checked against Serial's;
// DIR/backends.csv gets one row per backend. With `--ranks LIST` (ROLLDEM_MPI builds), also
// Serial on each rank count of LIST under `mpirun -np R` (docs/mpi.md): one sub-domain per
// rank, one thread each; its state agrees with Serial's within round-off (a particle's contacts
// across ranks are summed in another order), not bit for bit.
#pragma once
#include <string>
#include <vector>

namespace rolldem {

struct BackendsCommand {
  std::string scene;
  std::string pack;    //!< default: the scene's saved pack in out/<scene name>/, if any
  std::string variant; //!< default: the scene's first [[variants]]
  std::string out = "out/bench_backends";
  long steps = 1000, warmup = 100;
  std::vector<int> threads; //!< OpenMP thread counts (default 1 .. all cores)
  std::vector<int> ranks;   //!< MPI rank counts of Serial runs (default none)
  std::string mpirun = "mpirun";
  // Worker (one backend, internal)
  std::string backend, state;
  int worker_threads = 1;
};

//! The parent: every backend, the table, backends.csv. Exit 0 when all agree with Serial.
int run_backends_command(const BackendsCommand& command, const std::string& self);
//! One backend in this process (Kokkos initialised with worker_threads): prints "key value".
int run_backends_worker(int& argc, char**& argv, const BackendsCommand& command);

} // namespace rolldem
