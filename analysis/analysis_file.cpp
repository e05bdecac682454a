#include "analysis/analysis_file.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "analysis/report.h"
#include "analysis/summary.h"
#include "io/analysis_file.h"
#include "io/text_file.h"
#include "io/folder_lock.h"
#include "io/result_set.h"
#include "io/xdmf.h"
#include "core/errors.h"

namespace granwave::analysis {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

std::vector<double> flatten(const std::vector<std::vector<double>>& rows) {
  std::vector<double> out;
  for (const auto& r : rows) out.insert(out.end(), r.begin(), r.end());
  return out;
}

/// /waves of a run with probes.
io::WavesContent waves_content(const WaveAnalysis& w, const AnalysisOptions& options) {
  io::WavesContent c;
  const std::size_t P = w.probes.size();
  bool all_static = true, any_static = false;
  const std::size_t D = options.dominant_count;
  std::size_t K = 0;
  for (const ProbeWaves& p : w.probes) K = std::max(K, p.spectrum.frequency.size());
  c.amplitude.assign(P * K, kNan);
  for (std::size_t i = 0; i < P; ++i) {
    const ProbeWaves& p = w.probes[i];
    c.probe_position.push_back(p.x), c.probe_position.push_back(p.y);
    c.distance.push_back(p.distance);
    c.arrival_envelope.push_back(p.arrival_envelope);
    c.arrival_correlation.push_back(p.arrival_correlation);
    c.correlation_coefficient.push_back(p.correlation_coefficient);
    c.arrival_front.push_back(p.arrival_front);
    c.final_value.push_back(p.final_value);
    all_static = all_static && p.final_from_static;
    any_static = any_static || p.final_from_static;
    for (std::size_t k = 0; k < D; ++k) {
      c.dominant_frequency.push_back(k < p.dominant.size() ? p.dominant[k].frequency : kNan);
      c.dominant_amplitude.push_back(k < p.dominant.size() ? p.dominant[k].amplitude : kNan);
    }
    if (p.spectrum.frequency.size() == K && c.frequency.empty()) c.frequency = p.spectrum.frequency;
    std::copy(p.spectrum.amplitude.begin(), p.spectrum.amplitude.end(), c.amplitude.begin() + long(i * K));
    for (const EventCheck& e : p.checks) {
      c.offline_time.push_back(e.offline_time);
      c.stored_time.push_back(e.stored_time);
      c.offline_value.push_back(e.offline_value);
      c.stored_value.push_back(e.stored_value);
      c.match.push_back(e.match ? 1 : 0);
    }
  }
  c.envelope_fraction = options.envelope_fraction;
  c.reference_probe = static_cast<long>(w.reference_probe);
  c.dominant_count = D;
  c.window = options.window == SpectralWindow::hann ? "hann" : "other";
  c.baseline = all_static ? "the run's /static field at the probe cell: the static solve's final state for hybrid "
                            "runs (their record stops at B'), the last state for dynamic ones"
               : any_static ? "per probe: the run's /static field at the probe cell where the grid has it, else "
                              "the mean of the last tenth of the series"
                            : "the mean of the last tenth of the series (the run has no /static field at the probes)";
  for (auto [sp, to] : {std::pair{&w.envelope, &c.envelope}, {&w.correlation, &c.correlation}, {&w.front, &c.front}})
    *to = {sp->speed, sp->speed_error, sp->delay};
  c.event_kinds = kEventKinds;
  c.event_tolerance = options.event_tolerance * w.dt;
  return c;
}

/// /statics (rows, map, widths, symmetry).
io::StaticsContent statics_content(const StaticAnalysis& s, const AnalysisOptions& options) {
  io::StaticsContent c;
  std::vector<std::vector<double>> xx, yy, xy, exx, eyy, exy;
  for (const RowProfile& r : s.rows) {
    c.y.push_back(r.y);
    c.fwhm.push_back(r.fwhm.width);
    c.width.push_back(r.width.width);
    c.peaks.push_back(r.peaks);
    xx.push_back(r.xx), yy.push_back(r.yy), xy.push_back(r.xy);
    if (!r.yy_error.empty()) exx.push_back(r.xx_error), eyy.push_back(r.yy_error), exy.push_back(r.xy_error);
  }
  c.x = s.x;
  c.sigma_xx = flatten(xx), c.sigma_yy = flatten(yy), c.sigma_xy = flatten(xy);
  c.sigma_xx_error = flatten(exx), c.sigma_yy_error = flatten(eyy), c.sigma_xy_error = flatten(exy);
  c.map_y = s.map_y;
  c.map_sigma_yy = s.map_yy;
  c.wall_margin = options.wall_margin;
  c.width_slope_below = s.slope_below.slope_origin;
  c.width_slope_below_error = s.slope_below.slope_origin_error;
  c.width_slope_above = s.slope_above.slope_origin;
  c.width_slope_above_error = s.slope_above.slope_origin_error;
  for (const SymmetryAt& m : s.symmetry)
    c.symmetry_distance.push_back(m.distance), c.symmetry_xx.push_back(m.xx), c.symmetry_yy.push_back(m.yy),
        c.symmetry_xy.push_back(m.xy);
  return c;
}

/// /elastic/<reference>.
io::ElasticReferenceContent elastic_content(const ReferenceComparison& r) {
  return {r.name, r.y, flatten(r.xx), flatten(r.yy), flatten(r.xy), r.fwhm, r.width, r.slope_below.slope_origin,
          r.fwhm_slope_below.slope_origin, r.rms_yy, r.problem.height, r.problem.resolved_force_height(),
          r.problem.load_width, r.problem.nu};
}

/// /fits/below or /fits/above.
io::FitsContent fits_content(const TheoryComparison& f) {
  io::FitsContent c;
  for (const auto& h : f.heights) {
    c.y.push_back(h.y);
    c.reduced_chi2_elastic.push_back(h.elastic.reduced_chi2);
    c.reduced_chi2_parabolic.push_back(h.parabolic.reduced_chi2);
    c.reduced_chi2_hyperbolic.push_back(h.hyperbolic.reduced_chi2);
    c.parabolic_D.push_back(h.parabolic.param("D"));
    c.parabolic_amplitude.push_back(h.parabolic.amplitude);
    c.hyperbolic_c.push_back(h.hyperbolic.param("c"));
    c.hyperbolic_w.push_back(h.hyperbolic.param("w"));
    c.elastic_amplitude.push_back(h.elastic.amplitude);
    c.best.push_back(to_string(h.best));
  }
  c.best_joint = to_string(f.best);
  c.joint_reduced_chi2_elastic = f.elastic.reduced_chi2;
  c.joint_reduced_chi2_parabolic = f.parabolic.reduced_chi2;
  c.joint_reduced_chi2_hyperbolic = f.hyperbolic.reduced_chi2;
  return c;
}

io::BranchContent branch_content(const Branch& b) {
  io::BranchContent c;
  c.name = b.name;
  for (const BranchPoint& p : b.points) {
    c.mode.push_back(p.mode);
    c.k.push_back(p.k);
    c.omega.push_back(p.resolved ? p.omega : kNan);
    c.omega_error.push_back(p.resolved ? p.omega_error : kNan);
    c.width.push_back(p.resolved ? p.width : kNan);
    c.width_error.push_back(p.resolved ? p.width_error : kNan);
    c.q.push_back(p.resolved ? p.q : kNan);
    c.phase_velocity.push_back(p.resolved ? p.phase_velocity : kNan);
    c.group_velocity.push_back(p.resolved ? p.group_velocity : kNan);
    c.attenuation_length.push_back(p.resolved ? p.attenuation_length : kNan);
    c.resolved.push_back(p.resolved ? 1 : 0);
  }
  c.long_wavelength_speed = b.long_wavelength.speed;
  c.long_wavelength_speed_error = b.long_wavelength.speed_error;
  c.cutoff = b.long_wavelength.cutoff;
  c.cutoff_error = b.long_wavelength.cutoff_error;
  c.ioffe_regel = b.ioffe_regel;
  c.last_resolved_mode = b.last_resolved_mode;
  return c;
}

/// /dispersion, /coherence, /depth_decay.
io::DispersionContent dispersion_content(const DispersionAnalysis& a) {
  io::DispersionContent c;
  const Dispersion& d = a.dispersion;
  c.longitudinal = branch_content(d.longitudinal);
  c.transverse = branch_content(d.transverse);
  c.k = d.power_l.k;
  c.omega = d.power_l.omega;
  c.power_l = d.power_l.power;
  c.power_t = d.power_t.power;
  c.resolution = d.resolution;
  c.record = d.record;
  c.bands = d.bands;
  c.realizations = d.realizations;
  c.moduli_c_l = a.moduli.c_l;
  c.moduli_c_t = a.moduli.c_t;
  c.source = a.source;
  c.bin = a.bin;
  c.lx = a.lx;
  c.coherence_time = a.coherence.time;
  c.coherence_y = a.coherence.y;
  c.coherence_fraction = a.coherence.fraction;
  c.coherence_error = a.coherence.error;
  c.coherence_kind = a.coherence.kind;
  c.coherence_realizations = a.coherence.realizations;
  c.decay_depth = a.decay.depth;
  c.decay_amplitude = a.decay.amplitude;
  c.decay_length = a.decay.length;
  c.decay_length_error = a.decay.length_error;
  c.decay_geometry = a.decay.geometry;
  return c;
}

/// The content of analysis.h5 (io/analysis_file.h) from the analysis.
io::AnalysisContent content(const Analysis& a) {
  io::AnalysisContent c;
  c.kind = a.kind;
  c.source = a.info.path;
  c.scene_name = a.info.scene_name;
  c.scene_text = a.info.scene_text;
  c.seed = a.info.seed;
  c.attributes = a.attributes;
  c.cell = a.info.cell;
  c.lx = a.geometry.lx;
  c.force_height = a.geometry.force_height;
  c.strip_height = a.geometry.strip_height;
  c.nu = a.geometry.nu;
  c.walls = walls_name(a.geometry.rough);
  c.force = a.info.force();
  if (a.waves && !a.waves->probes.empty()) c.waves = waves_content(*a.waves, a.options);
  if (a.dispersion) c.dispersion = dispersion_content(*a.dispersion);
  c.has_statics = a.has_statics;
  if (!a.has_statics) return c;
  c.statics = statics_content(a.statics, a.options);
  for (const ReferenceComparison& r : a.statics.references) c.elastic.push_back(elastic_content(r));
  c.estimates = a.estimates;
  if (a.statics.has_fits_below) c.fits_below = fits_content(a.statics.fits_below);
  if (a.statics.has_fits_above) c.fits_above = fits_content(a.statics.fits_above);
  return c;
}

void write_text(const std::string& path, const std::string& text) {
  io::TextFile out(path);
  out.write(text);
  out.commit();
}

}  // namespace

std::vector<std::string> write_analysis(const Analysis& a, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the folder: " + ec.message());
  const io::FolderLock lock(dir, "analyze");  // the command's own, if it took it first
  const std::string h5 = dir + "/analysis.h5", js = dir + "/summary.json", md = dir + "/report.md";
  // One result set: the four files reach their final names together or not at all.
  io::ResultSet set(dir);
  const std::string staged = set.stage(h5);
  io::write_analysis_h5(staged, content(a));
  // ParaView opens the profiles and the elastic references through analysis.xdmf (it points into analysis.h5).
  // A wave-only analysis has no profiles: an earlier analysis.xdmf would point at what is gone.
  if (a.has_statics)
    io::write_analysis_xdmf(staged, set.stage(dir + "/analysis.xdmf"), "analysis.h5");
  else
    set.supersede(dir + "/analysis.xdmf");
  write_text(set.stage(js), summary_text(a));
  write_text(set.stage(md), report_markdown(a));
  set.commit();
  return {h5, js, md};
}

}  // namespace granwave::analysis
