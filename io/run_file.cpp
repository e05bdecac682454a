#include "io/run_file.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/errors.h"
#include "io/granwave_file.h"

namespace granwave::io {

namespace {

using h5::Table;

std::string str(std::size_t v) { return std::to_string(v); }

std::string shape_text(const std::vector<std::size_t>& s) {
  std::string o = "(";
  for (std::size_t k = 0; k < s.size(); ++k) o += (k ? ", " : "") + str(s[k]);
  return o + (s.size() == 1 ? ",)" : ")");
}

// A dataset of exactly `want` (InputError naming it otherwise).
void require_shape(const h5::File& f, const std::string& name, const std::vector<std::size_t>& want) {
  if (!f.exists(name)) throw InputError(f.path() + ": missing dataset " + name + " (run.h5 layout: io/run_file.h)");
  const auto got = f.shape(name);
  if (got != want)
    throw InputError(f.path() + ": " + name + " has shape " + shape_text(got) + ", expected " + shape_text(want));
}

double finite_attr(const h5::File& f, const std::string& obj, const std::string& name) {
  if (!f.exists(obj) || !f.has_attr(obj, name))
    throw InputError(f.path() + ": missing attribute " + obj + "@" + name + " (run.h5 layout: io/run_file.h)");
  const double v = f.read_attr_double(obj, name);
  if (!std::isfinite(v)) throw InputError(f.path() + ": attribute " + obj + "@" + name + " is not a finite number");
  return v;
}

int int_attr(const h5::File& f, const std::string& obj, const std::string& name) {
  finite_attr(f, obj, name);
  return static_cast<int>(f.read_attr_integer(obj, name, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
}

std::string string_attr(const h5::File& f, const std::string& name, const std::string& fallback) {
  return f.has_attr("/", name) ? f.read_attr_string("/", name) : fallback;
}

double double_attr(const h5::File& f, const std::string& name) {
  return f.has_attr("/", name) ? f.read_attr_double("/", name) : std::numeric_limits<double>::quiet_NaN();
}

// Times of a series group, checked against the group's integer steps and its fields: the rows
// every dataset has (a recorder interrupted between its tables may leave them one row apart).
std::vector<double> series_times(const h5::File& f, const std::string& group, const std::vector<std::string>& fields,
                                 const std::vector<std::size_t>& row_shape) {
  if (!f.exists(group + "/time")) return {};
  auto t = f.read_doubles(group + "/time");
  const auto ts = f.shape(group + "/time");
  if (ts.size() != 1) throw InputError(f.path() + ": " + group + "/time has shape " + shape_text(ts) + ", expected (T,)");
  require_shape(f, group + "/step", ts);
  if (f.type_class(group + "/step") != "integer") throw InputError(f.path() + ": " + group + "/step must hold integers");
  for (const auto& name : fields) {
    const std::string d = group + "/" + name;
    if (!f.exists(d)) throw InputError(f.path() + ": missing dataset " + d + " beside " + group + "/time");
    const auto s = f.shape(d);
    if (s.size() != row_shape.size() + 1 || !std::equal(row_shape.begin(), row_shape.end(), s.begin() + 1))
      throw InputError(f.path() + ": " + d + " has shape " + shape_text(s) + ", expected (T, " +
                       shape_text(row_shape).substr(1));
    t.resize(std::min<std::size_t>(t.size(), s[0]));
  }
  return t;
}

// Every axis of the series groups is a dimension scale of the group, as netCDF-4 writes
// coordinates: xarray and h5netcdf open /probes, /snapshots, /grain_snapshots with every dimension
// named and labelled (h5netcdf refuses a dataset with some axes labelled and some not).
std::vector<std::int64_t> indices(std::size_t n) {
  std::vector<std::int64_t> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = static_cast<std::int64_t>(k);
  return v;
}

void write_axes(h5::File& f, const RunGrid& grid, std::size_t grains, const RunSeries& series) {
  const std::vector<std::string> xy{"x", "y"}, c{"sigma_xx", "sigma_yy", "sigma_xy"};
  f.write("/probes/probe", indices(series.probes), "1",
          "probe index: the column of the /probes/sigma_* series, the row of position");
  f.write_strings("/probes/axis", xy, "component of each row of /probes/position");
  std::vector<std::string> of_time{"/probes/step", "/probes/kinetic_energy"}, per_probe;
  if (series.probes)
    for (const std::string& k : c) per_probe.push_back("/probes/" + k);
  of_time.insert(of_time.end(), per_probe.begin(), per_probe.end());
  f.attach_scale("/probes/time", of_time);
  f.attach_scale("/probes/probe", {"/probes/position"}, 0);
  f.attach_scale("/probes/probe", per_probe, 1);
  f.attach_scale("/probes/axis", {"/probes/position"}, 1);
  if (series.snapshots) {
    std::vector<double> x(static_cast<std::size_t>(grid.nx)), y(static_cast<std::size_t>(grid.ny));
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = grid.ix_min + static_cast<double>(k);
    for (std::size_t k = 0; k < y.size(); ++k) y[k] = grid.iy_min + static_cast<double>(k);
    f.write("/snapshots/x", x, "l", "centre x of each column of cells, in l from the force");
    f.write("/snapshots/y", y, "l", "centre y of each row of cells, in l from the force, y upward");
    std::vector<std::string> fields;
    for (const std::string& k : c) fields.push_back("/snapshots/" + k);
    std::vector<std::string> of_time = fields;
    of_time.push_back("/snapshots/step");
    f.attach_scale("/snapshots/time", of_time);
    f.attach_scale("/snapshots/y", fields, 1);
    f.attach_scale("/snapshots/x", fields, 2);
  }
  if (series.grain_snapshots) {
    const std::string g = "/grain_snapshots/";
    f.write(g + "grain", indices(grains), "1", "grain index: the row of /reference");
    f.write_strings(g + "axis", xy, "component of each grain's vector");
    std::vector<std::string> fields;
    for (const char* k : {"position", "displacement", "velocity", "force_change"}) fields.push_back(g + k);
    std::vector<std::string> of_time = fields;
    of_time.push_back(g + "step");
    f.attach_scale(g + "time", of_time);
    f.attach_scale(g + "grain", fields, 1);
    f.attach_scale(g + "axis", fields, 2);
  }
}

// /wavefield's grid, medium and axes; the samples are its tables.
void write_wave_layout(h5::File& f, const WaveFieldLayout& w) {
  const std::string g = "/wavefield/";
  f.write(g + "y", w.y, "l", "centre y of each band, in l from the force, y upward");
  f.write(g + "x", w.x, "l", "centre x of each bin, x - x_force in l, in (-Lx/2, Lx/2]; bin i at i Lx/nx modulo Lx");
  f.write_strings(g + "component", {wave_components, wave_components + 4},
                  "component of each value: displacement ux, uy [m], velocity vx, vy [m/s]");
  f.write_array(g + "count", w.count, {static_cast<std::size_t>(w.ny), static_cast<std::size_t>(w.nx)}, "1",
                "grains averaged in each cell (" + w.left_out + " left out); an empty cell holds 0");
  const std::string d = "/wavefield";
  f.attr(d, "bin_m", w.bin);
  f.attr(d, "band_m", w.band);
  f.attr(d, "lx_m", w.lx);
  f.attr(d, "damping", w.damping);
  f.attr(d, "bulk", w.bulk);
  f.attr(d, "shear", w.shear);
  f.attr(d, "density", w.density);
  f.attr(d, "c_l", w.c_l);
  f.attr(d, "c_t", w.c_t);
  f.attr(d, "unit", std::string("bin_m, band_m, lx_m in m; damping in 1/s; bulk, shear in N/m; density in kg/m^2; "
                                "c_l, c_t in m/s"));
  f.attr(d, "moduli", std::string("relaxed moduli of the reference packing's stiffness matrix (granwave modes): "
                                  "c_l = sqrt((bulk + shear)/density), c_t = sqrt(shear/density)"));
  f.attr(d, "left_out", w.left_out);
  f.attr(d, "position_frame", force_frame("/wavefield@band_m") + "; cell (j, i) is band y[j], bin x[i]");
}

void attach_wave_axes(h5::File& f) {
  const std::string g = "/wavefield/";
  f.attach_scale(g + "time", {g + "values", g + "step"});
  f.attach_scale(g + "y", {g + "values"}, 1);
  f.attach_scale(g + "y", {g + "count"}, 0);
  f.attach_scale(g + "x", {g + "values"}, 2);
  f.attach_scale(g + "x", {g + "count"}, 1);
  f.attach_scale(g + "component", {g + "values"}, 3);
}

}  // namespace

void check_layout(const h5::File& f) {
  if (!f.has_attr("/", "layout_version")) {
    if (f.exists("/grains/x") && !f.exists("/reference/x"))
      throw InputError(f.path() + ": this is a packing (the packing.h5 of 'granwave prepare'), not a run.h5; "
                       "'granwave run SCENE --packing " + f.path() + "' runs the point force on it and writes the "
                       "run.h5 to pass here");
    if (!f.exists("/reference/x")) {
      // Another of granwave's files: say which, and what reads it.
      const std::string what = f.exists("/statics") ? "an analysis.h5 (of 'granwave analyze'; 'granwave figures' "
                                                      "and 'granwave render' read it)"
                               : f.exists("/moduli") ? "a modes.h5 (of 'granwave modes'; 'granwave info' lists it)"
                                                     : "not a granwave run.h5 (no /reference, no layout_version)";
      throw InputError(f.path() + ": " + (what[0] == 'n' ? what : "this is " + what + ", not a run.h5"));
    }
    const std::string by = f.has_attr("/", "granwave_version") ? f.read_attr_string("/", "granwave_version") : "unknown";
    throw InputError(f.path() + ": run.h5 layout version 1 (written by granwave " + by +
                     "); this granwave reads layout version " + std::to_string(run_file::layout_version) +
                     " only (times as (T), snapshots as (S, ny, nx), integer steps). Rerun 'granwave run' on the "
                     "same scene (kept in the file's 'scene' attribute) to rewrite it, or read it with the granwave "
                     "that wrote it");
  }
  const long v = f.read_attr_integer("/", "layout_version", 0, 1L << 30);
  if (v != run_file::layout_version)
    throw InputError(f.path() + ": run.h5 layout version " + std::to_string(v) + "; this granwave reads version " +
                     std::to_string(run_file::layout_version) +
                     (v > run_file::layout_version ? " (the file is from a newer granwave: update granwave)" : ""));
}

// ---- Writer

RunWriter::RunWriter(const std::string& path, const RunReference& ref, const RunGrid& grid,
                     const std::vector<double>& probe_position, const GridStress* reference_stress, RunSeries series)
    : file_(std::make_unique<h5::File>(h5::File::create(path))), grid_(grid), grains_(ref.x.size()) {
  h5::File& f = *file_;
  f.attr("/", "layout", std::string("granwave run"));
  f.attr("/", "layout_version", run_file::layout_version);
  f.write("/reference/x", ref.x, "m", "reference grain centre x");
  f.write("/reference/y", ref.y, "m", "reference grain centre y");
  f.write("/reference/radius", ref.radius, "m", "grain radius");
  f.write("/reference/is_wall", ref.is_wall, "1", "1 = frozen wall grain");
  f.write("/reference/contact_i", ref.contact_i, "1", "first grain of each reference contact");
  f.write("/reference/contact_j", ref.contact_j, "1", "second grain of each reference contact");
  f.write("/reference/fn", ref.fn, "N", "normal force of each reference contact");
  f.attr("/reference", "position_frame", box_frame);
  const std::vector<std::size_t> cells{static_cast<std::size_t>(grid.ny), static_cast<std::size_t>(grid.nx)};
  if (reference_stress) {
    const std::string d = "coarse-grained stress of the reference packing sigma^ref on the cell grid, compression positive";
    f.write_array("/reference/sigma_xx", reference_stress->xx, cells, "N/m", d + " (xx)");
    f.write_array("/reference/sigma_yy", reference_stress->yy, cells, "N/m", d + " (yy)");
    f.write_array("/reference/sigma_xy", reference_stress->xy, cells, "N/m", d + " (xy)");
  }
  f.ensure_group("/grid");
  f.attr("/grid", "cell", grid.cell);
  f.attr("/grid", "origin_x", grid.origin_x);
  f.attr("/grid", "origin_y", grid.origin_y);
  f.attr("/grid", "ix_min", static_cast<long>(grid.ix_min));
  f.attr("/grid", "iy_min", static_cast<long>(grid.iy_min));
  f.attr("/grid", "nx", static_cast<long>(grid.nx));
  f.attr("/grid", "ny", static_cast<long>(grid.ny));
  f.attr("/grid", "lx", grid.lx);
  f.attr("/grid", "ly", grid.ly);
  f.attr("/grid", "unit", std::string("cell, origin_x, origin_y, lx, ly in m; indices in cells of side l"));
  f.attr("/grid", "position_frame", box_frame + "; cell (ix, iy) lies (ix, iy) cells [l] from the force");
  f.write("/box", std::vector<double>{grid.lx, grid.ly}, "m", "box size [Lx, Ly]; x periodic, y between walls");
  if (probe_position.size() != 2 * series.probes)
    throw std::logic_error("RunWriter: probe_position must hold (x, y) of every probe");
  f.write_matrix("/probes/position", probe_position, series.probes, 2, "l",
                 "probe cell (x, y) in units of l from the force, y upward");
  f.attr("/probes", "position_frame", force_frame("/grid@cell"));
  using T = Table::Type;
  p_time_ = std::make_unique<Table>(f, "/probes/time", std::vector<std::size_t>{}, T::f64, "s",
                                    "sample time, t = 0 when the force is applied");
  p_step_ = std::make_unique<Table>(f, "/probes/step", std::vector<std::size_t>{}, T::i64, "1", "step of each sample");
  p_ke_ = std::make_unique<Table>(f, "/probes/kinetic_energy", std::vector<std::size_t>{}, T::f64, "J",
                                  "kinetic energy of the response at each sample");
  if (series.probes) {
    const std::string d = "response stress sigma^per - sigma^ref at each probe (sample, probe), compression positive";
    const std::vector<std::size_t> row{series.probes};
    p_xx_ = std::make_unique<Table>(f, "/probes/sigma_xx", row, T::f64, "N/m", d + " (xx)");
    p_yy_ = std::make_unique<Table>(f, "/probes/sigma_yy", row, T::f64, "N/m", d + " (yy)");
    p_xy_ = std::make_unique<Table>(f, "/probes/sigma_xy", row, T::f64, "N/m", d + " (xy)");
  }
  if (series.snapshots) {
    s_time_ = std::make_unique<Table>(f, "/snapshots/time", std::vector<std::size_t>{}, T::f64, "s", "snapshot time");
    s_step_ = std::make_unique<Table>(f, "/snapshots/step", std::vector<std::size_t>{}, T::i64, "1", "step of each snapshot");
    const std::string d = "response field sigma^per - sigma^ref (snapshot, iy - iy_min, ix - ix_min), compression positive";
    s_xx_ = std::make_unique<Table>(f, "/snapshots/sigma_xx", cells, T::f64, "N/m", d + " (xx)", 4);
    s_yy_ = std::make_unique<Table>(f, "/snapshots/sigma_yy", cells, T::f64, "N/m", d + " (yy)", 4);
    s_xy_ = std::make_unique<Table>(f, "/snapshots/sigma_xy", cells, T::f64, "N/m", d + " (xy)", 4);
  }
  if (series.grain_snapshots) {
    const std::vector<std::size_t> row{grains_, 2};
    const std::string g = "/grain_snapshots/";
    g_time_ = std::make_unique<Table>(f, g + "time", std::vector<std::size_t>{}, T::f64, "s", "grain snapshot time");
    g_step_ = std::make_unique<Table>(f, g + "step", std::vector<std::size_t>{}, T::i64, "1", "step of each grain snapshot");
    g_pos_ = std::make_unique<Table>(f, g + "position", row, T::f64, "m", "grain centre (x, y): reference + u", 1);
    g_u_ = std::make_unique<Table>(f, g + "displacement", row, T::f64, "m", "displacement u (x, y) from the reference", 1);
    g_v_ = std::make_unique<Table>(f, g + "velocity", row, T::f64, "m/s", "grain velocity (x, y)", 1);
    g_f_ = std::make_unique<Table>(f, g + "force_change", row, T::f64, "N",
                                   "response force on each grain (x, y): total force now minus in the reference", 1);
    f.attr("/grain_snapshots", "position_frame", box_frame);
  }
  if (const WaveFieldLayout* w = series.wavefield) {
    if (w->y.size() != static_cast<std::size_t>(w->ny) || w->x.size() != static_cast<std::size_t>(w->nx) ||
        w->count.size() != w->cells())
      throw std::logic_error("RunWriter: the wave field's y, x and count must fit its ny x nx cells");
    const std::string g = "/wavefield/";
    w_time_ = std::make_unique<Table>(f, g + "time", std::vector<std::size_t>{}, T::f64, "s", "wave field sample time");
    w_step_ = std::make_unique<Table>(f, g + "step", std::vector<std::size_t>{}, T::i64, "1", "step of each sample");
    w_values_ = std::make_unique<Table>(
        f, g + "values", std::vector<std::size_t>{static_cast<std::size_t>(w->ny), static_cast<std::size_t>(w->nx), 4},
        T::f64, "m, m, m/s, m/s: see component",
        "mean displacement and velocity of the grains of each cell (sample, band, bin, component)", 1);
    write_wave_layout(f, *w);
    attach_wave_axes(f);
  }
  write_axes(f, grid, grains_, series);
}

RunWriter::~RunWriter() = default;

void RunWriter::sample(double time, long step, double ke, const std::vector<double>& xx, const std::vector<double>& yy,
                       const std::vector<double>& xy) {
  const std::int64_t s = step;
  p_time_->append(&time);
  p_step_->append(&s);
  p_ke_->append(&ke);
  if (!p_xx_) return;
  p_xx_->append(xx);
  p_yy_->append(yy);
  p_xy_->append(xy);
}

void RunWriter::snapshot(double time, long step, const GridStress& field) {
  if (!s_time_) throw std::logic_error("RunWriter::snapshot: the file was opened without snapshots");
  const std::int64_t s = step;
  s_time_->append(&time);
  s_step_->append(&s);
  s_xx_->append(field.xx);
  s_yy_->append(field.yy);
  s_xy_->append(field.xy);
}

void RunWriter::grain_snapshot(double time, long step, const GrainState& g) {
  if (!g_time_) throw std::logic_error("RunWriter::grain_snapshot: the file was opened without grain snapshots");
  for (const auto* v : {&g.position, &g.displacement, &g.velocity, &g.force_change})
    if (v->size() != 2 * grains_) throw std::logic_error("RunWriter::grain_snapshot: N x 2 values per field");
  const std::int64_t s = step;
  g_time_->append(&time);
  g_step_->append(&s);
  g_pos_->append(g.position);
  g_u_->append(g.displacement);
  g_v_->append(g.velocity);
  g_f_->append(g.force_change);
}

void RunWriter::wave_sample(double time, long step, const std::vector<double>& values) {
  if (!w_time_) throw std::logic_error("RunWriter::wave_sample: the file was opened without a wave field");
  if (values.size() != w_values_->cols()) throw std::logic_error("RunWriter::wave_sample: cells x 4 values");
  const std::int64_t s = step;
  w_time_->append(&time);
  w_step_->append(&s);
  w_values_->append(values);
}

void RunWriter::write_static(const GridStress& fld, const std::vector<double>& ux, const std::vector<double>& uy,
                             const std::vector<double>& dfn, const std::vector<double>& dft) {
  h5::File& f = *file_;
  const std::vector<std::size_t> cells{static_cast<std::size_t>(grid_.ny), static_cast<std::size_t>(grid_.nx)};
  const std::string d = "final response field sigma^per - sigma^ref on the cell grid, compression positive";
  f.write_array("/static/sigma_xx", fld.xx, cells, "N/m", d + " (xx)");
  f.write_array("/static/sigma_yy", fld.yy, cells, "N/m", d + " (yy)");
  f.write_array("/static/sigma_xy", fld.xy, cells, "N/m", d + " (xy)");
  f.write("/static/ux", ux, "m", "final displacement x of every grain from the reference");
  f.write("/static/uy", uy, "m", "final displacement y of every grain from the reference");
  f.write("/static/dfn", dfn, "N", "final change of normal force per reference contact");
  f.write("/static/dft", dft, "N", "final tangential force per reference contact (zero in the reference)");
}

void RunWriter::write_events(h5::File& f, const std::string& group, const std::vector<RunEvent>& events) {
  std::vector<std::string> kind, rule, unit;
  std::vector<std::int64_t> step;
  std::vector<int> probe;
  std::vector<double> time, value;
  for (const auto& ev : events) {
    // A value without its unit would be read as the N/m of the probe events.
    if (ev.unit.empty()) throw std::logic_error("event '" + ev.kind + "' has no unit");
    kind.push_back(ev.kind);
    rule.push_back(ev.rule);
    unit.push_back(ev.unit);
    step.push_back(ev.step);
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

std::vector<h5::Table*> RunWriter::tables() const {
  std::vector<h5::Table*> out;
  for (const auto* t : {&p_time_, &p_step_, &p_ke_, &p_xx_, &p_yy_, &p_xy_, &s_time_, &s_step_, &s_xx_, &s_yy_, &s_xy_,
                        &g_time_, &g_step_, &g_pos_, &g_u_, &g_v_, &g_f_, &w_time_, &w_step_, &w_values_})
    if (*t) out.push_back(t->get());
  return out;
}

std::size_t RunWriter::samples() const { return p_time_ ? p_time_->rows() : 0; }

void RunWriter::write_checkpoint(const std::string& path, const Provenance& provenance, const ResumeState& state) const {
  h5::File to = h5::File::create(path);
  write_provenance(to, provenance);
  to.attr("/", "status", std::string("checkpoint"));
  to.attr("/", "layout", std::string("granwave run"));
  to.attr("/", "layout_version", run_file::layout_version);
  for (const h5::Table* t : tables()) {
    const std::string unit = file_->read_attr_string(t->name(), "unit");
    const std::string desc = file_->read_attr_string(t->name(), "description");
    if (t->type() == Table::Type::i64) {
      to.write(t->name(), file_->read_int64s(t->name()), unit, desc);
    } else {
      std::vector<std::size_t> shape{t->rows()};
      shape.insert(shape.end(), t->row_shape().begin(), t->row_shape().end());
      to.write_array(t->name(), file_->read_doubles(t->name()), shape, unit, desc);
    }
  }
  write_resume(to, state);
  to.commit();
}

// ---- /resume: the engine's state (ResponseEngine::State), the run loop's and the events so far.

void RunWriter::write_resume(h5::File& f, const ResumeState& r) {
  const ResponseEngine::State& s = r.engine;
  f.ensure_group("/resume");
  f.attr("/resume", "description",
         std::string("state to continue this run bit for bit with 'granwave run --resume' (same scene, packing, "
                     "threads)"));
  f.attr("/resume", "reference_hash", r.reference_hash);
  f.attr("/resume", "threads", r.threads);
  f.attr("/resume", "step", s.steps);
  f.attr("/resume", "time", s.time);
  f.attr("/resume", "max_work", r.max_work);
  f.attr("/resume", "max_ke", r.max_ke);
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
  write_events(f, "/resume/events", r.events);
}

void RunWriter::append_series(const std::string& path) {
  const h5::File from = h5::File::open(path);
  check_layout(from);
  for (h5::Table* t : tables()) {
    if (t->rows() != 0) throw std::logic_error("RunWriter::append_series after samples were recorded");
    if (!from.exists(t->name()))
      throw InputError(from.path() + ": has no " + t->name() + " (recorded with other probes, snapshot or wave field settings?)");
    const auto shape = from.shape(t->name());
    std::vector<std::size_t> want{shape.empty() ? 0 : shape[0]};
    want.insert(want.end(), t->row_shape().begin(), t->row_shape().end());
    if (shape != want) throw InputError(from.path() + ": " + t->name() + " does not fit this run: shape " + shape_text(shape));
    if (t->type() == Table::Type::i64) {
      const auto v = from.read_int64s(t->name());
      t->append_rows(v.data(), want[0]);
    } else {
      const auto v = from.read_doubles(t->name());
      t->append_rows(v.data(), want[0]);
    }
  }
}

void RunWriter::commit(const std::string& final_path) {
  for (auto* t : {&p_time_, &p_step_, &p_ke_, &p_xx_, &p_yy_, &p_xy_, &s_time_, &s_step_, &s_xx_, &s_yy_, &s_xy_,
                  &g_time_, &g_step_, &g_pos_, &g_u_, &g_v_, &g_f_, &w_time_, &w_step_, &w_values_})
    t->reset();
  file_->commit(final_path);
}

// ---- Reader

std::vector<RunEvent> read_events(const h5::File& f, const std::string& group) {
  const auto kind = f.read_strings(group + "/kind");
  const std::size_t E = kind.size();
  for (const char* c : {"/rule", "/unit", "/step", "/time", "/probe", "/value"}) require_shape(f, group + c, {E});
  for (const char* c : {"/step", "/probe"})
    if (f.type_class(group + c) != "integer") throw InputError(f.path() + ": " + group + c + " must hold integers");
  const auto rule = f.read_strings(group + "/rule"), unit = f.read_strings(group + "/unit");
  const auto step = f.read_int64s(group + "/step");
  const auto probe = f.read_ints(group + "/probe");
  const auto time = f.read_doubles(group + "/time"), value = f.read_doubles(group + "/value");
  if (rule.size() != E || unit.size() != E) throw InputError(f.path() + ": the " + group + " columns have different lengths");
  std::vector<RunEvent> out;
  for (std::size_t e = 0; e < E; ++e) {
    if (step[e] < 0 || probe[e] < -1)
      throw InputError(f.path() + ": " + group + " row " + str(e) + " has a negative step or probe index");
    out.push_back({kind[e], static_cast<long>(step[e]), time[e], probe[e], value[e], rule[e], unit[e]});
  }
  return out;
}

double resume_step(const std::string& path) {
  const h5::File f = h5::File::open(path);
  return f.has_attr("/resume", "step") ? f.read_attr_double("/resume", "step") : -1.0;
}

ResumeFile read_resume(const std::string& path) {
  const h5::File src = h5::File::open(path);
  check_layout(src);
  if (!src.has_attr("/resume", "step")) throw InputError(path + ": holds no resume state");
  ResumeFile out;
  ResumeState& r = out.state;
  r.reference_hash = src.read_attr_string("/resume", "reference_hash");
  r.threads = static_cast<long>(src.read_attr_double("/resume", "threads"));
  if (src.exists("/probes/time")) out.time = src.read_doubles("/probes/time");
  if (src.exists("/probes/sigma_yy")) out.sigma_yy = src.read_doubles("/probes/sigma_yy");
  r.events = read_events(src, "/resume/events");
  ResponseEngine::State& s = r.engine;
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
  r.max_work = src.read_attr_double("/resume", "max_work");
  r.max_ke = src.read_attr_double("/resume", "max_ke");
  return out;
}

RunFile::RunFile(const std::string& path) : file_(h5::File::open(path)) {
  const h5::File& f = file_;
  check_layout(f);
  if (!f.exists("/reference/x")) throw InputError(path + ": not a run.h5 (no /reference/x)");
  if (!f.exists("/grid")) throw InputError(path + ": run.h5 without /grid");
  grid_.cell = finite_attr(f, "/grid", "cell");
  grid_.origin_x = finite_attr(f, "/grid", "origin_x");
  grid_.origin_y = finite_attr(f, "/grid", "origin_y");
  grid_.ix_min = int_attr(f, "/grid", "ix_min");
  grid_.iy_min = int_attr(f, "/grid", "iy_min");
  grid_.nx = int_attr(f, "/grid", "nx");
  grid_.ny = int_attr(f, "/grid", "ny");
  if (!(grid_.cell > 0) || grid_.nx <= 0 || grid_.ny <= 0)
    throw InputError(path + ": /grid has an empty or invalid cell grid (cell = " + std::to_string(grid_.cell) +
                     " m, nx = " + std::to_string(grid_.nx) + ", ny = " + std::to_string(grid_.ny) + ")");
  require_shape(f, "/box", {2});
  const auto box = f.read_doubles("/box");
  if (!(box[0] > 0) || !(box[1] > 0) || !std::isfinite(box[0]) || !std::isfinite(box[1]))
    throw InputError(path + ": /box must hold two positive lengths [Lx, Ly] in m");
  grid_.lx = box[0];
  grid_.ly = box[1];
  grains_ = f.shape("/reference/x").empty() ? 0 : f.shape("/reference/x")[0];
  for (const char* name : {"/reference/x", "/reference/y", "/reference/radius", "/reference/is_wall"})
    require_shape(f, name, {grains_});
  const std::vector<std::size_t> cells{static_cast<std::size_t>(grid_.ny), static_cast<std::size_t>(grid_.nx)};
  snapshot_times_ = series_times(f, "/snapshots", {"sigma_xx", "sigma_yy", "sigma_xy"}, cells);
  grain_times_ = series_times(f, "/grain_snapshots", {"position", "displacement", "velocity", "force_change"}, {grains_, 2});
}

RunAttributes RunFile::attributes() const {
  const h5::File& f = file_;
  RunAttributes a;
  if (!f.has_attr("/", "scene"))
    throw InputError(path() + ": missing root attribute 'scene' (the resolved scene); is this a granwave run.h5?");
  a.scene_text = f.read_attr_string("/", "scene");
  a.scene_name = string_attr(f, "scene_name", "");
  a.status = string_attr(f, "status", "unknown");
  a.granwave_version = string_attr(f, "granwave_version", "unknown");
  a.git_hash = string_attr(f, "git_hash", "unknown");
  a.command = string_attr(f, "command", "");
  a.seed = f.has_attr("/", "seed")
               ? f.read_attr_integer("/", "seed", std::numeric_limits<long>::min(), std::numeric_limits<long>::max())
               : 0;
  a.force_x = finite_attr(f, "/", "force_x_N");
  a.force_y = finite_attr(f, "/", "force_y_N");
  a.mean_force = double_attr(f, "mean_force_N");
  a.timestep = double_attr(f, "timestep_s");
  a.friction = finite_attr(f, "/", "friction");
  a.damping = double_attr(f, "damping_per_s");
  a.static_solve = double_attr(f, "static_solve_s");
  a.source = string_attr(f, "source", "point");
  a.source_pulse = string_attr(f, "source_pulse", "step");
  if (f.has_attr("/", "force_grain")) {
    const double g = f.read_attr_double("/", "force_grain");
    if (g >= 0 && g < static_cast<double>(grains_) && g == std::floor(g)) a.force_grain = static_cast<std::size_t>(g);
  }
  return a;
}

RunReference RunFile::reference() const {
  const h5::File& f = file_;
  RunReference r;
  r.x = f.read_doubles("/reference/x");
  r.y = f.read_doubles("/reference/y");
  r.radius = f.read_doubles("/reference/radius");
  r.is_wall = f.read_bytes("/reference/is_wall");
  r.contact_i = f.read_ints("/reference/contact_i");
  const std::size_t C = r.contact_i.size();
  require_shape(f, "/reference/contact_j", {C});
  require_shape(f, "/reference/fn", {C});
  r.contact_j = f.read_ints("/reference/contact_j");
  r.fn = f.read_doubles("/reference/fn");
  // A chunk zeroed with its checksum passes HDF5's check: refused as values these cannot all be
  // (grains on one point or of no size; a touching contact carries a force; a grain touching itself).
  f.require_no_zero_chunk("/reference/x", r.x);
  f.require_no_zero_chunk("/reference/y", r.y);
  f.require_no_zero_chunk("/reference/radius", r.radius);
  f.require_no_zero_chunk("/reference/fn", r.fn);
  for (std::size_t k = 0; k < C; ++k)
    if (r.contact_i[k] == r.contact_j[k])
      throw InputError(path() + ": reference contact " + str(k) + " joins grain " + std::to_string(r.contact_i[k]) +
                       " to itself (damaged file: /reference/contact_i or contact_j)");
  for (std::size_t k = 0; k < C; ++k)
    if (r.contact_i[k] < 0 || r.contact_j[k] < 0 || static_cast<std::size_t>(r.contact_i[k]) >= grains_ ||
        static_cast<std::size_t>(r.contact_j[k]) >= grains_)
      throw InputError(path() + ": reference contact " + str(k) + " joins grains " + std::to_string(r.contact_i[k]) +
                       " and " + std::to_string(r.contact_j[k]) + " but there are " + str(grains_));
  return r;
}

bool RunFile::has_reference_stress() const {
  return file_.exists("/reference/sigma_xx") && file_.exists("/reference/sigma_yy") && file_.exists("/reference/sigma_xy");
}

GridStress RunFile::reference_stress() const {
  GridStress s;
  const std::vector<std::size_t> cells{static_cast<std::size_t>(grid_.ny), static_cast<std::size_t>(grid_.nx)};
  for (auto [c, dst] : {std::pair{"sigma_xx", &s.xx}, {"sigma_yy", &s.yy}, {"sigma_xy", &s.xy}}) {
    require_shape(file_, std::string("/reference/") + c, cells);
    *dst = file_.read_doubles(std::string("/reference/") + c);
  }
  return s;
}

bool RunFile::has_probes() const { return file_.exists("/probes/position") && file_.exists("/probes/time"); }

ProbeSeries RunFile::probes() const {
  const h5::File& f = file_;
  ProbeSeries p;
  if (!f.exists("/probes/position")) throw InputError(path() + ": missing dataset /probes/position");
  const auto ps = f.shape("/probes/position");
  if (ps.size() != 2 || ps[1] != 2) throw InputError(path() + ": /probes/position has shape " + shape_text(ps) + ", expected (P, 2)");
  const std::size_t P = ps[0];
  p.position = f.read_doubles("/probes/position");
  if (!f.exists("/probes/time")) throw InputError(path() + ": missing dataset /probes/time");
  const auto ts = f.shape("/probes/time");
  if (ts.size() != 1) throw InputError(path() + ": /probes/time has shape " + shape_text(ts) + ", expected (T,)");
  const std::size_t T = ts[0];
  p.time = f.read_doubles("/probes/time");
  require_shape(f, "/probes/step", {T});
  require_shape(f, "/probes/kinetic_energy", {T});
  p.step = f.read_int64s("/probes/step");
  p.kinetic_energy = f.read_doubles("/probes/kinetic_energy");
  for (std::size_t i = 1; i < T; ++i)
    if (!(p.time[i] > p.time[i - 1]))
      throw InputError(path() + ": /probes/time is not strictly increasing at sample " + str(i));
  if (P > 0)
    for (auto [name, dst] : {std::pair{"/probes/sigma_xx", &p.sigma_xx}, {"/probes/sigma_yy", &p.sigma_yy},
                             {"/probes/sigma_xy", &p.sigma_xy}}) {
      require_shape(f, name, {T, P});
      *dst = f.read_doubles(name);
    }
  return p;
}

void RunFile::read_snapshot(std::size_t k, const std::string& component, std::vector<double>& out) const {
  if (k >= snapshot_times_.size())
    throw InputError(path() + ": snapshot " + str(k) + " requested but there are " + str(snapshot_times_.size()));
  file_.read_row("/snapshots/" + component, k, out);
}

std::vector<std::int64_t> RunFile::grain_snapshot_steps() const {
  if (grain_times_.empty()) return {};
  std::vector<std::int64_t> steps = file_.read_int64s("/grain_snapshots/step");
  steps.resize(grain_times_.size());
  return steps;
}

GrainState RunFile::grain_snapshot(std::size_t k) const {
  if (k >= grain_times_.size())
    throw InputError(path() + ": grain snapshot " + str(k) + " requested but there are " + str(grain_times_.size()));
  GrainState g;
  const std::string d = "/grain_snapshots/";
  file_.read_row(d + "position", k, g.position);
  file_.read_row(d + "displacement", k, g.displacement);
  file_.read_row(d + "velocity", k, g.velocity);
  file_.read_row(d + "force_change", k, g.force_change);
  return g;
}

WaveFieldSeries RunFile::read_wavefield() const {
  const h5::File& f = file_;
  const std::string d = "/wavefield", g = d + "/";
  if (!f.exists(g + "values")) throw InputError(path() + ": holds no wave field (/wavefield: run with probes.wave_every > 0)");
  WaveFieldSeries out;
  WaveFieldLayout& w = out.layout;
  w.y = f.read_doubles(g + "y");
  w.x = f.read_doubles(g + "x");
  w.ny = static_cast<int>(w.y.size());
  w.nx = static_cast<int>(w.x.size());
  const std::size_t ny = w.y.size(), nx = w.x.size();
  require_shape(f, g + "count", {ny, nx});
  w.count = f.read_ints(g + "count");
  require_shape(f, g + "component", {4});
  if (f.read_strings(g + "component") != std::vector<std::string>(wave_components, wave_components + 4))
    throw InputError(path() + ": " + g + "component must name \"ux\", \"uy\", \"vx\", \"vy\" in this order");
  for (auto [name, dst] : {std::pair{"bin_m", &w.bin}, {"band_m", &w.band}, {"lx_m", &w.lx}, {"damping", &w.damping},
                           {"bulk", &w.bulk}, {"shear", &w.shear}, {"density", &w.density}, {"c_l", &w.c_l},
                           {"c_t", &w.c_t}})
    *dst = finite_attr(f, d, name);
  if (!(w.bin > 0.0) || !(w.band > 0.0) || !(w.lx > 0.0) || nx < 1 || ny < 1)
    throw InputError(path() + ": /wavefield has an empty grid or a bin, band or period that is not positive");
  w.left_out = f.has_attr(d, "left_out") ? f.read_attr_string(d, "left_out") : "";
  out.time = series_times(f, d, {"values"}, {ny, nx, 4});
  const std::size_t T = out.time.size();
  out.step = f.read_int64s(g + "step");
  out.step.resize(T);
  out.values = f.read_doubles(g + "values");
  out.values.resize(T * w.cells() * 4);
  for (std::size_t t = 1; t < T; ++t)
    if (!(out.time[t] > out.time[t - 1]))
      throw InputError(path() + ": " + g + "time is not strictly increasing at sample " + str(t));
  return out;
}

bool RunFile::has_static() const {
  return file_.exists("/static/sigma_xx") && file_.exists("/static/sigma_yy") && file_.exists("/static/sigma_xy");
}

bool RunFile::has_force_changes() const { return file_.exists("/static/dfn") && file_.exists("/reference/contact_i"); }

std::vector<double> RunFile::static_field(const std::string& component) const {
  const std::string name = "/static/" + component;
  require_shape(file_, name, {static_cast<std::size_t>(grid_.ny), static_cast<std::size_t>(grid_.nx)});
  return file_.read_doubles(name);
}

std::vector<double> RunFile::grain_vector(const std::string& name) const {
  require_shape(file_, name, {grains_});
  return file_.read_doubles(name);
}

std::vector<double> RunFile::contact_change(const std::string& name) const {
  const std::string d = "/static/" + name;
  require_shape(file_, d, {file_.shape("/reference/contact_i").at(0)});
  return file_.read_doubles(d);
}

}  // namespace granwave::io
