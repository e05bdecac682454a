#pragma once
/// `granwave paper`'s numbers gathered from the files the cells and ensembles wrote: the cells'
/// statistics (packing.h5), each case's summary.json and analysis.h5, its realisations' events.
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/paper_report.h"
#include "studies/paper_plan.h"

namespace granwave::studies::paper {

using analysis::Measured;
using Json = nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A JSON number, NaN if it is not one (null, missing).
double number(const Json& j);
/// j[path[0]][path[1]]..., null if any key is missing.
const Json& at(const Json& j, const std::vector<std::string>& path);
/// The JSON file at `path`; InputError if unreadable or not JSON.
Json read_json(const std::string& path);

/// The rattler rule of the report's backbone Z: a frictionless disc is held in stable balance by
/// no fewer than d + 1 = 3 contacts (two can only be collinear and opposite), so grains with fewer
/// are removed, repeatedly. The cells' own /stats/z uses the scene's packing.rattler_min_contacts
/// (2 by default, the static solve's rule: a grain with two contacts still passes force on).
/// The paper's Z counts its floaters, so it is compared with Z over all mobile grains (/stats/z_all).
constexpr int kBackboneMinContacts = 3;

/// Statistics of the cells of one pressure (Fig. 2).
struct CellStats {
  Measured phi, z, z_all, rattler_fraction, pressure;
  Measured z_backbone, backbone_rattlers;  // rattlers: fewer than kBackboneMinContacts contacts
  int rattler_min_contacts = 0;            // the cells' own rule (their /stats/z)
  double overlap = kNaN;                   // largest w/R of ⟨f⟩ over the seeds (sim/prepare.h overlap_ratio)
  bool hertz = false;                      // every seed's w/R ≤ hertz_warn_overlap (prepare does not warn)
  int n = 0;
};
CellStats cell_stats(const Plan& plan, int p);

/// The numbers of one finished case.
struct CaseResult {
  Json summary;                  // the ensemble's summary.json
  Measured width;                // W/|y| below the force: summary.json estimates.width_slope_below where the
                                 // ensemble wrote it, else the mean field's slope with the larger of its fit
                                 // error and the realisations' standard error
  std::vector<Measured> width_convergence;  // estimates.width_slope_below_convergence: at k/4, k/2, k
  std::vector<int> width_convergence_k;     // their realisations
  Measured speed;                // front speed over realisations [m/s]
  std::map<std::string, double> elastic_width;  // W/|y| of each elastic reference
  std::map<std::string, double> elastic_rms;    // misfit of sigma_yy against each, noise removed (estimates.misfit)
  bool single_peak = false;
  Measured wall_shear;           // estimates.wall_shear: fitted peak |sigma_xy|·l/f [1] on the row nearest the bottom wall
  std::vector<std::vector<Measured>> events;  // [probe][A, B, A', B'] time [s]
  std::vector<std::vector<Measured>> event_values;  // the same, value per unit force [1]
  std::vector<double> probe_depth;               // [l]
};
CaseResult case_result(const Plan& plan, const Case& c);

/// ‖a − b‖/‖b‖ of one component over rows at the same depths and |x| ≤ `half` l, b interpolated
/// linearly onto a's columns (the boxes differ, so do the column centroids).
double profile_difference(const std::string& a_h5, const std::string& b_h5, const std::string& component, double half);

}  // namespace granwave::studies::paper
