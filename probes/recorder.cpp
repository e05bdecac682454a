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
  writer_ = std::make_unique<io::RunWriter>(dir + "/run.h5", ref, grid, pos, &ref_stress,
                                            io::RunSeries{np, setup_.snapshots, setup_.snapshots && setup_.grain_snapshot_every > 0});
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

bool RunRecorder::reflections_in() const {
  const std::size_t np = setup_.probe_cells.size();
  std::vector<bool> seen(np, false);
  for (const auto& ev : events_)
    if (ev.kind == "B'" && ev.probe >= 0 && static_cast<std::size_t>(ev.probe) < np) seen[ev.probe] = true;
  return np > 0 && std::all_of(seen.begin(), seen.end(), [](bool b) { return b; });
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
  if (loop) write_resume_state(f, e, *loop);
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

// ---- Resume: a checkpoint or an interrupted file holds, under /resume, everything the run
// loop, the engine and the recorder carry between steps; the samples are the file's own tables.
// The online detectors are restored by feeding them the recorded samples again (they are
// deterministic functions of the samples).

void RunRecorder::write_resume_state(h5::File& f, const ResponseEngine& e, const LoopState& loop) const {
  const ResponseEngine::State s = e.save_state();
  f.ensure_group("/resume");
  f.attr("/resume", "description",
         std::string("state to continue this run bit for bit with 'granwave run --resume' (same scene, packing, "
                     "threads)"));
  f.attr("/resume", "reference_hash", reference_hash_);
  f.attr("/resume", "threads", static_cast<long>(omp_get_max_threads()));
  f.attr("/resume", "step", s.steps);
  f.attr("/resume", "time", s.time);
  f.attr("/resume", "max_work", loop.max_work);
  f.attr("/resume", "max_ke", loop.max_ke);
  f.attr("/resume", "nonlinear_opened", s.nonlinear.opened);
  f.attr("/resume", "nonlinear_slid", s.nonlinear.slid);
  f.attr("/resume", "nonlinear_closed", s.nonlinear.closed);
  f.attr("/resume", "nonlinear_max_excess", s.nonlinear.max_excess);
  const std::string g = "/resume/engine/";
  f.write(g + "ux", s.ux, "m", "displacement x");
  f.write(g + "uy", s.uy, "m", "displacement y");
  f.write(g + "theta", s.theta, "rad", "rotation");
  f.write(g + "vx", s.vx, "m/s", "velocity x");
  f.write(g + "vy", s.vy, "m/s", "velocity y");
  f.write(g + "omega", s.omega, "rad/s", "angular velocity");
  f.write(g + "fx", s.fx, "N", "response force x");
  f.write(g + "fy", s.fy, "N", "response force y");
  f.write(g + "torque", s.torque, "N m", "response torque");
  f.write(g + "ux_built", s.ux_built, "m", "displacement x at the last pair-list build");
  f.write(g + "uy_built", s.uy_built, "m", "displacement y at the last pair-list build");
  f.write(g + "pair_i", s.pair_i, "1", "pair list: first grain");
  f.write(g + "pair_j", s.pair_j, "1", "pair list: second grain");
  f.write(g + "spring", s.spring, "N", "committed tangential spring per pair");
  f.write(g + "dfx", s.dfx, "N", "last response force x per pair");
  f.write(g + "dfy", s.dfy, "N", "last response force y per pair");
  f.write(g + "tqa", s.tqa, "N m", "last torque on the first grain per pair");
  f.write(g + "tqb", s.tqb, "N m", "last torque on the second grain per pair");
  f.write(g + "dfn", s.dfn, "N", "last normal force change per pair");
  f.write(g + "ft", s.ft, "N", "last tangential force per pair");
  io::RunWriter::write_events(f, "/resume/events", events_);  // so far, before the detectors were finished
}

void RunRecorder::checkpoint(const ResponseEngine& e, const LoopState& loop) {
  h5::File c = h5::File::create(dir_ + "/" + run_files::checkpoint);
  write_provenance(c, provenance_);
  c.attr("/", "status", std::string("checkpoint"));
  writer_->copy_series(c);
  write_resume_state(c, e, loop);
  c.commit();
}

std::string RunRecorder::resume_source(const std::string& dir) {
  std::string best;
  double best_step = -1.0;
  for (const char* name : {run_files::interrupted, run_files::checkpoint}) {
    const std::string p = dir + "/" + name;
    if (!std::filesystem::exists(p)) continue;
    const h5::File f = h5::File::open(p);
    if (!f.has_attr("/resume", "step")) continue;
    const double step = f.read_attr_double("/resume", "step");
    if (step > best_step) best = p, best_step = step;
  }
  if (best.empty())
    throw InputError(dir + ": nothing to resume (no " + run_files::interrupted + " or " + run_files::checkpoint +
                     " with a resume state); run without --resume");
  return best;
}

void RunRecorder::resume(const std::string& path, ResponseEngine& e, LoopState& loop) {
  const h5::File src = h5::File::open(path);
  io::check_layout(src);
  if (!src.has_attr("/resume", "step")) throw InputError(path + ": holds no resume state");
  // The scene is compared key by key by the caller (cli/cmd_run.cpp), which knows the keys that
  // do not shape the run.
  if (src.read_attr_string("/resume", "reference_hash") != reference_hash_)
    throw InputError(path + ": was recorded on another packing; resume needs the same packing");
  const long threads = static_cast<long>(src.read_attr_double("/resume", "threads"));
  if (threads != omp_get_max_threads())
    std::fprintf(stderr,
                 "granwave: note: %s was recorded with %ld threads, resumed with %d: the result is the "
                 "bits of an uninterrupted run only for the same thread count\n",
                 path.c_str(), threads, omp_get_max_threads());
  writer_->append_series(src);
  // The detectors are deterministic functions of the samples: fed them again, they are where they were.
  if (const std::size_t np = setup_.probe_cells.size(); np > 0) {
    const auto times = src.read_doubles("/probes/time"), syy = src.read_doubles("/probes/sigma_yy");
    for (std::size_t r = 0; r < times.size(); ++r)
      for (std::size_t k = 0; k < np; ++k) detectors_[k].push(times[r], syy[r * np + k]);
  }
  events_ = io::read_events(src, "/resume/events");
  ResponseEngine::State s;
  s.steps = static_cast<long>(src.read_attr_double("/resume", "step"));
  s.time = src.read_attr_double("/resume", "time");
  s.nonlinear.opened = src.read_attr_integer("/resume", "nonlinear_opened", 0, std::numeric_limits<long>::max());
  s.nonlinear.slid = src.read_attr_integer("/resume", "nonlinear_slid", 0, std::numeric_limits<long>::max());
  s.nonlinear.closed = src.read_attr_integer("/resume", "nonlinear_closed", 0, std::numeric_limits<long>::max());
  s.nonlinear.max_excess = src.read_attr_double("/resume", "nonlinear_max_excess");
  const std::string g = "/resume/engine/";
  s.ux = src.read_doubles(g + "ux"), s.uy = src.read_doubles(g + "uy"), s.theta = src.read_doubles(g + "theta");
  s.vx = src.read_doubles(g + "vx"), s.vy = src.read_doubles(g + "vy"), s.omega = src.read_doubles(g + "omega");
  s.fx = src.read_doubles(g + "fx"), s.fy = src.read_doubles(g + "fy"), s.torque = src.read_doubles(g + "torque");
  s.ux_built = src.read_doubles(g + "ux_built"), s.uy_built = src.read_doubles(g + "uy_built");
  s.pair_i = src.read_ints(g + "pair_i"), s.pair_j = src.read_ints(g + "pair_j");
  s.spring = src.read_doubles(g + "spring");
  s.dfx = src.read_doubles(g + "dfx"), s.dfy = src.read_doubles(g + "dfy");
  s.tqa = src.read_doubles(g + "tqa"), s.tqb = src.read_doubles(g + "tqb");
  s.dfn = src.read_doubles(g + "dfn"), s.ft = src.read_doubles(g + "ft");
  try {
    e.restore_state(s);
  } catch (const InputError& err) {
    throw InputError(path + ": " + err.what());
  }
  loop.max_work = src.read_attr_double("/resume", "max_work");
  loop.max_ke = src.read_attr_double("/resume", "max_ke");
}

}  // namespace granwave
