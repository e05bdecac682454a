#include "io/modes_file.h"

#include <cmath>

#include "core/errors.h"
#include "io/h5.h"

namespace granwave::io {

namespace {

/// The moduli as (name, member, unit, description), the one list the writer and reader share.
struct ModulusField {
  const char* name;
  double StiffnessModuli::*value;
  const char* unit;
  const char* description;
};
constexpr ModulusField modulus_fields[] = {
    {"c11", &StiffnessModuli::c11, "N/m", "Voigt C_xxxx, relaxed (affine strain, mobile grains at equilibrium)"},
    {"c22", &StiffnessModuli::c22, "N/m", "Voigt C_yyyy, relaxed"},
    {"c12", &StiffnessModuli::c12, "N/m", "Voigt C_xxyy, relaxed"},
    {"c66", &StiffnessModuli::c66, "N/m", "Voigt C_xyxy (gamma_xy = 2 eps_xy), relaxed"},
    {"c16", &StiffnessModuli::c16, "N/m", "Voigt C_xxxy, relaxed"},
    {"c26", &StiffnessModuli::c26, "N/m", "Voigt C_yyxy, relaxed"},
    {"affine_c11", &StiffnessModuli::affine_c11, "N/m", "C_xxxx of the affine strain alone (no relaxation)"},
    {"affine_c22", &StiffnessModuli::affine_c22, "N/m", "C_yyyy of the affine strain alone"},
    {"affine_c12", &StiffnessModuli::affine_c12, "N/m", "C_xxyy of the affine strain alone"},
    {"affine_c66", &StiffnessModuli::affine_c66, "N/m", "C_xyxy of the affine strain alone"},
    {"bulk", &StiffnessModuli::bulk, "N/m", "B = (c11 + c22 + 2 c12) / 4"},
    {"shear", &StiffnessModuli::shear, "N/m", "G = (c11 + c22 - 2 c12) / 8 + c66 / 2, the orientation average"},
    {"area", &StiffnessModuli::area, "m^2", "L_x times the distance between the mean heights of the two walls"},
    {"density", &StiffnessModuli::density, "kg/m^2", "mass of the grains in the network per area"},
    {"c_l", &StiffnessModuli::c_l, "m/s", "sqrt((B + G) / density), longitudinal speed of the isotropic average"},
    {"c_t", &StiffnessModuli::c_t, "m/s", "sqrt(G / density), transverse speed"},
};

}  // namespace

void write_modes(const std::string& path, const ModesContent& m, const Provenance& provenance) {
  h5::File f = h5::File::create(path);
  write_provenance(f, provenance);
  f.attr("/", "description",
         std::string("granwave modes: elastic moduli, lowest eigenmodes and density of states of the packing's "
                     "stiffness K about its reference state (walls fixed, rattlers out), D = M^-1/2 K M^-1/2"));
  f.attr("/", "friction", static_cast<long>(m.friction));
  f.attr("/", "packing", m.packing);
  for (const ModulusField& q : modulus_fields) f.write_scalar(std::string("/moduli/") + q.name, m.moduli.*q.value, q.unit, q.description);
  std::vector<double> omega;
  for (double w2 : m.modes.omega2) omega.push_back(w2 >= 0.0 ? std::sqrt(w2) : -std::sqrt(-w2));
  f.write("/modes/omega2", m.modes.omega2, "rad^2/s^2", "eigenvalues of D, ascending");
  f.write("/modes/omega", omega, "rad/s", "angular frequencies sqrt(omega2) (negative: -sqrt(-omega2))");
  f.write("/modes/participation", m.modes.participation, "1",
          "participation ratio (sum |psi_g|^2)^2 / (N sum |psi_g|^4) over the N grains: 1 extended, 1/N one grain");
  const std::size_t count = m.modes.omega2.size(), unknowns = m.grain.size();
  std::vector<double> psi(count * unknowns);
  for (std::size_t c = 0; c < count; ++c)
    for (std::size_t u = 0; u < unknowns; ++u) psi[c * unknowns + u] = m.modes.psi(u, c);
  f.write_matrix("/modes/psi", psi, count, unknowns, "1",
                 "mass-weighted eigenvectors, one per row, unit norm; the displacement is M^-1/2 psi");
  f.write("/modes/grain", m.grain, "1", "the grain (index in packing.h5) of each unknown");
  f.write("/modes/component", m.component, "1", "the component of each unknown: 0 x, 1 y, 2 rotation");
  f.write("/dos/omega", m.dos.omega, "rad/s", "angular frequency");
  f.write("/dos/density", m.dos.dos, "s/rad", "vibrational density of states per unknown, integral 1 (kernel polynomial method)");
  f.write("/dos/error", m.dos.error, "s/rad", "its standard error over the random vectors");
  f.attach_scale("/dos/omega", {"/dos/density", "/dos/error"});
  f.attach_scale("/modes/omega", {"/modes/omega2", "/modes/participation"});
  f.attr("/dos", "moments", static_cast<long>(m.dos.moments));
  f.attr("/dos", "vectors", static_cast<long>(m.dos.vectors));
  f.attr("/dos", "seed", static_cast<long>(m.dos_seed));
  f.attr("/dos", "omega_max", m.dos.omega_max);
  if (m.with_stiffness) {
    Eigen::SparseMatrix<double> K = m.stiffness;
    K.makeCompressed();
    const auto nnz = static_cast<std::size_t>(K.nonZeros());
    f.write("/stiffness/data", std::vector<double>(K.valuePtr(), K.valuePtr() + nnz), "N/m",
            "K in compressed sparse columns, both triangles (N/m in translation rows and columns; N and N m where "
            "rotations enter)");
    f.write("/stiffness/indices", std::vector<int>(K.innerIndexPtr(), K.innerIndexPtr() + nnz), "1", "row of each entry");
    f.write("/stiffness/indptr", std::vector<int>(K.outerIndexPtr(), K.outerIndexPtr() + K.outerSize() + 1), "1",
            "first entry of each column");
    f.write("/stiffness/mass", std::vector<double>(m.mass.data(), m.mass.data() + m.mass.size()), "kg",
            "mass of each unknown (kg m^2 for rotations)");
  }
  f.commit();
}

ModesContent read_modes(const std::string& path) {
  const h5::File f = h5::File::open(path);
  ModesContent m;
  for (const ModulusField& q : modulus_fields) m.moduli.*q.value = f.read_scalar(std::string("/moduli/") + q.name);
  m.modes.omega2 = f.read_doubles("/modes/omega2");
  m.modes.participation = f.read_doubles("/modes/participation");
  m.grain = f.read_ints("/modes/grain");
  m.component = f.read_ints("/modes/component");
  const std::vector<double> psi = f.read_doubles("/modes/psi");
  const std::size_t count = m.modes.omega2.size(), unknowns = m.grain.size();
  if (psi.size() != count * unknowns || m.modes.participation.size() != count || m.component.size() != unknowns)
    throw InputError(path + ": /modes/psi must hold " + std::to_string(count) + " modes x " +
                     std::to_string(unknowns) + " unknowns, beside as many participations and components");
  m.modes.psi.resize(static_cast<Eigen::Index>(unknowns), static_cast<Eigen::Index>(count));
  for (std::size_t c = 0; c < count; ++c)
    for (std::size_t u = 0; u < unknowns; ++u) m.modes.psi(u, c) = psi[c * unknowns + u];
  m.dos.omega = f.read_doubles("/dos/omega");
  m.dos.dos = f.read_doubles("/dos/density");
  m.dos.error = f.read_doubles("/dos/error");
  if (m.dos.dos.size() != m.dos.omega.size() || m.dos.error.size() != m.dos.omega.size())
    throw InputError(path + ": /dos/density and /dos/error must hold one value per /dos/omega");
  m.dos.moments = static_cast<int>(f.read_attr_integer("/dos", "moments", 2, 1L << 30));
  m.dos.vectors = static_cast<int>(f.read_attr_integer("/dos", "vectors", 1, 1L << 30));
  m.dos_seed = static_cast<std::uint64_t>(f.read_attr_integer("/dos", "seed", 0, 1L << 62));
  m.dos.omega_max = f.read_attr_double("/dos", "omega_max");
  m.friction = f.read_attr_integer("/", "friction", 0, 1) != 0;
  m.packing = f.read_attr_string("/", "packing");
  return m;
}

}  // namespace granwave::io
