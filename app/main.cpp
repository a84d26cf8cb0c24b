// rolldem command line: `rolldem run SCENE.toml [--out DIR] [--backend B] [--threads N]
// [--resume DIR]`, `rolldem render PACK`, `rolldem validate`, `rolldem bench error-vs-time`,
// `rolldem bench backends SCENE`, `rolldem import lammps-data FILE --out PACK` (docs/running.md;
// how long each takes: docs/timings.md).
// Exit status: 0 done, 1 run-time error, 2 bad input (scene, pack, a damaged or foreign
// checkpoint, series.csv or .pvd file on --resume), 3 stopped by the run-time watchdog (the last
// good state in failure_state.csv), 128 + signal when stopped by SIGINT (130) or SIGTERM (143)
// after writing a checkpoint; `rolldem validate` exits 1 when a case is out of its tolerance.
#include "backends_command.hpp"
#include "error_vs_time_command.hpp"
#include "import_command.hpp"
#include "interrupt.hpp"
#include "kernels/checkpoint.hpp"
#include "kernels/kokkos_session.hpp"
#include "parallel/launched_ranks.hpp"
#ifdef ROLLDEM_WITH_MPI
#include "mpi_run.hpp"
#endif
#include "render_command.hpp"
#include "run_checkpoint.hpp"
#include "run_driver.hpp"
#include "scene/pack_jitter.hpp"
#include "scene/scene.hpp"
#include "validate_command.hpp"
#include "version_info.hpp"
#include "wait_policy.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <thread>

namespace {

// The backends rolldem instantiates (kernels/CMakeLists.txt), the default first: the fastest on
// large scenes.
std::vector<std::string> available_backends() {
  std::vector<std::string> b;
#ifdef KOKKOS_ENABLE_CUDA
  b.push_back("cuda");
#endif
#ifdef KOKKOS_ENABLE_OPENMP
  b.push_back("openmp");
#endif
  b.push_back("serial");
  return b;
}

// --backend NAME: one of this build's, or a message that says which are built and, for a device
// backend this build lacks, how to get one.
CLI::Validator backend_check(const std::vector<std::string>& backends) {
  return CLI::Validator(
      [backends](std::string& b) -> std::string {
        if (std::find(backends.begin(), backends.end(), b) != backends.end())
          return "";
        const std::string built = CLI::detail::join(backends, ", ");
        if (b == "cuda")
          return "this rolldem is built without the CUDA backend (built in: " + built +
                 "); a CUDA build needs a Kokkos with CUDA: scripts/check_cuda_build.sh, "
                 "scripts/gpu_run.sh (docs/running.md, \"GPU\")";
        return "\"" + b + "\" is not a backend (built in: " + built + ")";
      },
      "BACKEND");
}

// A command's own status, or the documented one for what it throws: 2 for a bad scene, 1 else.
template <class Command>
int exit_status_of(Command command) {
  try {
    return command();
  } catch (const rolldem::scene::SceneError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

} // namespace

int main(int argc, char** argv) {
#ifdef KOKKOS_ENABLE_OPENMP
  rolldem::default_to_passive_waits(argv); // before anything else: it may re-execute
#endif
  CLI::App app{"rolldem: discrete element method for granular media with rolling friction\n"
               "(Kokkos kernels; see docs/scene-file.md for the scene format)"};
  app.require_subcommand(1);
  app.set_version_flag(
      "--version", [] { return rolldem::version_text(); },
      "Version, git commit, Kokkos version, backends, default precision");

  std::string scene_path, out_dir, backend;
  int threads = 0;
  bool quiet = false;
  const auto backends = available_backends();
  auto* run = app.add_subcommand("run", "Run a scene file and write series.csv and summary.json");
  run->add_option("scene", scene_path, "Scene file (TOML)")->required()->check(CLI::ExistingFile);
  run->add_option("--out", out_dir, "Output folder (default out/<scene name>/)");
  run->add_option("--backend", backend,
                  "Kokkos backend: " + CLI::detail::join(backends, ", ") +
                      " (default: " + backends.front() +
                      " for scenes of 2000 particles or more, where it is the fastest; serial "
                      "below, where thread start-up costs more than it saves)")
      ->check(backend_check(backends));
  run->add_option("--threads", threads, "Threads for the OpenMP backend (default: all cores)")
      ->check(CLI::PositiveNumber);
  run->add_flag("--quiet", quiet, "No progress line");
  run->footer("Exit status: 0 done; 2 bad scene file or options (file:line:column: key: what); "
              "3 stopped by the run-time watchdog (the message names step, particle, quantity "
              "and likely cause; the last good state is saved as failure_state.csv in the output "
              "folder); 1 any other error.");
  bool quick = false, shared_only = false, no_watchdog = false;
  std::string only_variant;
  run->add_flag("--shared-only", shared_only,
                "With [[variants]]: run only the stages up to the saved pack");
  run->add_option("--variant", only_variant,
                  "With [[variants]]: run only this variant, from the pack a previous run saved "
                  "in the output folder (variants can so run side by side)");
  bool repack = false;
  run->add_flag("--repack", repack,
                "With [[variants]]: run the packing stages even when the output folder holds a "
                "pack made from the same ones (by default that pack is reused)");
  int ensemble = 1;
  double jitter = rolldem::scene::kDefaultJitter;
  run->add_option("--ensemble", ensemble,
                  "With [[variants]]: push each variant from N packs, the saved one and N-1 "
                  "copies jittered by --jitter (seeds 1..N-1), and write each variant's "
                  "ensemble.csv (peak P mean and sd) and ensemble_series.csv (mean P curve)")
      ->check(CLI::PositiveNumber);
  run->add_option("--jitter", jitter,
                  "Ensemble members' jitter: each centre coordinate moves by a uniform amount "
                  "in [-A, A] m (default 1e-9)")
      ->check(CLI::NonNegativeNumber);
  std::string ensemble_packs = "jittered";
  run->add_option("--ensemble-packs", ensemble_packs,
                  "Ensemble members' packs: 'jittered' copies of the saved pack (the push's chaos "
                  "from one pack), or 'independent' deposits from [generate] seed + k, made by "
                  "the packing stages in OUT/pack_<k>/ (the spread between packs as well; "
                  "docs/results.md)")
      ->check(CLI::IsMember({"jittered", "independent"}));
  run->add_flag("--quick", quick,
                "Apply the scene's [quick] overlay (coarser documented settings, same outputs)");
  std::string resume_dir;
  run->add_option("--resume", resume_dir,
                  "Continue the interrupted run whose output folder is DIR from its last "
                  "checkpoint (same scene file and flags; results as if uninterrupted)")
      ->check(CLI::ExistingDirectory);
  bool from_previous = false;
  run->add_flag("--from-previous", from_previous,
                "With --resume: a run whose checkpoint.bin is damaged (its checksum fails) "
                "continues from the previous checkpoint, checkpoint.bin.prev (the damaged one is "
                "kept as checkpoint.bin.damaged)")
      ->needs("--resume");

  run->add_flag(
      "--no-watchdog", no_watchdog,
      "Switch the run-time watchdog off (only to measure its cost; see docs/scene-file.md)");

  auto* info = app.add_subcommand("backends", "List the Kokkos backends built into this binary");

  rolldem::RenderCommand rc;
  auto* render =
      app.add_subcommand("render", "Render a saved state (pack file) to one PNG, without running");
  render->add_option("pack", rc.pack, "Pack file (e.g. out/retaining_wall/psi30/final.csv)")
      ->required()
      ->check(CLI::ExistingFile);
  render->add_option("--scene", rc.scene, "Scene file: its [render] settings, walls and materials")
      ->check(CLI::ExistingFile);
  render
      ->add_option(
          "--reference", rc.reference,
          "Pack of the reference state for displacements and layers (e.g. the initial pack)")
      ->check(CLI::ExistingFile);
  render->add_option("--field", rc.field, "layers ux uy uz u speed omega material");
  render->add_option("--colormap", rc.colormap, "gray viridis");
  render->add_option("--width", rc.width, "Image width [px]")->check(CLI::PositiveNumber);
  render->add_option("--height", rc.height, "Image height [px] (0 = from the view)");
  render->add_option("--out", rc.out, "PNG file (default PACK.<field>.png)");

  rolldem::ValidateCommand vc;
  auto* validate = app.add_subcommand(
      "validate", "Run the exact-answer cases (docs/validation.md): a table and DIR/validate.json");
  validate->add_option("--out", vc.out, "Output folder (default out/validate/)");
  validate->add_option("--backend", vc.backend, "Kokkos backend (default serial)")
      ->check(backend_check(backends));
  validate->add_option("--threads", vc.threads, "Threads for the OpenMP backend (default 1)")
      ->check(CLI::PositiveNumber);
  validate
      ->add_option("--dt-fraction", vc.dt_fraction,
                   "Time step in Rayleigh times (default 0.2, the scene default): to see what "
                   "another step costs against the same tolerances")
      ->check(CLI::PositiveNumber);
  validate->footer("Exit status: 0 every case within its tolerance; 1 one is not; 2 bad options.");

  rolldem::ErrorVsTimeCommand ec;
  auto* bench = app.add_subcommand("bench", "Benchmarks (docs/validation.md)");
  bench->require_subcommand(1);
  auto* evt = bench->add_subcommand(
      "error-vs-time", "Run time against error of every case at every setting of the sweep: "
                       "error_vs_time.csv, error_vs_time.md and bench_error_vs_time.png in DIR");
  evt->add_flag("--quick", ec.quick, "The coarser documented sweep (its time: docs/timings.md)");
  evt->add_option("--out", ec.out, "Output folder (default out/bench_error_vs_time/)");
  evt->add_option("--threads", ec.threads,
                  "OpenMP threads of the retaining-wall runs (default: all cores)")
      ->check(CLI::PositiveNumber);
  evt->add_option("--wall-scene", ec.wall_scene,
                  "Scene of the retaining-wall case (default "
                  "examples/validation/retaining_wall_mid.toml)")
      ->check(CLI::ExistingFile);
  bool no_wall = false;
  evt->add_flag("--no-wall", no_wall, "Only the small cases (seconds)");

  rolldem::BackendsCommand bc;
  auto* bb = bench->add_subcommand(
      "backends", "One scene on every backend built in (each in its own process): speed, "
                  "speed-up, agreement with Serial; DIR/backends.csv");
  bb->add_option("scene", bc.scene, "Scene file (TOML)")->required()->check(CLI::ExistingFile);
  bb->add_option("--steps", bc.steps, "Timed steps (default 1000)")->check(CLI::PositiveNumber);
  bb->add_option("--warmup", bc.warmup, "Steps before timing (default 100)");
  bb->add_option("--threads", bc.threads, "OpenMP thread counts, e.g. 1,2 (default 1 .. all cores)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  bb->add_option("--pack", bc.pack,
                 "Pack to push from (default: the scene's saved pack in out/<scene name>/)")
      ->check(CLI::ExistingFile);
  bb->add_option("--variant", bc.variant, "Variant of the push (default: the first)");
  bb->add_option("--out", bc.out, "Output folder (default out/bench_backends/)");
  bb->add_option("--ranks", bc.ranks,
                 "MPI rank counts of Serial runs, e.g. 2,4, under mpirun (ROLLDEM_MPI builds)")
      ->delimiter(',')
      ->check(CLI::Range(2, 1 << 20));
  bb->add_option("--mpirun", bc.mpirun, "The MPI launcher for --ranks (default mpirun)");
  bb->footer("The work: the scene's wall-pushing stage from its saved pack when it has both, "
             "else the scene from its initial state. Every backend must agree with Serial bit "
             "for bit (Serial and OpenMP; no device backend is instantiated yet). Exit status: "
             "0 all agree; 1 one does not or failed; 2 bad options.");
  auto* bw = bench->add_subcommand("backends-worker", "")->group(""); // one backend (internal)
  bw->add_option("scene", bc.scene)->required();
  bw->add_option("--backend", bc.backend)->required();
  bw->add_option("--worker-threads", bc.worker_threads);
  bw->add_option("--steps", bc.steps);
  bw->add_option("--warmup", bc.warmup);
  bw->add_option("--state", bc.state)->required();
  bw->add_option("--pack", bc.pack);
  bw->add_option("--variant", bc.variant);

  rolldem::ImportLammpsCommand ic;
  auto* import_cmd =
      app.add_subcommand("import", "Convert another code's particle file into a pack");
  import_cmd->require_subcommand(1);
  auto* lammps = import_cmd->add_subcommand(
      "lammps-data", "A LAMMPS data file (write_data) of atom_style sphere or granular into a "
                     "pack, and on stdout the scene TOML that loads it (docs/running.md)");
  lammps->add_option("file", ic.file, "LAMMPS data file")->required()->check(CLI::ExistingFile);
  lammps->add_option("--out", ic.out, "Pack file to write (e.g. pack.csv)")->required();
  lammps
      ->add_option("--atom-style", ic.atom_style,
                   "sphere or granular (the same columns): needed when the Atoms line does not "
                   "say it ('Atoms # sphere')")
      ->check(CLI::IsMember({"sphere", "granular"}));
  lammps
      ->add_option("--material-names", ic.material_names,
                   "Material names of atom types 1..N, e.g. glass,steel (default: the Atom Type "
                   "Labels, else type1, type2, ...)")
      ->delimiter(',');
  auto* scale = lammps
                    ->add_option("--scale", ic.scale,
                                 "Length of the file's distance unit in m: positions, diameters, "
                                 "the box and velocities are multiplied by it (default 1)")
                    ->check(CLI::PositiveNumber);
  lammps
      ->add_option("--density-scale", ic.density_scale,
                   "Density of the file's density unit in kg/m^3 (default 1; 1000 for g/cm^3)")
      ->check(CLI::PositiveNumber);
  lammps
      ->add_option("--periodic", ic.periodic,
                   "Periodic axes, e.g. x,y (default: those along which an atom has a non-zero "
                   "image flag)")
      ->delimiter(',')
      ->check(CLI::IsMember({"x", "y", "z"}));
  lammps->footer("Exit status: 0 pack written; 2 bad file or options (FILE:LINE: what), nothing "
                 "written; 1 any other error.");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  if (*lammps) {
    ic.scale_given = scale->count() > 0;
    return exit_status_of([&] { return rolldem::run_import_lammps_command(ic); });
  }
  if (*info) {
    for (const auto& b : backends)
      std::printf("%s\n", b.c_str());
    return 0;
  }
  if (*validate) {
    if (vc.backend == "serial")
      vc.threads = 1;
    rolldem::KokkosSession kokkos(vc.threads);
    return exit_status_of([&] { return rolldem::run_validate_command(vc); });
  }
  if (*bw)
    return rolldem::run_backends_worker(argc, argv, bc);
  if (*bb) {
    std::error_code ec;
    const std::string self = std::filesystem::read_symlink("/proc/self/exe", ec).string();
    if (ec) {
      std::fprintf(stderr, "error: cannot find the rolldem executable (/proc/self/exe)\n");
      return 1;
    }
    return exit_status_of([&] { return rolldem::run_backends_command(bc, self); });
  }
  if (*evt) {
    ec.wall = !no_wall;
    rolldem::KokkosSession kokkos(ec.threads);
    return exit_status_of([&] { return rolldem::run_error_vs_time_command(ec); });
  }
  if (*render) {
    rolldem::KokkosSession kokkos(1);
    return rolldem::run_render_command(rc);
  }

  rolldem::scene::Scene scene;
  try {
    scene = rolldem::scene::parse_scene_file(scene_path, quick);
  } catch (const rolldem::scene::SceneError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  // Started on several ranks (mpirun -np N): one sub-domain per rank (docs/mpi.md). What the
  // decomposed run cannot do yet is refused here, before anything is written.
  const int ranks = rolldem::parallel::launched_ranks();
  if (ranks > 1) {
    std::string refused;
#ifndef ROLLDEM_WITH_MPI
    refused = "this rolldem is built without MPI (ROLLDEM_MPI=OFF)";
#endif
    if (!refused.empty()) {
      std::fprintf(stderr,
                   "error: rolldem run on %d MPI ranks: %s (docs/mpi.md); run it on one "
                   "rank\n",
                   ranks, refused.c_str());
      return 2;
    }
  }
  if (backend.empty())
    backend = scene.particles.size() >= 2000 ? backends.front() : "serial";
  if (backend == "serial")
    threads = 1;
  if (threads == 0) // on several ranks of one machine, its cores shared among them
    threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / ranks);
  if (!resume_dir.empty()) {
    if (!out_dir.empty() && std::filesystem::path(out_dir).lexically_normal() !=
                                std::filesystem::path(resume_dir).lexically_normal()) {
      std::fprintf(stderr, "error: --out %s and --resume %s name different folders\n",
                   out_dir.c_str(), resume_dir.c_str());
      return 2;
    }
    out_dir = resume_dir;
  }
  if (out_dir.empty())
    out_dir = "out/" + scene.name;

#ifdef ROLLDEM_WITH_MPI
  std::unique_ptr<rolldem::MpiRun> mpi; // before Kokkos: finalised after it
  if (ranks > 1) {
    mpi = std::make_unique<rolldem::MpiRun>(argc, argv);
    // The packs the run may reuse, so that every rank decides alike; resuming, every file it
    // reads back (checkpoints, series.csv, .pvd and VTK frames), so that every rank resumes alike
    // (the PNG frames only rank 0 draws and reads).
    std::vector<std::string> seeds;
    for (const auto& st : scene.stages)
      if (!st.save_pack.empty()) {
        seeds.push_back(st.save_pack);
        for (int k = 1; k < ensemble; ++k)
          seeds.push_back("pack_" + std::to_string(k) + "/" + st.save_pack);
      }
    if (!resume_dir.empty() && std::filesystem::is_directory(out_dir)) {
      namespace fs = std::filesystem;
      for (const auto& e : fs::recursive_directory_iterator(out_dir))
        if (e.is_regular_file() && e.path().extension() != ".png")
          seeds.push_back(fs::relative(e.path(), out_dir).string());
    }
    out_dir = mpi->output_folder(out_dir, seeds);
  }
#endif
  // Implausible magnitudes (a unit slip?) are warnings, not errors: printed (by rank 0), then run.
  bool print_warnings = true;
#ifdef ROLLDEM_WITH_MPI
  print_warnings = !mpi || mpi->rank() == 0;
#endif
  if (print_warnings)
    for (const auto& w : scene.warnings)
      std::fprintf(stderr, "warning: %s\n", w.c_str());
  rolldem::KokkosSession kokkos(threads);
  rolldem::RunOptions options{out_dir, backend, threads, !quiet, shared_only, only_variant};
#ifdef ROLLDEM_WITH_MPI
  if (mpi) {
    options.comm = &mpi->comm();
    options.draws = mpi->rank() == 0;
    options.watchdog = false; // its verdicts are per rank (docs/mpi.md)
    if (mpi->rank() == 0)
      std::fprintf(stderr,
                   "rolldem: %d MPI ranks, one sub-domain each; the watchdog is off on "
                   "several ranks (docs/mpi.md)\n",
                   ranks);
  }
  // An error on one rank would leave the others waiting in a collective: it stops them all.
  auto fail = [&](int status, const std::string& message) {
    if (mpi)
      mpi->fail(status, message);
    std::fprintf(stderr, "%s\n", message.c_str());
    return status;
  };
#else
  auto fail = [&](int status, const std::string& message) {
    std::fprintf(stderr, "%s\n", message.c_str());
    return status;
  };
#endif
  options.watchdog = options.watchdog && !no_watchdog;
  options.resume = !resume_dir.empty();
  options.from_previous = from_previous;
  options.repack = repack;
  options.ensemble = ensemble;
  options.jitter = jitter;
  options.independent_packs = ensemble_packs == "independent";
  rolldem::install_interrupt_handlers();
  try {
    options.scene_hash = rolldem::scene_file_hash(scene_path, quick);
#ifdef KOKKOS_ENABLE_CUDA
    if (backend == "cuda") {
      options.threads = 1; // one device; its host threads are the host backend's business
      rolldem::run_scene<Kokkos::Cuda>(scene, options);
    } else
#endif
#ifdef KOKKOS_ENABLE_OPENMP
        if (backend == "openmp") {
      options.threads = Kokkos::OpenMP().concurrency(); // public in 3.4 (static) and 4.x
      rolldem::run_scene<Kokkos::OpenMP>(scene, options);
    } else
#endif
      rolldem::run_scene<Kokkos::Serial>(scene, options);
  } catch (const rolldem::Interrupted& e) {
    std::string again = "rolldem run " + scene_path + " --resume " + out_dir;
    if (quick)
      again += " --quick";
    if (!only_variant.empty())
      again += " --variant " + only_variant;
    if (shared_only)
      again += " --shared-only";
    if (ensemble > 1) {
      char j[64];
      std::snprintf(j, sizeof j, " --ensemble %d --jitter %.17g", ensemble, jitter);
      again += j;
      again += " --ensemble-packs " + ensemble_packs;
    }
    // The same backend and thread count continue bit for bit (docs/scene-file.md).
    again += " --backend " + backend;
    if (backend != "serial")
      again += " --threads " + std::to_string(options.threads);
    std::fprintf(stderr, "rolldem: %s\nrolldem: continue with: %s\n", e.what(), again.c_str());
    return e.exit_status();
  } catch (const rolldem::scene::SceneError& e) {
    return fail(2, std::string("error: ") + e.what());
  } catch (const rolldem::WatchdogError& e) {
    return fail(3, std::string("error: ") + e.what());
  } catch (const rolldem::checkpoint::Error& e) {
    return fail(2, std::string("error: ") + e.what());
  } catch (const std::exception& e) {
    return fail(1, std::string("error: ") + e.what());
  }
  return 0;
}
