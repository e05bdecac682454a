#pragma once
/// The kernel table of the integrators (Engine, ResponseEngine): each physics (friction, dashpot,
/// ...) is a template parameter of a kernel, instantiated once per combination, and the scene's
/// flags pick one instantiation once, outside the hot loop (STYLE practice 4).
#include <type_traits>

namespace granwave {

/// `pick(std::bool_constant<f>...)` for the run-time flags f: `pick` returns the kernel (a member
/// function pointer) of those compile-time flags, e.g.
///   [](auto friction, auto dashpot) { return &Engine::step_kernel<friction(), dashpot()>; }
template <class Pick, bool... Fixed>
auto pick_kernel(const Pick& pick) {
  return pick(std::bool_constant<Fixed>{}...);
}
template <class Pick, bool... Fixed, class... Rest>
auto pick_kernel(const Pick& pick, bool flag, Rest... rest) {
  return flag ? pick_kernel<Pick, Fixed..., true>(pick, rest...) : pick_kernel<Pick, Fixed..., false>(pick, rest...);
}

}  // namespace granwave
