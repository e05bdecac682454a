#include "probes/recorder.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <omp.h>

#include <nlohmann/json.hpp>

#include "io/result_set.h"
#include "io/text_file.h"
#include "io/xdmf.h"
#include "core/errors.h"

namespace granwave {

namespace {
// A JSON string literal, quotes and escapes included (invalid UTF-8 replaced, never thrown on).
std::string json_string(const std::string& s) {
  return nlohmann::json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// FNV-1a over the reference packing (positions, radii, masses, walls, box): resume refuses a
// state recorded on another packing.
std::string reference_hash(const ResponseEngine& e) {
  std::uint64_t h = 1469598103934665603ull;
  auto add = [&h](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 1099511628211ull;
  };
  const Grains& g = e.reference();
  for (const auto* v : {&g.x, &g.y, &g.radius, &g.mass}) add(v->data(), v->size() * sizeof(double));
  add(g.is_wall.data(), g.is_wall.size() * sizeof(g.is_wall[0]));
  add(&e.box().lx, sizeof(double));
  add(&e.box().ly, sizeof(double));
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// The wave field's grid: the bands are the rows of the response grid, the bins start at its origin.
probes::WaveGrid wave_grid(const probes::CellGrid& cg, double lx, int bins) {
  return {cg.x0, cg.y0, lx, cg.cell, bins, cg.iy_min, cg.ny};
}

// /wavefield's layout: the grid of `binner` with the medium of the setup.
io::WaveFieldLayout wave_layout(const probes::WaveFieldBinner& binner, const RecorderSetup& s) {
  const probes::WaveGrid& w = binner.grid();
  io::WaveFieldLayout out = s.wave_medium;
  out.nx = w.nx;
  out.ny = w.ny;
  for (int j = 0; j < w.ny; ++j) out.y.push_back(w.iy_min + j);
  // Bin i is centred at i·bin modulo Lx: in (−Lx/2, Lx/2] that is (i − nx)·bin past the middle.
  for (int i = 0; i < w.nx; ++i) out.x.push_back((2 * i <= w.nx ? i : i - w.nx) * w.bin() / w.band);
  out.count = binner.counts();
  out.bin = w.bin();
  out.band = w.band;
  out.lx = w.lx;
  out.left_out = s.rattler.empty() ? "wall grains" : "wall grains and rattlers";
  return out;
}

// events.jsonl is small: written whole to a temporary file, checked, then renamed.
void write_events_jsonl(const std::string& path, const std::vector<RunEvent>& events) {
  io::TextFile out(path);
  for (const auto& ev : events)
    out.printf("{\"kind\": %s, \"step\": %ld, \"time_s\": %.10g, \"probe\": %d, \"value\": %.10g, \"unit\": %s, "
               "\"rule\": %s}\n",
               json_string(ev.kind).c_str(), ev.step, ev.time, ev.probe, ev.value, json_string(ev.unit).c_str(),
               json_string(ev.rule).c_str());
  out.commit();
}
}  // namespace

template <class T>
std::vector<T> RunRecorder::in_user_order(const std::vector<T>& v, int per) const {
  if (setup_.user_index.empty()) return v;
  std::vector<T> out(v.size());
  for (std::size_t a = 0; a < setup_.user_index.size(); ++a)
    for (int c = 0; c < per; ++c) out[per * setup_.user_index[a] + c] = v[per * a + c];
  return out;
}

RunRecorder::RunRecorder(const std::string& dir, const Provenance& prov, const ResponseEngine& e, RecorderSetup setup,
                         const std::vector<std::pair<std::string, double>>& root_attrs)
    : dir_(dir), lock_(dir, "run"), provenance_(prov), reference_hash_(reference_hash(e)), setup_(std::move(setup)) {
  const Grains& g = e.reference();
  const probes::CellGrid& cg = setup_.grid;
  const io::RunGrid grid{cg.cell, cg.x0, cg.y0, cg.ix_min, cg.iy_min, cg.nx, cg.ny, e.box().lx, e.box().ly};
  std::vector<double> pos;
  std::vector<probes::Probe> probes;
  for (const auto& c : setup_.probe_cells) {
    pos.push_back(c.ix);
    pos.push_back(c.iy);
    probes.push_back({c});
  }
  const std::size_t np = setup_.probe_cells.size();
  stress_ = std::make_unique<probes::ResponseStress>(setup_.grid, probes, e);
  // The reference contacts, as the response stress took them from the engine's reference network.
  ref_pairs_ = stress_->reference_ends();
  ref_fn_ = stress_->reference_forces();
  io::RunReference ref{in_user_order(g.x), in_user_order(g.y), in_user_order(g.radius), in_user_order(g.is_wall),
                       {}, {}, ref_fn_};
  for (const auto& [a, b] : ref_pairs_) {
    ref.contact_i.push_back(user(a));
    ref.contact_j.push_back(user(b));
  }
  const probes::StressField& rf = stress_->reference_field();
  const io::GridStress ref_stress{rf.xx, rf.yy, rf.xy};
  io::WaveFieldLayout waves;
  if (setup_.wave_bins > 0) {
    waves_ = std::make_unique<probes::WaveFieldBinner>(g, wave_grid(cg, e.box().lx, setup_.wave_bins), setup_.rattler);
    waves = wave_layout(*waves_, setup_);
  }
  writer_ = std::make_unique<io::RunWriter>(dir + "/run.h5", ref, grid, pos, &ref_stress,
                                            io::RunSeries{np, setup_.snapshots, setup_.snapshots && setup_.grain_snapshot_every > 0,
                                                          waves_ ? &waves : nullptr});
  h5::File& f = writer_->file();
  write_provenance(f, prov);
  f.attr("/", "status", std::string("running"));
  for (const auto& [k, v] : root_attrs) f.attr("/", k, v);
  for (std::size_t k = 0; k < np; ++k) detectors_.emplace_back(setup_.contexts[k], setup_.rules);
  last_flush_ = std::chrono::steady_clock::now();
}

RunRecorder::~RunRecorder() = default;

const std::vector<probes::Stress>& RunRecorder::probe_stress(const ResponseEngine& e) { return stress_->probes(e); }

probes::StressField RunRecorder::field(const ResponseEngine& e) const { return stress_->field(e); }

double RunRecorder::sample(const ResponseEngine& e) {
  const double t = e.time();
  if (!setup_.probe_cells.empty()) {
    const auto& s = probe_stress(e);
    row_xx_.resize(s.size());
    row_yy_.resize(s.size());
    row_xy_.resize(s.size());
    for (std::size_t k = 0; k < s.size(); ++k) {
      row_xx_[k] = s[k].xx;
      row_yy_[k] = s[k].yy;
      row_xy_[k] = s[k].xy;
      for (const auto& ev : detectors_[k].push(t, s[k].yy))
        events_.push_back({ev.kind, static_cast<long>(e.steps()), ev.time, static_cast<int>(k), ev.value, ev.rule, "N/m"});
    }
  }
  const double ke = e.kinetic_energy();
  writer_->sample(t, e.steps(), ke, row_xx_, row_yy_, row_xy_);
  return ke;
}

void RunRecorder::snapshot(const ResponseEngine& e) {
  if (!setup_.snapshots) return;
  const auto fld = field(e);
  writer_->snapshot(e.time(), e.steps(), {fld.xx, fld.yy, fld.xy});
  const long every = setup_.grain_snapshot_every;
  if (every > 0 && snapshots_taken_ % every == 0) {
    const Grains& g = e.reference();
    const std::size_t n = g.x.size();
    for (auto* v : {&grains_.position, &grains_.displacement, &grains_.velocity, &grains_.force_change}) v->resize(2 * n);
    for (std::size_t a = 0; a < n; ++a) {
      grains_.position[2 * a] = g.x[a] + e.ux[a];
      grains_.position[2 * a + 1] = g.y[a] + e.uy[a];
      grains_.displacement[2 * a] = e.ux[a];
      grains_.displacement[2 * a + 1] = e.uy[a];
      grains_.velocity[2 * a] = e.vx[a];
      grains_.velocity[2 * a + 1] = e.vy[a];
      grains_.force_change[2 * a] = e.fx[a];
      grains_.force_change[2 * a + 1] = e.fy[a];
    }
    if (setup_.user_index.empty()) {
      writer_->grain_snapshot(e.time(), e.steps(), grains_);
    } else {
      const io::GrainState u{in_user_order(grains_.position, 2), in_user_order(grains_.displacement, 2),
                             in_user_order(grains_.velocity, 2), in_user_order(grains_.force_change, 2)};
      writer_->grain_snapshot(e.time(), e.steps(), u);
    }
  }
  ++snapshots_taken_;
}

void RunRecorder::wave_sample(const ResponseEngine& e) {
  if (!waves_) return;
  waves_->bin(e.ux, e.uy, e.vx, e.vy, wave_);
  writer_->wave_sample(e.time(), e.steps(), wave_);
}

bool RunRecorder::reflections_in() const {
  const std::size_t np = setup_.probe_cells.size();
  std::vector<bool> seen(np, false);
  for (const auto& ev : events_)
    if (ev.kind == "B'" && ev.probe >= 0 && static_cast<std::size_t>(ev.probe) < np) seen[ev.probe] = true;
  return np > 0 && std::all_of(seen.begin(), seen.end(), [](bool b) { return b; });
}

namespace {

/// Per probe: the first A time, whether A′ and B′ were seen.
struct ProbeEvents {
  double t_a = std::numeric_limits<double>::quiet_NaN();  // [s]
  bool a_prime = false, b_prime = false;
};

std::vector<ProbeEvents> probe_events(const std::vector<RunEvent>& events, std::size_t np) {
  std::vector<ProbeEvents> p(np);
  for (const auto& ev : events) {
    if (ev.probe < 0 || static_cast<std::size_t>(ev.probe) >= np) continue;
    ProbeEvents& q = p[static_cast<std::size_t>(ev.probe)];
    if (ev.kind == "A" && !std::isfinite(q.t_a)) q.t_a = ev.time;
    if (ev.kind == "A'") q.a_prime = true;
    if (ev.kind == "B'") q.b_prime = true;
  }
  return p;
}

/// The front speed [m/s] from the A times: 1 / the least-squares slope of t_A against distance
/// with two distances or more, else distance / t_A (slower: it counts the rise to the peak as
/// travel, so the deadline it gives is later); NaN without an A.
double front_speed(const std::vector<ProbeEvents>& p, const std::vector<probes::ResponseContext>& ctx) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, slow = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!std::isfinite(p[k].t_a) || !(p[k].t_a > ctx[k].t0)) continue;
    const double x = ctx[k].distance, y = p[k].t_a - ctx[k].t0;
    n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y;
    const double c = x / y;
    if (!(c >= slow)) slow = c;  // the smallest (NaN at first)
  }
  const double det = n * sxx - sx * sx;
  if (n >= 2 && det > 1e-12 * sxx * n) {
    const double slope = (n * sxy - sx * sy) / det;
    if (slope > 0) return 1.0 / slope;
  }
  return slow;
}

}  // namespace

double RunRecorder::reflection_deadline() const {
  const std::size_t np = setup_.probe_cells.size();
  const std::vector<ProbeEvents> p = probe_events(events_, np);
  const double c = front_speed(p, setup_.contexts);
  const probes::EventRules& r = setup_.rules;
  double deadline = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < np; ++k) {
    if (p[k].b_prime) continue;
    if (p[k].a_prime || !std::isfinite(p[k].t_a) || !(c > 0)) return std::numeric_limits<double>::infinity();
    deadline = std::max(deadline, p[k].t_a + 4.0 * 2.0 * setup_.contexts[k].wall_distance / c + r.peak_window +
                                      r.settle_window + r.smooth_window);
  }
  return np > 0 ? deadline : std::numeric_limits<double>::infinity();
}

std::string RunRecorder::reflection_note() const {
  if (reflections_in()) return "";
  const std::size_t np = setup_.probe_cells.size();
  const std::vector<ProbeEvents> p = probe_events(events_, np);
  std::ostringstream o;
  o << "no reflected front A' at probe";
  int missing = 0;
  for (std::size_t k = 0; k < np; ++k)
    if (!p[k].b_prime) o << (missing++ ? ", " : " ") << k;
  o << " by t = " << reflection_deadline() << " s (t_A + 4 x 2w/c + the event windows, w the probe's distance to the "
    << "wall, c = " << front_speed(p, setup_.contexts) << " m/s from the A events): its reflection is below the "
    << "detection threshold, so the transient counts as in without it";
  return o.str();
}

void RunRecorder::event(RunEvent ev) { events_.push_back(std::move(ev)); }

void RunRecorder::attribute(const std::string& name, double value) { writer_->file().attr("/", name, value); }

void RunRecorder::attribute(const std::string& name, const std::string& value) {
  writer_->file().attr("/", name, value);
}

void RunRecorder::flush_if_due(double seconds) {
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_flush_).count() < seconds) return;
  writer_->file().flush();
  last_flush_ = now;
}

std::string RunRecorder::finish(const ResponseEngine& e, const std::string& status, const LoopState* loop) {
  h5::File& f = writer_->file();
  // Before the detectors are finished: a resume continues them.
  if (loop) writer_->write_resume(resume_state(e, *loop));
  for (std::size_t k = 0; k < detectors_.size(); ++k)
    for (const auto& ev : detectors_[k].finish())
      events_.push_back({ev.kind, static_cast<long>(e.steps()), ev.time, static_cast<int>(k), ev.value, ev.rule, "N/m"});
  const auto fld = field(e);
  // Per reference contact, in the order of /reference/contact_i, _j, matched by grain pair: the
  // pair list now may have lost some (grains pushed apart by more than the skin, as in an unstable
  // run). Such a contact is open: its force is gone, the change is minus the reference force.
  std::vector<double> dfn(ref_pairs_.size()), dft(ref_pairs_.size());
  {
    const auto& nl = e.neighbors();
    const auto& springs = e.reference_springs();  // sorted by (i, j)
    std::size_t p = 0;  // both lists are sorted by (i, j)
    for (std::size_t k = 0; k < ref_pairs_.size(); ++k) {
      const auto [a, b] = ref_pairs_[k];
      while (p < nl.size() && std::make_pair(nl.i[p], nl.j[p]) < ref_pairs_[k]) ++p;
      if (p < nl.size() && nl.i[p] == a && nl.j[p] == b) {
        dfn[k] = e.normal_force_change()[p];
        dft[k] = e.tangential_force().empty() ? 0.0 : e.tangential_force()[p];
        continue;
      }
      dfn[k] = -ref_fn_[k];
      const auto it = std::find_if(springs.begin(), springs.end(), [&](const TangentialSpring& s) { return s.i == a && s.j == b; });
      dft[k] = it == springs.end() ? 0.0 : -it->ft;
    }
  }
  writer_->write_static({fld.xx, fld.yy, fld.xy}, in_user_order(e.ux), in_user_order(e.uy), dfn, dft);
  io::RunWriter::write_events(f, "/events", events_);
  f.attr("/", "status", status);
  // Only a complete run replaces run.h5 and events.jsonl; any other ends beside them. Either is
  // one result set: its files reach their final names together or not at all.
  const bool complete = status == run_file::status_complete;
  const std::string final_path = dir_ + (complete ? "/run.h5" : "/run." + status + ".h5");
  io::ResultSet set(dir_);
  const std::string staged = set.stage(final_path);
  writer_->commit(staged);
  // ParaView opens the run as a time series through run.xdmf (it points into run.h5).
  if (complete) io::write_run_xdmf(staged, set.stage(dir_ + "/run.xdmf"), "run.h5");
  write_events_jsonl(set.stage(dir_ + (complete ? "/events.jsonl" : "/events." + status + ".jsonl")), events_);
  // The checkpoint is older than what was just written; a complete run supersedes the partial
  // and diagnostic files of earlier runs (a resume's source among them).
  set.supersede(dir_ + "/" + run_files::checkpoint);
  if (complete)
    for (const std::string& s : {run_file::status_interrupted, run_file::status_unstable}) {
      set.supersede(dir_ + "/run." + s + ".h5");
      set.supersede(dir_ + "/events." + s + ".jsonl");
    }
  set.commit();
  return final_path;
}

// ---- Resume: a checkpoint or an interrupted file holds, under /resume (io/run_file.h), everything
// the run loop, the engine and the recorder carry between steps; the samples are the file's own
// tables. The online detectors are restored by feeding them the recorded samples again (they are
// deterministic functions of the samples).

io::ResumeState RunRecorder::resume_state(const ResponseEngine& e, const LoopState& loop) const {
  return {reference_hash_, static_cast<long>(omp_get_max_threads()), e.save_state(), loop.max_work, loop.max_ke, events_};
}

void RunRecorder::checkpoint(const ResponseEngine& e, const LoopState& loop) {
  writer_->write_checkpoint(dir_ + "/" + run_files::checkpoint, provenance_, resume_state(e, loop));
}

std::string RunRecorder::resume_source(const std::string& dir) {
  std::string best;
  double best_step = -1.0;
  for (const char* name : {run_files::interrupted, run_files::checkpoint}) {
    const std::string p = dir + "/" + name;
    if (!std::filesystem::exists(p)) continue;
    const double step = io::resume_step(p);  // -1: no resume state
    if (step > best_step) best = p, best_step = step;
  }
  if (best.empty())
    throw InputError(dir + ": nothing to resume (no " + run_files::interrupted + " or " + run_files::checkpoint +
                     " with a resume state); run without --resume");
  return best;
}

void RunRecorder::resume(const std::string& path, ResponseEngine& e, LoopState& loop) {
  io::ResumeFile src = io::read_resume(path);
  // The scene is compared key by key by the caller (run/stages.cpp), which knows the keys that
  // do not shape the run.
  if (src.state.reference_hash != reference_hash_)
    throw InputError(path + ": was recorded on another packing; resume needs the same packing");
  const long threads = src.state.threads;
  if (threads != omp_get_max_threads())
    std::fprintf(stderr,
                 "granwave: note: %s was recorded with %ld threads, resumed with %d: the result is the "
                 "bits of an uninterrupted run only for the same thread count\n",
                 path.c_str(), threads, omp_get_max_threads());
  writer_->append_series(path);
  // The detectors are deterministic functions of the samples: fed them again, they are where they were.
  if (const std::size_t np = setup_.probe_cells.size(); np > 0)
    for (std::size_t r = 0; r < src.time.size(); ++r)
      for (std::size_t k = 0; k < np; ++k) detectors_[k].push(src.time[r], src.sigma_yy[r * np + k]);
  events_ = std::move(src.state.events);
  try {
    e.restore_state(src.state.engine);
  } catch (const InputError& err) {
    throw InputError(path + ": " + err.what());
  }
  loop.max_work = src.state.max_work;
  loop.max_ke = src.state.max_ke;
}

}  // namespace granwave
