// fdem run: reads a scene and hands it to the run of its model (particle_run, hybrid_run,
// fem_plate_run, wave_run).
#include "apps/commands/command_line.h"
#include "apps/commands/commands.h"
#include "apps/commands/fem_plate_run.h"
#include "apps/commands/hybrid_run.h"
#include "apps/commands/particle_run.h"
#include "apps/commands/run_checkpoints.h"
#include "apps/input/scene_parameters.h"
#include "common/errors.h"
#include "common/results_columns.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace fdem::app {

const char* const run_help =
    R"(usage: fdem run SCENE.prm [--output DIR] [--set "Section/entry=value"]... [--threads N]
                [--quiet]
       fdem run --resume DIR [--set "Solver/threads=N"] [--threads N] [--quiet]

Runs a scene: a tension test of a plate or of a lap joint (Scene/specimen) in the
bonded-particle model (Scene/model = dem), a static elastic test of a plate in the continuum
model (Scene/model = fem), or, in the hybrid model (Scene/model = hybrid: the lattice in the
Coupling section's region, elements elsewhere, a bridging-domain handshake in the overlap), a
plate's or a lap joint's tension test (a joint: particles over the lap or in a patch round each
bolt, each plate's far field and grip in elements) or the wave test (Scene/specimen = wave: a
pulse from the elements through the particles and out, Wave section). A joint has one bolt or a
pattern of them (Joint/bolt rows, bolt columns); each bolt is a free rigid body (shank and
washers) meeting the balls through frictional contact, the plates meet through contact in the
lap, and the deformation is measured across the lap (Loading/gauge length, centred on it).
dem: the lattice, its contact stiffness (the paper's Eq. 8 / Eq. 6), the bond strengths, the grips
and the time step come from the scene file. fem: the mesh (Mesh: generated, optionally refined
round a hole, or a gmsh file), the
element degree, the grip mode and the end displacement (Loading/max grip displacement; 0: 0.1 %
of the length). hybrid: the particle model's entries, and Coupling (region, overlap, elements,
weights, multipliers, rotations, the continuum's constants). `fdem template scene` prints every
entry with its help.

Writes to DIR (default results/<Scene/name>/):
  summary.json            peak load and stress (the moving grip's reaction), displacement at the
                          peak, the equilibrium peak (the mean of both grips' reactions over one
                          wave transit: the load carried in equilibrium) and the grips' imbalance
                          at the peak, initial stiffness, the first
                          bond to break (where, class, mode, load), broken bonds by class and mode
                          (and those still softening at the end, with a fracture energy), time
                          step, steps, wall time, the comparison with the scene's Reference, and
                          every input entry as read; performance (bond and contact updates per
                          second, peak memory); lap joints add joint (the bolt's tilt,
                          displacement and contacts, each bolt's load and share at the peak
                          beside the spring estimate, broken bonds by plate and by section,
                          cleavage split, each bolt's failure mode in each plate, the bolt
                          nearest the first break)
  load_displacement.csv   the load-displacement curve (its columns: the end of this text)
  broken_bonds.csv        every broken bond: step, midpoint, class, mode, interlaminar, load, plate
                          (0 lower, 1 upper; plates: 0)
  particles_final.csv     lap joints and hybrid plates: every ball's reference position, final
                          displacement, plate
  bolt_loads.csv          lap joints: each bolt's load over the run
  particles.xdmf          HDF5 snapshots (snapshots/*.h5) for ParaView: positions, displacements,
                          bond state (hybrid: and the mesh, with displacement, stress, alpha);
                          open particles.xdmf with the "XDMF Reader"
  load_displacement.png, damage_map.png   (Output/plots; needs Debian's python3-matplotlib);
                          lap joints also damage_top.png (each plate from above),
                          damage_side.png (the deformed joint from the side: its rotation) and
                          damage_sections.png (Output/longitudinal and transverse sections,
                          broken interlaminar bonds marked: delamination), bolt_loads.png
hybrid plates and joints write the same, and layout.png (which region is which); their summary.json adds
n_fe_dofs, n_overlap_particles, overlap_breaks (bonds broken inside the overlap: the particle
region is too small), coupling (region, overlap, elements, weights, multipliers, rotations, the
lattice's and the input's constants, the constraint residual), coupled_stable_step, the energy
balance, and the coupling's and the continuum's time. The wave test writes summary.json
(reflected_energy_fraction at the first overlap, second_overlap_reflected_fraction,
energy_drift) and energy.csv (the energy in the left elements, the particles and overlaps, the
right elements, per step).
fem writes summary.json (stiffness, gauge modulus, the stress concentration factor at a hole,
Lekhnitskii's value and that with Tan's finite-width factor, unknowns, CG iterations, wall time) and fem.xdmf / fem.h5 (displacement_m,
stress_*_Pa) for ParaView.

Several processes: under mpirun -np N (Debian's OpenMPI, the one deal.II links), Scene/model = fem
runs on the mesh distributed over the N processes in slabs along x (deal.II's fully distributed
triangulation, Trilinos' distributed matrix, CG and algebraic multigrid; one summary.json, one
parallel HDF5 file): its results those of one process to the solver's tolerance. A hybrid plate
or lap joint runs there too: process 0 holds the particles and the cells round the overlaps, the
others the rest of the continuum; it is the one-process run to the last bit, its snapshots'
meshes gathered onto process 0 (it writes no checkpoints there: Output/checkpoint interval must
be 0). The particle model and the wave test run on one process only: under mpirun with N > 1
they are refused.

Checkpoints (tension tests, Scene/model = dem or hybrid): with Output/checkpoint interval > 0 the run writes its whole
state to DIR/checkpoint/ (scene.prm: every entry as read; state.h5) every that many wall
seconds or steps (Output/checkpoint unit). SIGINT or SIGTERM (Ctrl-C, a batch system's
time limit) writes a checkpoint whatever the interval, then summary.json with
"status": "interrupted" and the results so far, and exits with 128 + the signal; a second
signal ends the run at once. fdem run --resume DIR goes on from the last checkpoint and ends
with the results an uninterrupted run gives, bit for bit (at any thread count: neither model's
sums depend on it). A completed run removes its checkpoint.

options:
  --output DIR   results directory
  --set S/E=V    override an entry (repeatable; with --resume only Solver/threads and
                 Output/progress interval, checkpoint interval, checkpoint unit, plots)
  --threads N    threads (of each process, under mpirun): --set Solver/threads=N
  --resume DIR   go on from DIR/checkpoint/ (the scene is read from there)
  --quiet        no progress lines on stderr
  -h, --help     this text

A requested time step above the stable one, or above the limit under the local damping (found by
Lanczos iteration in every run; hybrid: on the coupled pair, the constraint projected), is
refused with both numbers; an automatic Gershgorin step above
that limit falls back to the safety times it (said on stderr). A non-finite value stops the run
naming the step and the particle (exit status 1, summary.json says "status": "aborted").
)";

namespace {

/// The results directory is checked before any work: a path the file system cannot hold, or a
/// file where the directory should be, is refused here rather than after the run.
void check_output_directory(const std::filesystem::path& out, bool from_option) {
  const std::string entry = from_option ? "--output" : "results/<Scene/name>";
  const std::string shown =
      out.string().size() > 80 ? out.string().substr(0, 80) + "..." : out.string();
  constexpr std::size_t name_max = 255, path_max = 4000; // Linux: NAME_MAX, below PATH_MAX
  if (out.empty())
    throw InputError(entry + ": the results directory must not be empty");
  if (out.string().size() > path_max)
    throw InputError(entry + " = '" + shown + "': a path of " +
                     std::to_string(out.string().size()) + " characters, more than " +
                     std::to_string(path_max));
  for (const auto& part : out)
    if (part.string().size() > name_max)
      throw InputError(entry + " = '" + shown + "': a name of " +
                       std::to_string(part.string().size()) + " characters in it, more than " +
                       std::to_string(name_max));
  std::error_code ec;
  if (std::filesystem::exists(out, ec) && !std::filesystem::is_directory(out, ec))
    throw InputError(entry + " = '" + shown + "' exists and is not a directory");
}

} // namespace

namespace {

/// fdem run --resume DIR: the scene from DIR/checkpoint/scene.prm, with the few overrides that
/// leave the run's arithmetic as it was.
int resume_command(const CommandLine& cl,
                   const std::vector<input::ParameterOverride>& overrides,
                   bool quiet,
                   std::chrono::steady_clock::time_point start) {
  if (!cl.positional().empty())
    throw InputError("run --resume DIR takes no SCENE.prm (got '" + cl.positional().front() +
                     "'): the scene is the checkpoint's");
  if (cl.value("--output"))
    throw InputError("run --resume DIR takes no --output: the results go on in DIR");
  for (const auto& o : overrides) {
    const std::string path = (o.subsections.empty() ? "" : o.subsections.front() + "/") + o.entry;
    const bool allowed = path == "Solver/threads" || path == "Output/progress interval" ||
                         path == "Output/checkpoint interval" || path == "Output/checkpoint unit" ||
                         path == "Output/plots";
    if (!allowed || o.subsections.size() != 1)
      throw InputError("--set " + o.text +
                       ": a resumed run keeps its scene; only Solver/threads "
                       "and Output/progress interval, checkpoint interval, checkpoint unit and "
                       "plots may change");
  }
  const std::filesystem::path out = *cl.value("--resume");
  const std::filesystem::path scene_file = checkpoint_directory(out) / "scene.prm";
  if (!std::filesystem::is_regular_file(scene_file))
    throw InputError("--resume " + out.string() + ": no checkpoint there (" + scene_file.string() +
                     " is missing; a completed run removes its checkpoint)");
  const auto scene = input::SceneParameters::read(scene_file, overrides);
  if (scene.scene.model == input::Model::fem || scene.scene.specimen == input::Specimen::wave)
    throw InputError("--resume: the checkpoint's scene is not a tension test (Scene/model = " +
                     std::string(name(scene.scene.model)) + ", Scene/specimen = " +
                     std::string(name(scene.scene.specimen)) + "); only tension tests checkpoint");
  if (scene.scene.model == input::Model::hybrid)
    return run_hybrid(scene, out, quiet, start, true);
  return run_particle_test(scene, out, quiet, start, true);
}

} // namespace

namespace {
/// The processes mpirun started this run in (OpenMPI's or a PMI launcher's count; 1 without
/// one), read before MPI is initialised (a particle run never initialises it).
unsigned launched_processes() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* n = std::getenv(v))
      return static_cast<unsigned>(std::max(1L, std::strtol(n, nullptr, 10)));
  return 1;
}

/// Only the continuum scenes and the hybrid plates and lap joints are distributed so far: any
/// other run under mpirun -np N > 1 would run N times over, each process writing the same
/// results.
void require_one_process(const std::string& what) {
  const unsigned n = launched_processes();
  if (n > 1)
    throw InputError(what +
                     " runs on one process; under mpirun only Scene/model = fem and the hybrid "
                     "plates and lap joints are distributed so far (" +
                     std::to_string(n) + " processes started): run it without mpirun");
}

/// A hybrid plate or lap joint under mpirun: what it does not write there yet is refused before
/// any work.
void check_distributed_hybrid(const input::SceneParameters& scene) {
  const unsigned n = launched_processes();
  if (n <= 1)
    return;
  if (scene.output.checkpoint_interval > 0.0)
    throw InputError("Output/checkpoint interval > 0: a hybrid run on several processes (" +
                     std::to_string(n) + " started) writes no checkpoints yet; use 0");
}
} // namespace

int run_command(const std::vector<std::string>& args) {
  const CommandLine cl(args, {"--output", "--resume", "--threads"}, {"--quiet"});
  if (cl.help()) {
    std::cout << run_help << "\nThe CSV files' columns:\n"
              << "  load_displacement.csv   " << columns::load_displacement_columns << "\n"
              << "  broken_bonds.csv        " << columns::broken_bonds_columns << "\n"
              << "  particles_final.csv     " << columns::particles_final_columns << "\n"
              << "  bolt_loads.csv          " << columns::bolt_loads_columns
              << ",bolt_0_N,... (one column per bolt)\n";
    return 0;
  }
  const bool quiet = cl.flag("--quiet");
  const auto start = std::chrono::steady_clock::now();
  // --threads N is --set Solver/threads=N, after the --set entries.
  std::vector<input::ParameterOverride> overrides = cl.overrides();
  if (const auto threads = cl.number("--threads")) {
    if (*threads < 1.0 || *threads != std::floor(*threads))
      throw InputError("--threads " + *cl.value("--threads") +
                       ": a whole number of threads, 1 or more");
    overrides.push_back(
        input::ParameterOverride::parse("Solver/threads=" + *cl.value("--threads")));
  }
  if (cl.value("--resume")) {
    require_one_process("run --resume");
    return resume_command(cl, overrides, quiet, start);
  }
  if (cl.positional().size() != 1)
    throw InputError("run needs exactly one SCENE.prm (got " +
                     std::to_string(cl.positional().size()) + "); see fdem run --help");
  const std::filesystem::path scene_file = cl.positional().front();
  // Everything the user gave is read and checked before any work.
  const auto scene = input::SceneParameters::read(scene_file, overrides);
  const bool distributed_hybrid =
      scene.scene.model == input::Model::hybrid && scene.scene.specimen != input::Specimen::wave;
  if (distributed_hybrid)
    check_distributed_hybrid(scene);
  else if (scene.scene.model != input::Model::fem)
    require_one_process("Scene/model = " + std::string(name(scene.scene.model)) +
                        (scene.scene.specimen == input::Specimen::wave ? " (the wave test)" : ""));
  const std::filesystem::path out = cl.value("--output")
                                        ? std::filesystem::path(*cl.value("--output"))
                                        : std::filesystem::path("results") / scene.scene.name;
  check_output_directory(out, cl.value("--output").has_value());
  const bool tension_test =
      scene.scene.model != input::Model::fem && scene.scene.specimen != input::Specimen::wave;
  if (!tension_test && scene.output.checkpoint_interval > 0.0) {
    std::ostringstream msg;
    msg << "Output/checkpoint interval = " << scene.output.checkpoint_interval
        << ": checkpoints are written by tension tests only (Scene/model = dem or hybrid, not "
           "the wave test; got Scene/model = "
        << name(scene.scene.model) << ", Scene/specimen = " << name(scene.scene.specimen)
        << "); use 0";
    throw InputError(msg.str());
  }
  if (scene.scene.model == input::Model::fem)
    return run_fem_plate(scene, scene_file, out, quiet);
  if (scene.scene.model == input::Model::hybrid)
    return run_hybrid(scene, out, quiet, start);
  return run_particle_test(scene, out, quiet, start);
}

} // namespace fdem::app
