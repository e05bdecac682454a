#pragma once
/// Compression with shaking (packing.protocol = "shake"), granwave's own design, not the paper's.
/// The paper's preparation "sets the friction between particles to zero" and so "tries to mimic
/// the shaking that is usually applied to the packings in experiments to remove unstable voids"
/// (Gland, Wang, Makse; after Makse, Gland, Johnson, Schwartz, PRE 70, 061302, 2004): its shaking
/// is the frictionless compression, which the quench is. What a shake is here (random kicks) is
/// granwave's choice, a further protocol to measure how much the preparation moves φ. The quench compresses the gas at
/// once to packing.start_fraction, above jamming, and relaxes it: the packing stops in the
/// nearest minimum. Shaking then kicks every grain by a random displacement and relaxes again,
/// packing.shake_cycles times, keeping a kick only when the relaxed packing presses less at the
/// same φ (a looser arrangement, undone, is not one that shaking under confinement leaves): at the
/// same φ a lower pressure is a higher jamming point, so the servo then finds the target pressure
/// at a higher φ. The pressure servo and the enthalpy Newton of prepare_packing follow, so the end
/// state is the same quality (packing.pressure, packing.force_tolerance).
#include "sim/engine.h"
#include "sim/prepare.h"

namespace granwave {

/// Compresses the engine's grains affinely to spec.start_fraction and relaxes them with FIRE to
/// 1e-3 force_scale (force_scale [N]: ⟨f⟩ at the target pressure, roughly), then spec.shake_cycles
/// times moves every mobile grain by a vector drawn uniformly in the disc of radius
/// spec.shake_amplitude · spec.radius_small, relaxes again and keeps the result if its pressure is
/// lower, else restores the state before the kick. The random stream is seeded from spec.seed
/// apart from the gas's. Adds its FIRE steps to stats.compress_fire_steps; returns the φ of the
/// relaxed, shaken packing it leaves in the engine (spec.start_fraction).
double shake_compress(Engine& e, const PackingSpec& spec, double force_scale, PackingStats& stats,
                      const ProgressFn& progress = {});

}  // namespace granwave
