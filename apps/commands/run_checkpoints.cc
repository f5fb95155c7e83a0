#include "apps/commands/run_checkpoints.h"

#include "common/checkpoint_file.h"
#include "common/errors.h"
#include "common/results_writer.h"

#include <iostream>
#include <system_error>

namespace fdem::app {

namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t received_signal = 0;

extern "C" void note_signal(int sig) {
  received_signal = sig;
}

double seconds_between(std::chrono::steady_clock::time_point a,
                       std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

} // namespace

fs::path checkpoint_directory(const fs::path& out) {
  return out / "checkpoint";
}

InterruptGuard::InterruptGuard() {
  received_signal = 0;
  struct sigaction action {};
  action.sa_handler = note_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND; // a second signal ends the process as usual
  sigaction(SIGINT, &action, &old_int_);
  sigaction(SIGTERM, &action, &old_term_);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

int InterruptGuard::signal() {
  return received_signal;
}

std::unique_ptr<RunCheckpoints> RunCheckpoints::open(const input::SceneParameters& scene,
                                                     const fs::path& out,
                                                     bool resume,
                                                     MPI_Comm comm) {
  int n = 1, rank = 0, mpi = 0;
  MPI_Initialized(&mpi); // a particle run has no MPI
  if (mpi) {
    MPI_Comm_size(comm, &n);
    MPI_Comm_rank(comm, &rank);
  }
  if (n > 1 && (resume || scene.output.checkpoint_interval > 0.0))
    throw InputError(std::string(resume ? "--resume" : "Output/checkpoint interval > 0") +
                     ": checkpoints are written on one process only (" + std::to_string(n) +
                     " processes started)");
  const auto ready = [&] {
    fs::create_directories(out);
    if (resume)
      return std::make_unique<RunCheckpoints>(scene, out, true);
    auto checkpoints = std::make_unique<RunCheckpoints>(scene, out);
    fs::remove_all(out / "snapshots");
    return checkpoints;
  };
  std::unique_ptr<RunCheckpoints> checkpoints;
  if (rank == 0)
    checkpoints = ready();
  if (n > 1) {
    MPI_Barrier(comm);
    if (rank != 0)
      checkpoints = ready(); // finds it ready
  }
  checkpoints->comm_ = comm;
  checkpoints->n_processes_ = n;
  return checkpoints;
}

RunCheckpoints::RunCheckpoints(const input::SceneParameters& scene, fs::path out)
    : scene_(scene)
    , out_(std::move(out)) {
  std::error_code ec;
  fs::remove_all(checkpoint_directory(out_), ec);
  if (ec)
    throw std::runtime_error("cannot remove the old checkpoint '" +
                             checkpoint_directory(out_).string() + "': " + ec.message());
}

RunCheckpoints::RunCheckpoints(const input::SceneParameters& scene, fs::path out, bool resume)
    : scene_(scene)
    , out_(std::move(out)) {
  if (!resume)
    throw std::logic_error("RunCheckpoints: the resuming constructor without resume");
  const fs::path file = checkpoint_directory(out_) / "state.h5";
  try {
    resumed_ = read_checkpoint_file(file);
  } catch (const std::runtime_error& e) {
    throw InputError(std::string("--resume ") + out_.string() + ": " + e.what());
  }
  const std::vector<double>& wall = resumed_->get<double>("run.wall");
  if (wall.size() != 2)
    throw StateMismatch("checkpoint '" + file.string() + "': run.wall has " +
                        std::to_string(wall.size()) + " entries, expected 2");
  wall_before_ = wall[0];
  loop_before_ = wall[1];
  written_ = resumed_->get_uint64("run.checkpoints");
}

void RunCheckpoints::attach(TensionLoading& loading,
                            std::function<void(StateArchive&)> save,
                            std::chrono::steady_clock::time_point process_start) {
  save_ = std::move(save);
  process_start_ = process_start;
  loop_start_ = last_ = std::chrono::steady_clock::now();
  steps_since_ = 0;
  const double interval = scene_.output.checkpoint_interval;
  const bool in_steps = scene_.output.checkpoint_unit == input::CheckpointUnit::steps;
  if (n_processes_ > 1) {
    // every process stops at the same step, when any has had a signal; nothing is saved
    loading.interrupt_requested = [comm = comm_] {
      int mine = InterruptGuard::signal() != 0 ? 1 : 0, any = 0;
      MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, comm);
      return any != 0;
    };
    loading.on_checkpoint = nullptr;
    loading.checkpoint_due = nullptr;
    return;
  }
  loading.interrupt_requested = [] { return InterruptGuard::signal() != 0; };
  loading.on_checkpoint = [this] { write(); };
  loading.checkpoint_due = [this, interval, in_steps] {
    if (!(interval > 0.0))
      return false;
    ++steps_since_;
    if (in_steps)
      return static_cast<double>(steps_since_) >= interval;
    // The clock is read every 64 steps only (a step is far longer than a clock read anyway).
    return steps_since_ % 64 == 0 &&
           seconds_between(last_, std::chrono::steady_clock::now()) >= interval;
  };
}

void RunCheckpoints::write() {
  const auto now = std::chrono::steady_clock::now();
  StateArchive a;
  save_(a);
  ++written_;
  a.put("run.wall", std::vector<double>{wall_before_ + seconds_between(process_start_, now),
                                        loop_before_ + seconds_between(loop_start_, now)});
  a.put("run.checkpoints", written_);
  const fs::path dir = checkpoint_directory(out_);
  fs::create_directories(dir);
  write_file_atomically(dir / "scene.prm",
                        "# The scene of this run as read, every entry set: fdem run --resume " +
                            out_.string() + " reads it.\n" + scene_.parameters_prm);
  write_checkpoint_file(dir / "state.h5", a);
  last_ = std::chrono::steady_clock::now();
  write_seconds_ += seconds_between(now, last_);
  steps_since_ = 0;
}

void RunCheckpoints::finish(bool interrupted) const {
  if (interrupted)
    return;
  std::error_code ec;
  fs::remove_all(checkpoint_directory(out_), ec);
  if (ec)
    std::cerr << "warning: cannot remove the checkpoint '" << checkpoint_directory(out_).string()
              << "': " << ec.message() << "\n";
}

TensionRun RunCheckpoints::run(TensionLoading& loading,
                               const CheckpointedState& state,
                               bool quiet,
                               std::chrono::steady_clock::time_point process_start) {
  if (resumed()) {
    state.restore(resumed_state());
    if (!quiet)
      std::cerr << "  resumed at step " << state.steps_done() << " from "
                << checkpoint_directory(out_).string() << "\n";
  }
  const InterruptGuard interrupts;
  attach(loading, state.save, process_start);
  TensionRun run = run_tension_test([&] { return loading.run(); });
  const int sig = InterruptGuard::signal();
  if (run.status == "completed" && run.result.interrupted) {
    run.status = "interrupted";
    run.error = "by signal " + std::to_string(sig) + " at step " +
                std::to_string(state.steps_done()) +
                (n_processes_ > 1
                     ? std::string("; no checkpoint on several processes")
                     : "; fdem run --resume " + out_.string() + " goes on from its checkpoint");
  }
  run.loop_s += loop_before();
  finish(run.status == "interrupted");
  return run;
}

double RunCheckpoints::wall(std::chrono::steady_clock::time_point process_start) const {
  return wall_before_ + seconds_between(process_start, std::chrono::steady_clock::now());
}

nlohmann::json RunCheckpoints::summary() const {
  return {{"written", written_}, {"resumed", resumed()}, {"write_time_s", write_seconds_}};
}

int exit_status(const TensionRun& run) {
  if (run.status == "interrupted") {
    std::cerr << "fdem run: interrupted " << run.error << "\n";
    return 128 + InterruptGuard::signal();
  }
  return run.status == "completed" ? 0 : 1;
}

} // namespace fdem::app
