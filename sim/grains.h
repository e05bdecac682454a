#pragma once
/// The single owner of grain state, as a structure of arrays (STYLE practice 1).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace granwave {

/// Grain state. Discs in the plane: spheres constrained to 2D, so mass and inertia are those of
/// the sphere (DESIGN §3). Index i is the same grain in every array.
struct Grains {
  std::vector<double> x, y;       ///< centre [m]
  std::vector<double> vx, vy;     ///< velocity [m/s]
  std::vector<double> omega;      ///< angular velocity about z [rad/s]
  std::vector<double> fx, fy;     ///< total force [N]
  std::vector<double> torque;     ///< torque about z [N·m]
  std::vector<double> radius;     ///< [m]
  std::vector<double> mass;       ///< [kg], 4/3 π R³ ρ
  std::vector<double> inertia;    ///< [kg·m²], 2/5 m R²
  std::vector<std::uint8_t> is_wall;  ///< 1: frozen wall grain (never integrated)

  std::size_t size() const { return x.size(); }

  /// Appends a grain at rest; mass and inertia from the radius and density [kg/m³].
  void add(double x0, double y0, double r, double density, bool wall = false);
  /// Resizes every array to n (new grains zeroed).
  void resize(std::size_t n);
  /// Sets forces and torques to zero.
  void clear_forces();
  /// Reorders every array: grain k becomes the old grain order[k] (order a permutation).
  void permute(const std::vector<std::size_t>& order);
};

}  // namespace granwave
