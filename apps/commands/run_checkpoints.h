#pragma once

// Checkpoints of a run (Output/checkpoint interval) and its resumption (fdem run --resume DIR):
// DIR/checkpoint/scene.prm (every entry of the scene as read) and DIR/checkpoint/state.h5 (the
// state of the run, common/checkpoint_file.h), both written atomically. SIGINT and SIGTERM, while
// a run that can checkpoint is under way, ask for a checkpoint and a clean stop.

#include "apps/commands/tension_report.h"
#include "apps/input/scene_parameters.h"
#include "common/state_archive.h"
#include "common/tension_loading.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mpi.h>
#include <optional>

namespace fdem::app {

/// DIR/checkpoint.
std::filesystem::path checkpoint_directory(const std::filesystem::path& out);

/// While it lives, SIGINT and SIGTERM set a flag (signal()) instead of ending the process; a
/// second one ends it as usual (SA_RESETHAND).
class InterruptGuard {
public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  /// The signal that came (SIGINT, SIGTERM), or 0.
  static int signal();

private:
  struct sigaction old_int_ {
  }, old_term_{};
};

/// What a checkpoint holds of a run: `save` writes every part's state, `restore` reads it back
/// (before the first step), `steps_done` the model's step count (for the messages).
struct CheckpointedState {
  std::function<void(StateArchive&)> save;
  std::function<void(const StateArchive&)> restore;
  std::function<std::uint64_t()> steps_done;
};

/// The checkpoints of one run into `out`, and the state it resumes from.
class RunCheckpoints {
public:
  /// The results directory of a run, made ready: created; for a new run its old checkpoint and
  /// snapshots removed; for a resumed one its checkpoint read. On several processes of `comm`
  /// (collective): process 0 readies the directory first; a signal to any process stops all of
  /// them at the same step, and no checkpoint is written (the distributed state is not saved
  /// yet: the scene's checkpoint interval must be 0 there, and --resume is refused).
  static std::unique_ptr<RunCheckpoints> open(const input::SceneParameters& scene,
                                              const std::filesystem::path& out,
                                              bool resume,
                                              MPI_Comm comm = MPI_COMM_SELF);

  /// A new run: removes a checkpoint an earlier run left in `out`.
  RunCheckpoints(const input::SceneParameters& scene, std::filesystem::path out);
  /// A resumed run: reads out/checkpoint/state.h5 (std::runtime_error naming it if it cannot).
  RunCheckpoints(const input::SceneParameters& scene, std::filesystem::path out, bool resume);

  bool resumed() const { return resumed_.has_value(); }
  /// The state the run resumes from (resumed() only).
  const StateArchive& resumed_state() const { return *resumed_; }
  /// Wall time of the run's earlier parts (resumed: as the checkpoint says; else 0), s: the whole
  /// run's, and its time loop's.
  double wall_before() const { return wall_before_; }
  double loop_before() const { return loop_before_; }
  /// Checkpoints written by the whole run (its earlier parts too).
  std::uint64_t written() const { return written_; }
  /// Wall time spent writing them in this process, s.
  double write_seconds() const { return write_seconds_; }

  /// Hooks the loading's checkpoint and interrupt polls, just before its run(): every
  /// `Output/checkpoint interval`, and at a signal, `save` fills the state and it is written with
  /// the wall time so far (since `process_start`, and of the time loop since this call).
  void attach(TensionLoading& loading,
              std::function<void(StateArchive&)> save,
              std::chrono::steady_clock::time_point process_start);

  /// At the end of the run: a completed or aborted run's checkpoint is removed (it would only
  /// repeat the run's tail); an interrupted one's is kept.
  void finish(bool interrupted) const;

  /// The run of `loading` with its checkpoints: `state` restored first when resumed (said on
  /// stderr unless `quiet`), SIGINT and SIGTERM caught while it runs, checkpoints written as the
  /// scene asks; a run that a signal ended comes back "interrupted". Then finish(): the run's loop
  /// time counts its earlier parts'.
  TensionRun run(TensionLoading& loading,
                 const CheckpointedState& state,
                 bool quiet,
                 std::chrono::steady_clock::time_point process_start);
  /// The whole run's wall time so far (its earlier parts too), s.
  double wall(std::chrono::steady_clock::time_point process_start) const;
  /// summary.json's "checkpoints": written, resumed, write_time_s.
  nlohmann::json summary() const;

private:
  void write();

  const input::SceneParameters& scene_;
  std::filesystem::path out_;
  std::optional<StateArchive> resumed_;
  double wall_before_ = 0.0, loop_before_ = 0.0;
  std::uint64_t written_ = 0;
  double write_seconds_ = 0.0;
  std::function<void(StateArchive&)> save_;
  std::chrono::steady_clock::time_point process_start_, loop_start_, last_;
  std::uint64_t steps_since_ = 0;
  MPI_Comm comm_ = MPI_COMM_SELF;
  int n_processes_ = 1;
};

/// fdem run's exit status for a run: 0 completed, 128 + the signal interrupted (said on stderr),
/// 1 otherwise.
int exit_status(const TensionRun& run);

} // namespace fdem::app
