#pragma once
/// The run recorder: an observer of the response engine that writes run.h5 (through
/// io/run_file.h's writer) and events.jsonl. It only reads the engine's state (STYLE practice 7).
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "io/folder_lock.h"
#include "io/packing_io.h"
#include "io/run_file.h"
#include "probes/coarse_grain.h"
#include "probes/events.h"
#include "probes/response_stress.h"
#include "probes/wave_field.h"
#include "sim/response.h"

namespace granwave {

/// One recorded event (DESIGN §4): engine events and per-probe A, B, A', B'.
using RunEvent = io::RunEvent;

struct RecorderSetup {
  probes::CellGrid grid;               ///< cells centred on the perturbed grain
  std::vector<probes::CellIndex> probe_cells;
  probes::EventRules rules;
  std::vector<probes::ResponseContext> contexts;  ///< one per probe
  bool snapshots = false;
  /// Every grain's state with every k-th field snapshot (the first included); 0 = none.
  int grain_snapshot_every = 0;
  /// The user's index (the packing file's order) of each grain of the engine, when the run
  /// works in another order (granwave run sorts the grains in space); empty = the same order.
  /// Every grain-indexed output is written in the user's order.
  std::vector<int> user_index;
  /// Bins along x of the wave field (probes/wave_field.h: the rows of `grid` as its bands, bin 0
  /// centred on the grid's origin) that wave_sample records; 0 = no wave field.
  int wave_bins = 0;
  /// The grains the wave field leaves out besides the walls (1 = rattler); empty = none known.
  std::vector<std::uint8_t> rattler;
  /// Stored with the wave field: its damping [1/s] and the reference packing's moduli (bulk, shear,
  /// density, c_l, c_t); the recorder fills in the grid.
  io::WaveFieldLayout wave_medium;
};

/// The run loop's own state between steps (besides the engine's): what a resume needs.
struct LoopState {
  double max_work = 0.0;  ///< largest |f·u| so far [J]
  double max_ke = 0.0;    ///< largest kinetic energy at a sample so far [J]
};

/// Files of a run folder (DESIGN §1): a complete run goes to run.h5 and events.jsonl; an
/// interrupted or unstable one to run.<status>.h5 and events.<status>.jsonl, so it never
/// replaces a complete result. run.checkpoint.h5 holds the last periodic checkpoint.
namespace run_files {
inline const char* const checkpoint = "run.checkpoint.h5";
inline const char* const interrupted = "run.interrupted.h5";
}  // namespace run_files

class RunRecorder {
 public:
  /// Takes the folder's lock (io::FolderLock: shared with the command's, which takes it before
  /// reading anything), creates the run file under a temporary name and writes the reference,
  /// grid and provenance.
  RunRecorder(const std::string& dir, const Provenance& provenance, const ResponseEngine& engine,
              RecorderSetup setup, const std::vector<std::pair<std::string, double>>& root_attrs);
  ~RunRecorder();

  /// Samples every probe (σ response, kinetic energy) and feeds the online detectors; returns the
  /// kinetic energy recorded [J] (the run loop's check needs it: one sum over the grains, not two).
  double sample(const ResponseEngine& e);
  /// Stores the whole coarse-grained response field, and with every grain_snapshot_every-th
  /// one every grain's position, displacement, velocity and response force.
  void snapshot(const ResponseEngine& e);
  /// Stores the wave field now: the mobile grains' mean u and v over each cell (RecorderSetup::wave_bins).
  void wave_sample(const ResponseEngine& e);
  /// Adds an engine event.
  void event(RunEvent ev);
  /// Sets a root attribute of the run file; its name ends in its unit (static_solve_s).
  void attribute(const std::string& name, double value);
  /// Sets a text root attribute of the run file (what --target-error chose).
  void attribute(const std::string& name, const std::string& value);
  /// Flushes to disk if the last flush is older than `seconds` of wall time.
  void flush_if_due(double seconds = 5.0);
  /// Writes the final static field, per-contact changes and the event table, and commits the run
  /// as one result set (io::ResultSet): run.h5, run.xdmf and events.jsonl when complete (which
  /// supersede the checkpoint and an earlier run's run.interrupted.h5 / run.unstable.h5 and their
  /// events), run.<status>.h5 and events.<status>.jsonl otherwise (so it never looks complete,
  /// and an earlier complete set survives whole). With `loop` (an interrupted run) the file also
  /// holds the resume state. Returns the path written.
  std::string finish(const ResponseEngine& e, const std::string& status, const LoopState* loop = nullptr);

  /// Writes `<dir>/run.checkpoint.h5` atomically: the samples so far and the resume state.
  void checkpoint(const ResponseEngine& e, const LoopState& loop);
  /// The resume file of `dir` with the most progress (run.interrupted.h5 or run.checkpoint.h5);
  /// InputError if there is none.
  static std::string resume_source(const std::string& dir);
  /// Continues from the resume file `path`: its samples, events, detector state, the engine's
  /// state and the loop's. InputError (naming the file) if it was recorded with another
  /// resolved scene or another packing.
  void resume(const std::string& path, ResponseEngine& e, LoopState& loop);

  const std::vector<RunEvent>& events() const { return events_; }
  /// Every probe has its B' event (the reflected front and its relaxation are recorded); false
  /// without probes.
  bool reflections_in() const;
  /// When the reflection at a probe stays below the detection threshold (a large box: its A′
  /// never comes) the hybrid must not wait for it. The time [s] after which each probe that has
  /// its A but no A′ counts as done: the latest of t_A + 4·2w/c + peak_window + settle_window +
  /// smooth_window over them (w the probe's distance to the wall beyond it, 2w/c the extra travel
  /// of the reflection; c the front speed of the A events, least squares of t_A against
  /// distance, or distance / t_A with one distance). +inf while a probe lacks its A, or has its A′
  /// but not yet its B′ (the detector is following that reflection); −inf when every probe has
  /// its B′. The margin 4 covers small boxes, where the first reflection rides on the direct
  /// peak and the A′ detected is a later one (600 grains: A′ at 3.8 × the extra travel).
  double reflection_deadline() const;
  /// Why the transient counts as in without every B′ ("" when every probe has its B′): the
  /// probes without A′ and the deadline, for the event log.
  std::string reflection_note() const;
  /// The whole coarse-grained response field now.
  probes::StressField field(const ResponseEngine& e) const;
  /// The probes' stress now [N/m], in a buffer the next call overwrites.
  const std::vector<probes::Stress>& probe_stress(const ResponseEngine& e);

 private:
  /// What a resume needs now (the events so far, before the detectors are finished).
  io::ResumeState resume_state(const ResponseEngine& e, const LoopState& loop) const;
  /// The user's index of the engine's grain a.
  int user(int a) const { return setup_.user_index.empty() ? a : setup_.user_index[a]; }
  /// Per-grain values (`per` per grain, interleaved) in the user's order.
  template <class T>
  std::vector<T> in_user_order(const std::vector<T>& v, int per = 1) const;

  std::string dir_;
  io::FolderLock lock_;
  Provenance provenance_;
  std::string reference_hash_;
  RecorderSetup setup_;
  std::unique_ptr<io::RunWriter> writer_;
  std::unique_ptr<probes::ResponseStress> stress_;
  std::unique_ptr<probes::WaveFieldBinner> waves_;
  std::vector<double> wave_;  // one wave field sample, reused
  std::vector<probes::OnlineEventDetector> detectors_;
  long snapshots_taken_ = 0;
  io::GrainState grains_;  // one grain snapshot, reused
  std::vector<double> row_xx_, row_yy_, row_xy_;  // one sample's probe values [N/m], reused
  std::vector<RunEvent> events_;
  /// The reference contacts (engine's grain numbers, sorted by (i, j), the order of
  /// /reference/contact_i) and their normal force [N]: /static/dfn and dft are written for these.
  std::vector<std::pair<int, int>> ref_pairs_;
  std::vector<double> ref_fn_;
  std::chrono::steady_clock::time_point last_flush_;
};

}  // namespace granwave
