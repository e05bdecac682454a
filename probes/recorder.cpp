#include "probes/recorder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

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

#include "io/text_file.h"
#include "probes/run_file.h"
#include "sim/errors.h"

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

// Removes what a killed run (SIGKILL, power loss) left behind, and says so: the file is garbage,
// but its name tells the user what happened.
void remove_stale(const std::string& dir) {
  std::error_code ec;
  std::vector<std::filesystem::path> stale;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const bool ours = name.rfind("run.", 0) == 0 || name.rfind("events.", 0) == 0;
    if (ours && name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0) stale.push_back(entry.path());
  }
  for (const auto& p : stale) {
    std::fprintf(stderr, "granwave: note: removing %s, left by a run that did not finish (killed?)\n", p.c_str());
    std::filesystem::remove(p, ec);
  }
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
// The event table (DESIGN §4) under `group`: /events of the run, /resume/events of a checkpoint.
void write_event_table(h5::File& f, const std::string& group, const std::vector<RunEvent>& events) {
  std::vector<std::string> kind, rule, unit;
  std::vector<double> step, time, probe, value;
  for (const auto& ev : events) {
    // A value without its unit would be read as the N/m of the probe events.
    if (ev.unit.empty()) throw std::logic_error("event '" + ev.kind + "' has no unit");
    kind.push_back(ev.kind);
    rule.push_back(ev.rule);
    unit.push_back(ev.unit);
    step.push_back(static_cast<double>(ev.step));
    time.push_back(ev.time);
    probe.push_back(ev.probe);
    value.push_back(ev.value);
  }
  f.write_strings(group + "/kind", kind, "event kind: perturb, front, A, B, front', A', B', equilibrium, hybrid_fallback, max_time, unstable");
  f.write_strings(group + "/rule", rule, "the rule that fired, with its parameter values");
  f.write(group + "/step", step, "1", "step at which the event was recorded");
  f.write(group + "/time", time, "s", "time of the event");
  f.write(group + "/probe", probe, "1", "probe index, -1 for engine events");
  f.write(group + "/value", value, "N/m, N, J or 1: see unit", "value of the event, in the unit of the same row of unit");
  f.write_strings(group + "/unit", unit, "unit of value: N/m (sigma_yy at the probe), N (a force), J (an energy), 1 (a count: hybrid_fallback)");
}
}  // namespace

FolderLock::FolderLock(const std::string& dir) : path_(dir + "/.granwave-run.lock") {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError(path_ + ": cannot create the run lock: " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(dir + ": another granwave run is writing to this folder; wait for it, or give --out another folder");
  }
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());
  ::close(fd_);
}

RunRecorder::RunRecorder(const std::string& dir, const Provenance& prov, const ResponseEngine& e, RecorderSetup setup,
                         const std::vector<std::pair<std::string, double>>& root_attrs)
    : dir_(dir), lock_(dir), provenance_(prov), reference_hash_(reference_hash(e)), setup_(std::move(setup)) {
  remove_stale(dir);
  file_ = std::make_unique<h5::File>(h5::File::create(dir + "/run.h5"));
  h5::File& f = *file_;
  write_provenance(f, prov);
  f.attr("/", "status", std::string("running"));
  for (const auto& [k, v] : root_attrs) f.attr("/", k, v);
  const Grains& g = e.reference();
  f.write("/reference/x", g.x, "m", "reference grain centre x");
  f.write("/reference/y", g.y, "m", "reference grain centre y");
  f.write("/reference/radius", g.radius, "m", "grain radius");
  f.write("/reference/is_wall", g.is_wall, "1", "1 = frozen wall grain");
  {
    std::vector<int> ci, cj;
    std::vector<double> fn;
    const auto& nl = e.neighbors();
    for (std::size_t p = 0; p < nl.size(); ++p) {
      const int a = nl.i[p], b = nl.j[p];
      const double r = std::hypot(e.box().dx(g.x[a], g.x[b]), e.box().dy(g.y[a], g.y[b]));
      const double w = 0.5 * (g.radius[a] + g.radius[b] - r);
      if (w <= 0.0) continue;
      ci.push_back(a);
      cj.push_back(b);
      fn.push_back(e.law().normal_force(w, 2.0 * g.radius[a] * g.radius[b] / (g.radius[a] + g.radius[b])));
    }
    f.write("/reference/contact_i", ci, "1", "first grain of each reference contact");
    f.write("/reference/contact_j", cj, "1", "second grain of each reference contact");
    f.write("/reference/fn", fn, "N", "normal force of each reference contact");
  }
  f.ensure_group("/grid");
  f.attr("/grid", "cell", setup_.grid.cell);
  f.attr("/grid", "origin_x", setup_.grid.x0);
  f.attr("/grid", "origin_y", setup_.grid.y0);
  f.attr("/grid", "ix_min", static_cast<long>(setup_.grid.ix_min));
  f.attr("/grid", "iy_min", static_cast<long>(setup_.grid.iy_min));
  f.attr("/grid", "nx", static_cast<long>(setup_.grid.nx));
  f.attr("/grid", "ny", static_cast<long>(setup_.grid.ny));
  f.attr("/grid", "lx", e.box().lx);
  f.attr("/grid", "ly", e.box().ly);
  f.write("/box", std::vector<double>{e.box().lx, e.box().ly}, "m", "box size [Lx, Ly]; x periodic, y between walls");
  f.attr("/grid", "units", std::string("cell and origin in m; indices in cells of side l"));
  std::vector<double> pos;
  std::vector<probes::Probe> probes;
  for (const auto& c : setup_.probe_cells) {
    pos.push_back(c.ix);
    pos.push_back(c.iy);
    probes.push_back({c});
  }
  const std::size_t np = setup_.probe_cells.size();
  f.write_matrix("/probes/position", pos, np, 2, "l", "probe cell (x, y) in units of l from the force, y upward");
  stress_ = std::make_unique<probes::ResponseStress>(setup_.grid, probes, e);
  for (std::size_t k = 0; k < np; ++k) detectors_.emplace_back(setup_.contexts[k], setup_.rules);
  t_time_ = std::make_unique<h5::Table>(f, "/probes/time", 1, "s", "sample time, t = 0 when the force is applied");
  t_step_ = std::make_unique<h5::Table>(f, "/probes/step", 1, "1", "step index of the sample");
  if (np) {
    const std::string d = "response stress sigma^per - sigma^ref at each probe, compression positive";
    t_sxx_ = std::make_unique<h5::Table>(f, "/probes/sigma_xx", np, "N/m", d + " (xx)");
    t_syy_ = std::make_unique<h5::Table>(f, "/probes/sigma_yy", np, "N/m", d + " (yy)");
    t_sxy_ = std::make_unique<h5::Table>(f, "/probes/sigma_xy", np, "N/m", d + " (xy)");
  }
  t_ke_ = std::make_unique<h5::Table>(f, "/probes/kinetic_energy", 1, "J", "kinetic energy of the response");
  if (setup_.snapshots) {
    const std::size_t cells = setup_.grid.size();
    s_time_ = std::make_unique<h5::Table>(f, "/snapshots/time", 1, "s", "snapshot time");
    const std::string d = "response field, row-major (iy - iy_min)*nx + (ix - ix_min)";
    s_xx_ = std::make_unique<h5::Table>(f, "/snapshots/sigma_xx", cells, "N/m", d, 4);
    s_yy_ = std::make_unique<h5::Table>(f, "/snapshots/sigma_yy", cells, "N/m", d, 4);
    s_xy_ = std::make_unique<h5::Table>(f, "/snapshots/sigma_xy", cells, "N/m", d, 4);
  }
  last_flush_ = std::chrono::steady_clock::now();
}

RunRecorder::~RunRecorder() = default;

const std::vector<probes::Stress>& RunRecorder::probe_stress(const ResponseEngine& e) { return stress_->probes(e); }

probes::StressField RunRecorder::field(const ResponseEngine& e) const { return stress_->field(e); }

void RunRecorder::sample(const ResponseEngine& e) {
  const double t = e.time(), step = static_cast<double>(e.steps()), ke = e.kinetic_energy();
  t_time_->append(&t);
  t_step_->append(&step);
  t_ke_->append(&ke);
  if (setup_.probe_cells.empty()) return;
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
  t_sxx_->append(row_xx_);
  t_syy_->append(row_yy_);
  t_sxy_->append(row_xy_);
}

void RunRecorder::snapshot(const ResponseEngine& e) {
  if (!setup_.snapshots) return;
  const auto fld = field(e);
  const double t = e.time();
  s_time_->append(&t);
  s_xx_->append(fld.xx);
  s_yy_->append(fld.yy);
  s_xy_->append(fld.xy);
}

bool RunRecorder::reflections_in() const {
  const std::size_t np = setup_.probe_cells.size();
  std::vector<bool> seen(np, false);
  for (const auto& ev : events_)
    if (ev.kind == "B'" && ev.probe >= 0 && static_cast<std::size_t>(ev.probe) < np) seen[ev.probe] = true;
  return np > 0 && std::all_of(seen.begin(), seen.end(), [](bool b) { return b; });
}

void RunRecorder::event(RunEvent ev) { events_.push_back(std::move(ev)); }

void RunRecorder::attribute(const std::string& name, double value) { file_->attr("/", name, value); }

void RunRecorder::flush_if_due(double seconds) {
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_flush_).count() < seconds) return;
  file_->flush();
  last_flush_ = now;
}

std::string RunRecorder::finish(const ResponseEngine& e, const std::string& status, const LoopState* loop) {
  h5::File& f = *file_;
  // Before the detectors are finished: a resume continues them.
  if (loop) write_resume_state(f, e, *loop);
  for (std::size_t k = 0; k < detectors_.size(); ++k)
    for (const auto& ev : detectors_[k].finish())
      events_.push_back({ev.kind, static_cast<long>(e.steps()), ev.time, static_cast<int>(k), ev.value, ev.rule, "N/m"});
  const auto fld = field(e);
  const std::size_t ny = setup_.grid.ny, nx = setup_.grid.nx;
  const std::string d = "final response field sigma^per - sigma^ref on the cell grid, compression positive";
  f.write_matrix("/static/sigma_xx", fld.xx, ny, nx, "N/m", d + " (xx)");
  f.write_matrix("/static/sigma_yy", fld.yy, ny, nx, "N/m", d + " (yy)");
  f.write_matrix("/static/sigma_xy", fld.xy, ny, nx, "N/m", d + " (xy)");
  f.write("/static/ux", e.ux, "m", "final displacement x of every grain from the reference");
  f.write("/static/uy", e.uy, "m", "final displacement y of every grain from the reference");
  {
    // Per reference contact (same order as /reference/contact_i, _j).
    const auto& nl = e.neighbors();
    const Grains& g = e.reference();
    std::vector<double> dfn, dft;
    for (std::size_t p = 0; p < nl.size(); ++p) {
      const int a = nl.i[p], b = nl.j[p];
      const double r = std::hypot(e.box().dx(g.x[a], g.x[b]), e.box().dy(g.y[a], g.y[b]));
      if (0.5 * (g.radius[a] + g.radius[b] - r) <= 0.0) continue;
      dfn.push_back(e.normal_force_change()[p]);
      dft.push_back(e.tangential_force().empty() ? 0.0 : e.tangential_force()[p]);
    }
    f.write("/static/dfn", dfn, "N", "final change of normal force per reference contact");
    f.write("/static/dft", dft, "N", "final tangential force per reference contact (zero in the reference)");
  }
  write_event_table(f, "/events", events_);
  f.attr("/", "status", status);
  for (auto* t : {&t_time_, &t_step_, &t_sxx_, &t_syy_, &t_sxy_, &t_ke_, &s_time_, &s_xx_, &s_yy_, &s_xy_}) t->reset();
  // Only a complete run replaces run.h5 and events.jsonl; any other ends beside them.
  const bool complete = status == run_file::status_complete;
  const std::string final_path = dir_ + (complete ? "/run.h5" : "/run." + status + ".h5");
  f.commit(final_path);
  write_events_jsonl(dir_ + (complete ? "/events.jsonl" : "/events." + status + ".jsonl"), events_);
  // The checkpoint is older than what was just written; a completed resume supersedes its source.
  std::error_code ec;
  std::filesystem::remove(dir_ + "/" + run_files::checkpoint, ec);
  if (complete && !resumed_from_.empty()) {
    std::filesystem::remove(resumed_from_, ec);
    if (resumed_from_ == dir_ + "/" + run_files::interrupted)
      std::filesystem::remove(dir_ + "/events." + run_file::status_interrupted + ".jsonl", ec);
  }
  return final_path;
}

// ---- Resume: a checkpoint or an interrupted file holds, under /resume, everything the run
// loop, the engine and the recorder carry between steps; the samples are the file's own tables.
// The online detectors are restored by feeding them the recorded samples again (they are
// deterministic functions of the samples).

std::vector<RunRecorder::NamedTable> RunRecorder::tables() const {
  std::vector<NamedTable> out = {{"/probes/time", t_time_.get()},
                                 {"/probes/step", t_step_.get()},
                                 {"/probes/sigma_xx", t_sxx_.get()},
                                 {"/probes/sigma_yy", t_syy_.get()},
                                 {"/probes/sigma_xy", t_sxy_.get()},
                                 {"/probes/kinetic_energy", t_ke_.get()},
                                 {"/snapshots/time", s_time_.get()},
                                 {"/snapshots/sigma_xx", s_xx_.get()},
                                 {"/snapshots/sigma_yy", s_yy_.get()},
                                 {"/snapshots/sigma_xy", s_xy_.get()}};
  out.erase(std::remove_if(out.begin(), out.end(), [](const NamedTable& t) { return t.table == nullptr; }), out.end());
  return out;
}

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
  write_event_table(f, "/resume/events", events_);  // so far, before the detectors were finished
}

void RunRecorder::checkpoint(const ResponseEngine& e, const LoopState& loop) {
  h5::File c = h5::File::create(dir_ + "/" + run_files::checkpoint);
  write_provenance(c, provenance_);
  c.attr("/", "status", std::string("checkpoint"));
  for (const auto& t : tables()) {
    const auto v = file_->read_doubles(t.name);
    c.write_matrix(t.name, v, t.table->rows(), t.table->cols(), file_->read_attr_string(t.name, "units"),
                   file_->read_attr_string(t.name, "description"));
  }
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
  if (!src.has_attr("/resume", "step")) throw InputError(path + ": holds no resume state");
  if (src.read_attr_string("/", "scene") != provenance_.scene_text)
    throw InputError(path + ": was recorded with another resolved scene (compare its 'scene' attribute with the "
                            "scene and --set options now); resume needs the same scene");
  if (src.read_attr_string("/resume", "reference_hash") != reference_hash_)
    throw InputError(path + ": was recorded on another packing; resume needs the same packing");
  const long threads = static_cast<long>(src.read_attr_double("/resume", "threads"));
  if (threads != omp_get_max_threads())
    std::fprintf(stderr,
                 "granwave: note: %s was recorded with %ld threads, resumed with %d: the result is the "
                 "bits of an uninterrupted run only for the same thread count\n",
                 path.c_str(), threads, omp_get_max_threads());
  for (const auto& t : tables()) {
    if (t.table->rows() != 0) throw std::logic_error("RunRecorder::resume after samples were recorded");
    const auto v = src.read_doubles(t.name);
    const std::size_t cols = t.table->cols();
    if (cols == 0 || v.size() % cols != 0) throw InputError(path + ": " + t.name + " does not match the probes");
    t.table->append_rows(v.data(), v.size() / cols);
  }
  const auto times = src.read_doubles("/probes/time");
  const auto syy = setup_.probe_cells.empty() ? std::vector<double>{} : src.read_doubles("/probes/sigma_yy");
  const std::size_t np = setup_.probe_cells.size();
  if (syy.size() != times.size() * np) throw InputError(path + ": /probes/sigma_yy does not match /probes/time");
  for (std::size_t r = 0; r < times.size(); ++r)
    for (std::size_t k = 0; k < np; ++k) detectors_[k].push(times[r], syy[r * np + k]);
  const auto kind = src.read_strings("/resume/events/kind"), rule = src.read_strings("/resume/events/rule");
  const auto step = src.read_doubles("/resume/events/step"), time = src.read_doubles("/resume/events/time");
  const auto probe = src.read_doubles("/resume/events/probe"), value = src.read_doubles("/resume/events/value");
  const std::size_t ne = kind.size();
  // Checkpoints of earlier versions have no units: theirs were N/m at probes, J for unstable, N else.
  std::vector<std::string> unit;
  if (src.exists("/resume/events/unit"))
    unit = src.read_strings("/resume/events/unit");
  else
    for (std::size_t k = 0; k < ne && k < probe.size(); ++k)
      unit.push_back(probe[k] >= 0 ? "N/m" : kind[k] == "unstable" ? "J" : "N");
  if (unit.size() != ne || rule.size() != ne || step.size() != ne || time.size() != ne || probe.size() != ne || value.size() != ne)
    throw InputError(path + ": /resume/events datasets differ in length");
  events_.clear();
  for (std::size_t k = 0; k < ne; ++k)
    events_.push_back({kind[k], static_cast<long>(step[k]), time[k], static_cast<int>(probe[k]), value[k], rule[k], unit[k]});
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
  resumed_from_ = path;
}

}  // namespace granwave
