#pragma once
/// The observers of `granwave run`'s loop (run/run_loop.h): the recorder's samples and snapshots
/// (its online event detectors fed with every sample), the stability and equilibrium checks, and
/// the linear and hybrid switches to the static solve. Each holds references to what it reads and
/// writes; run/stages.cpp builds them for a run.
#include <functional>
#include <string>

#include "probes/recorder.h"
#include "run/run_loop.h"
#include "sim/packing.h"
#include "sim/run_spec.h"
#include "sim/static_solve.h"

namespace granwave {

/// What one sample gives the checks after it.
struct Sample {
  double ke = 0.0;     ///< kinetic energy [J]
  double resid = 0.0;  ///< largest residual response force on a mobile grain [N]
};

/// How the loop ended, for the summary.
struct RunEnd {
  bool equilibrium = false;  ///< reached, by the dynamics or a switch
  bool switched = false;     ///< the final state is the static solve's (hybrid, linear)
};

/// The linear static response by a sparse solve (method 3 of DESIGN §3), loaded into the engine.
class StaticResponse {
 public:
  StaticResponse(const Packing& pk, const RunSpec& rs, const ExternalLoad& load, double fmag, ResponseEngine& eng,
                 RunRecorder& rec);
  /// run.method = "linear": the solve, made before the transient for its network, and the
  /// linearised dynamics started from it.
  void start_linear();
  /// Loads the solution into the engine (the one made at the start for "linear") and records its
  /// wall time; returns the rule of the equilibrium event it makes, `how` first.
  std::string load(const std::string& how);

  double wall_seconds() const { return solve_seconds; }  ///< of the solve [s]
  const char* solver_name() const { return solver; }
  const StaticTiming& cpu_parts() const { return parts; }  ///< CPU time of each part [s]
  /// The contacts the full law would open, slide or close at this force.
  const ResponseEngine::LinearValidity& validity() const { return lv; }

 private:
  const Packing& pk;
  const RunSpec& rs;
  const ExternalLoad& applied;  // the point force alone, or the row source's load
  double fmag;  // [N]
  ResponseEngine& eng;
  RunRecorder& rec;
  bool linear;
  StaticSolution linear_limit;  // linear: the solve, made before the transient for its network
  ResponseEngine::LinearValidity lv;
  double solve_seconds = 0.0;  // [s]
  const char* solver = "";
  StaticTiming parts;
};

/// Analyzer: the recorder's sample of every probe (feeding its online event detectors), the
/// loop's largest work and kinetic energy, the residual force.
class RecordSample {
 public:
  RecordSample(RunRecorder& rec, const ResponseEngine& eng, LoopState& loop, Sample& sample)
      : rec(rec), eng(eng), loop(loop), sample(sample) {}
  Verdict operator()(long step);

 private:
  RunRecorder& rec;
  const ResponseEngine& eng;
  LoopState& loop;
  Sample& sample;
};

/// Analyzer: ends the run as unstable on NaN, an overlap beyond 20 % of R, or more kinetic energy
/// than the force ever put in (damping only removes energy): the timestep is too large. Writes
/// the diagnostic file, calls `ending`, throws NumericalError.
class StabilityCheck {
 public:
  struct Scales {
    double fmag;           ///< the point force [N]
    double e_scale;        ///< f²/k, k the Hertz stiffness at the mean contact force [J]
    double start_overlap;  ///< half overlap w/R at the mean contact force of the packing [1]
  };
  StabilityCheck(const RunSpec& rs, Scales scales, RunRecorder& rec, const ResponseEngine& eng, const LoopState& loop,
                 const Sample& sample, std::function<void()> ending)
      : rs(rs), scales_(scales), rec(rec), eng(eng), loop(loop), sample(sample), ending_(std::move(ending)) {}
  Verdict operator()(long step);

 private:
  const RunSpec& rs;
  Scales scales_;
  RunRecorder& rec;
  const ResponseEngine& eng;
  const LoopState& loop;
  const Sample& sample;
  std::function<void()> ending_;
};

/// What the switches to the static solve share.
struct SwitchContext {
  const RunSpec& rs;
  double fmag;  ///< [N]
  StaticResponse& statics;
  ResponseEngine& eng;
  RunRecorder& rec;
  const LoopState& loop;
  const Sample& sample;
  RunEnd& end;
  /// The transient is in: run.record_time reached, or (0) every probe has its B' event or the
  /// expected reflection time passed without its A' (RunRecorder::reflection_deadline).
  bool transient_in() const;
  /// "; " + why the transient counted as in without every B′ (RunRecorder::reflection_note), or "".
  std::string reflection_note() const;
};

/// Updater, run.method = "linear": once the transient is in or the linearised dynamics are at
/// rest, the final state is their t → ∞ limit, the solve made at the start; ends the run.
class LinearSwitch {
 public:
  explicit LinearSwitch(SwitchContext c) : c_(c) {}
  Verdict operator()(long step);

 private:
  SwitchContext c_;
};

/// Updater, run.method = "hybrid": once the transient is in, the linear solve gives the final
/// state if the dynamics so far stayed linear (no contact off by more than `hybrid_floor`);
/// else it says why (`note`, and the event hybrid_fallback) and the dynamics go on.
class HybridSwitch {
 public:
  HybridSwitch(SwitchContext c, double hybrid_floor, std::function<void(const std::string&)> note)
      : c_(c), hybrid_floor(hybrid_floor), note_(std::move(note)) {}
  Verdict operator()(long step);

 private:
  SwitchContext c_;
  double hybrid_floor;  // [N]
  std::function<void(const std::string&)> note_;
};

/// Analyzer: ends the run at equilibrium, the kinetic energy below run.kinetic_tolerance of its
/// maximum and the residual below run.residual_tolerance f (at once when f = 0).
class EquilibriumCheck {
 public:
  EquilibriumCheck(const RunSpec& rs, double fmag, RunRecorder& rec, const ResponseEngine& eng, const LoopState& loop,
                   const Sample& sample, RunEnd& end)
      : rs(rs), fmag(fmag), rec(rec), eng(eng), loop(loop), sample(sample), end(end) {}
  Verdict operator()(long step);

 private:
  const RunSpec& rs;
  double fmag;  // [N]
  RunRecorder& rec;
  const ResponseEngine& eng;
  const LoopState& loop;
  const Sample& sample;
  RunEnd& end;
};

}  // namespace granwave
