// granwave_lammps_crosscheck compare: our forces on each case against the dumps LAMMPS wrote.
#include "bench/lammps_crosscheck.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "io/lammps.h"

namespace granwave::crosscheck {

namespace {

using PairKey = std::pair<int, int>;  // zero-based grain indices, first < second

struct PairRow {
  double fn = 0.0;        // normal force magnitude [N]
  double tx = 0.0, ty = 0.0;  // tangential force on the lower-index grain [N]
};

void compare_case(const std::string& dir, const std::string& name, bool tangential) {
  CaseState s = read_data(dir + "/" + name + ".data");
  const std::size_t n = s.grains.size();
  RunEngine re(s);
  Engine& e = *re.engine;
  if (tangential) e.step();
  const Grains& g = e.grains();
  const ContactTotals ct = contact_totals(e);

  const io::LammpsDump ta = io::read_lammps_dump(dir + "/" + name + ".forces.dump");
  const io::LammpsDump tl = io::read_lammps_dump(dir + "/" + name + ".pairs.dump");
  if (ta.rows.size() != n) throw std::runtime_error(name + ": LAMMPS dumped " + std::to_string(ta.rows.size()) + " atoms");
  const int cid = ta.column("id"), cm = ta.column("mass"), cx = ta.column("x"), cy = ta.column("y"),
            cfx = ta.column("fx"), cfy = ta.column("fy"), ctq = ta.column("tqz");

  // Our per-pair forces, keyed by grain pair, and the per-grain sum of contact force magnitudes.
  std::map<PairKey, PairRow> ours, theirs;
  std::vector<double> scale(n, 0.0);  // Σ |f_c| over the grain's contacts [N]
  const auto& nl = e.neighbors();
  const auto& pf = e.network();
  long at_cap_ours = 0;
  for (std::size_t p = 0; p < nl.size(); ++p) {
    if (pf.fn[p] <= 0.0) continue;
    const int a = nl.i[p], b = nl.j[p];
    PairRow r;
    r.fn = pf.fn[p];
    // Force on b along t = ẑ × n is ft; on a it is −ft t.
    r.tx = -pf.ft[p] * (-pf.ny[p]);
    r.ty = -pf.ft[p] * pf.nx[p];
    ours[{a, b}] = r;
    const double mag = std::hypot(pf.fn[p], pf.ft[p]);
    scale[a] += mag;
    scale[b] += mag;
    if (tangential && std::fabs(pf.ft[p]) >= s.material.friction * pf.fn[p] * (1 - 1e-12)) ++at_cap_ours;
  }
  const int l1 = tl.column("c_pi[1]"), l2 = tl.column("c_pi[2]"), lf = tl.column("c_pl[2]"),
            lp1 = tl.column("c_pl[3]"), lp2 = tl.column("c_pl[4]");
  long duplicates = 0, at_cap_lmp = 0;
  for (const auto& row : tl.rows) {
    const double fn = row[lf];
    if (fn <= 0.0) continue;
    int a = static_cast<int>(row[l1]) - 1, b = static_cast<int>(row[l2]) - 1;
    double tx = row[lp1], ty = row[lp2];  // force on LAMMPS's atom i = patom1
    if (a > b) {
      std::swap(a, b);
      tx = -tx;
      ty = -ty;
    }
    if (theirs.count({a, b})) ++duplicates;
    theirs[{a, b}] = PairRow{fn, tx, ty};
    if (tangential && std::hypot(tx, ty) >= s.material.friction * fn * (1 - 1e-12)) ++at_cap_lmp;
  }
  long both = 0, only_ours = 0;
  std::vector<double> dfn, dft, dft_mu, dfn_inner, dfn_cross;
  double dfn_abs = 0.0;
  for (const auto& [k, r] : ours) {
    auto it = theirs.find(k);
    if (it == theirs.end()) {
      ++only_ours;
      continue;
    }
    ++both;
    dfn.push_back(std::fabs(r.fn - it->second.fn) / it->second.fn);
    dfn_abs = std::max(dfn_abs, std::fabs(r.fn - it->second.fn));
    // LAMMPS builds a periodic image as x + L (one rounding at the scale of L); granwave's
    // minimum image of x_b − x_a is exact for such pairs. Their overlaps differ by ~ulp(L).
    const bool crossing = std::fabs(g.x[k.second] - g.x[k.first]) > 0.5 * s.box.lx ||
                          (s.box.periodic_y && std::fabs(g.y[k.second] - g.y[k.first]) > 0.5 * s.box.ly);
    (crossing ? dfn_cross : dfn_inner).push_back(dfn.back());
    if (tangential) {
      const double d = std::hypot(r.tx - it->second.tx, r.ty - it->second.ty);
      const double m = std::hypot(it->second.tx, it->second.ty);
      if (m > 0) dft.push_back(d / m);
      dft_mu.push_back(d / (s.material.friction * it->second.fn));
    }
  }
  const long only_lmp = static_cast<long>(theirs.size()) - both;

  // Per grain.
  std::vector<double> dF_all, F_all, rel_all, rel_scale, dF_mob, F_mob, rel_mob, dm, dx, dtq, tq, rel_tq;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& row = ta.rows[k];
    const std::size_t a = static_cast<std::size_t>(row[cid]) - 1;
    dm.push_back(std::fabs(row[cm] - g.mass[a]) / g.mass[a]);
    dx.push_back(std::hypot(s.box.dx(g.x[a], row[cx]), s.box.dy(g.y[a], row[cy])));
    const double d = std::hypot(g.fx[a] - row[cfx], g.fy[a] - row[cfy]);
    const double F = std::hypot(row[cfx], row[cfy]);
    dF_all.push_back(d);
    F_all.push_back(F);
    if (F > 0) rel_all.push_back(d / F);
    if (scale[a] > 0) rel_scale.push_back(d / scale[a]);
    if (!g.is_wall[a]) {
      dF_mob.push_back(d);
      F_mob.push_back(F);
      if (F > 0) rel_mob.push_back(d / F);
    }
    if (tangential) {
      const double dt_ = std::fabs(g.torque[a] - row[ctq]);
      dtq.push_back(dt_);
      tq.push_back(std::fabs(row[ctq]));
      if (row[ctq] != 0) rel_tq.push_back(dt_ / std::fabs(row[ctq]));
    }
  }

  std::printf("\n== case %s (LAMMPS step %ld) ==\n", name.c_str(), ta.timestep);
  std::printf("  grains %zu, contacts: ours %zu, LAMMPS %zu, in both %ld, only ours %ld, only LAMMPS %ld, "
              "duplicates in LAMMPS %ld\n",
              n, ours.size(), theirs.size(), both, only_ours, only_lmp, duplicates);
  std::printf("  masses: max |m_ours - m_lmp|/m = %.3g; positions: max |x_ours - x_lmp| = %.3g m (<w> = %.3g m)\n",
              vmax(dm), vmax(dx), ct.mean_w);
  std::printf("  per-contact normal force  |dfn|/fn:         max %.3g   median %.3g   (max |dfn|/<f> = %.3g)\n",
              vmax(dfn), median(dfn), dfn_abs / ct.mean_fn);
  std::printf("      inside the cell %zu contacts: max %.3g   median %.3g; across the periodic boundary %zu: "
              "max %.3g   median %.3g\n",
              dfn_inner.size(), vmax(dfn_inner), median(dfn_inner), dfn_cross.size(), vmax(dfn_cross),
              median(dfn_cross));
  if (tangential) {
    std::printf("  per-contact tangential    |dft|/|ft|:       max %.3g   median %.3g   (%zu contacts, ft != 0)\n",
                vmax(dft), median(dft), dft.size());
    std::printf("                            |dft|/(mu fn):    max %.3g   median %.3g\n", vmax(dft_mu), median(dft_mu));
    std::printf("  contacts at the Coulomb limit: ours %ld, LAMMPS %ld\n", at_cap_ours, at_cap_lmp);
  }
  const double Fmax = vmax(F_all), Fmob = vmax(F_mob);
  std::printf("  per-grain net force, all grains:  max_i|dF|/max_i|F| = %.3g   median_i |dF_i|/|F_i| = %.3g   "
              "(max|F| = %.3g <f>)\n",
              vmax(dF_all) / Fmax, median(rel_all), Fmax / ct.mean_fn);
  std::printf("  per-grain net force, mobile only: max_i|dF|/max_i|F| = %.3g   median_i |dF_i|/|F_i| = %.3g   "
              "(max|F| = %.3g <f>)\n",
              vmax(dF_mob) / Fmob, median(rel_mob), Fmob / ct.mean_fn);
  std::printf("  per-grain |dF_i| / sum_c |f_c| on i:                  max %.3g   median %.3g\n", vmax(rel_scale),
              median(rel_scale));
  if (tangential)
    std::printf("  per-grain torque: max_i|dtau|/max_i|tau| = %.3g   median_i |dtau_i|/|tau_i| = %.3g\n",
                vmax(dtq) / vmax(tq), median(rel_tq));
}

/// Two steps from step1's state. At the second step LAMMPS's force is k_t(δ₂)·(s₁ projected on
/// the new tangent + Δs₂), i.e. (k₂/k₁)(n₁·n₂) F₁ + k₂Δs₂, where ours is F₁ + k₂Δs₂ (the scalar
/// along t turns with the normal exactly). For contacts that do not slide at step 2 in our run,
/// ft₂ − ft₁ is our increment k₂Δs₂, so LAMMPS's value can be predicted from our own numbers:
/// agreement of that prediction shows the convention is the whole difference.
void compare_step2(const std::string& dir) {
  CaseState s = read_data(dir + "/step2.data");
  RunEngine re(s);
  Engine& e = *re.engine;
  const double mu = s.material.friction;
  struct Hist {
    double ft, w, nx, ny, fn;
  };
  auto snapshot = [&](std::map<PairKey, Hist>& out) {
    const auto& nl = e.neighbors();
    const auto& pf = e.network();
    out.clear();
    for (std::size_t p = 0; p < nl.size(); ++p) {
      if (pf.fn[p] <= 0.0) continue;
      const int a = nl.i[p], b = nl.j[p];
      out[{a, b}] = Hist{pf.ft[p], pf.w[p], pf.nx[p], pf.ny[p], pf.fn[p]};
    }
  };
  std::map<PairKey, Hist> h1, h2;
  e.step();
  snapshot(h1);
  e.step();
  snapshot(h2);

  const io::LammpsDump tl = io::read_lammps_dump(dir + "/step2.pairs.dump");
  const int l1 = tl.column("c_pi[1]"), l2 = tl.column("c_pi[2]"), lf = tl.column("c_pl[2]"),
            lp1 = tl.column("c_pl[3]"), lp2 = tl.column("c_pl[4]");
  std::map<PairKey, std::pair<double, double>> theirs;  // tangential force on the lower index
  for (const auto& row : tl.rows) {
    if (row[lf] <= 0.0) continue;
    int a = static_cast<int>(row[l1]) - 1, b = static_cast<int>(row[l2]) - 1;
    double tx = row[lp1], ty = row[lp2];
    if (a > b) {
      std::swap(a, b);
      tx = -tx;
      ty = -ty;
    }
    theirs[{a, b}] = {tx, ty};
  }
  std::vector<double> ours_held, pred_held, ours_slide, ours_new;
  long missing = 0;
  for (const auto& [k, c2] : h2) {
    auto it = theirs.find(k);
    if (it == theirs.end()) {
      ++missing;
      continue;
    }
    const double tx2 = -c2.ny, ty2 = c2.nx;  // t = ẑ × n
    const double lx = it->second.first, ly = it->second.second, lm = std::hypot(lx, ly);
    if (lm == 0.0) continue;
    // Force on a is −ft t.
    const double d_ours = std::hypot(-c2.ft * tx2 - lx, -c2.ft * ty2 - ly) / lm;
    auto h = h1.find(k);
    if (h == h1.end()) {
      ours_new.push_back(d_ours);
      continue;
    }
    const Hist& c1 = h->second;
    if (std::fabs(c2.ft) >= mu * c2.fn * (1 - 1e-12)) {
      ours_slide.push_back(d_ours);
      continue;
    }
    const double turn = c1.nx * c2.nx + c1.ny * c2.ny;
    double f = std::sqrt(c2.w / c1.w) * turn * c1.ft + (c2.ft - c1.ft);
    f = std::clamp(f, -mu * c2.fn, mu * c2.fn);
    ours_held.push_back(d_ours);
    pred_held.push_back(std::hypot(-f * tx2 - lx, -f * ty2 - ly) / lm);
  }
  std::printf("\n== case step2 (two steps; LAMMPS total-slip history vs granwave incremental) ==\n");
  std::printf("  contacts at step 2: %zu (%ld not in LAMMPS's list)\n", h2.size(), missing);
  std::printf("  with history, not sliding (%zu): |dft|/|ft| granwave vs LAMMPS: max %.3g median %.3g\n",
              ours_held.size(), vmax(ours_held), median(ours_held));
  std::printf("      LAMMPS's convention applied to granwave's numbers vs LAMMPS:   max %.3g median %.3g\n",
              vmax(pred_held), median(pred_held));
  std::printf("  sliding at step 2 (%zu): granwave vs LAMMPS max %.3g median %.3g; new at step 2 (%zu): max %.3g\n",
              ours_slide.size(), vmax(ours_slide), median(ours_slide), ours_new.size(), vmax(ours_new));
}

}  // namespace

int run_compare(const std::string& dir) {
  std::printf("granwave vs LAMMPS gran/hertz/history forces, %s (threads %d)\n", dir.c_str(), omp_get_max_threads());
  compare_case(dir, "static", false);
  compare_case(dir, "jitter", false);
  compare_case(dir, "step1", true);
  compare_step2(dir);
  return 0;
}

}  // namespace granwave::crosscheck
