// Draws a fixed set of pictures into the folder given as argv[1]: a field map with every mark,
// its mask and the grains under it (supersampled), force chains and force changes with axes and
// the force arrow. Built once per GL backend (render/gl) so test_render can compare the two.
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "render/field_map.h"
#include "render/force_chains.h"
#include "render/gl/gl_context.h"
#include "render/png_io.h"

using namespace granwave::render;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const std::string out = argv[1];
  try {
    // A 12 × 8 lattice of grains of radius 0.5 mm with contacts to the right and above.
    Packing2D p;
    const int nx = 12, ny = 8;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        p.x.push_back((i + 0.5 + 0.3 * (j % 2)) * 1e-3);
        p.y.push_back((j + 0.5) * 1e-3);
        p.radius.push_back(0.5e-3 * (1.0 - 0.04 * ((i * 7 + j * 3) % 5)));
        p.is_wall.push_back(j == 0 || j == ny - 1);
      }
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t k = static_cast<std::size_t>(j * nx + i);
        if (i + 1 < nx) p.contacts.push_back({k, k + 1, 1.0 + 0.37 * ((i + 2 * j) % 7)});
        if (j + 1 < ny) p.contacts.push_back({k, k + nx, 0.5 + 0.21 * ((3 * i + j) % 5)});
      }
    const double fx = 6.5e-3, fy = 4.5e-3;
    Marks marks;
    marks.axes = AxisScale{fx, fy, 1e-3, "mm"};
    marks.scale_bar = true;
    marks.force = ForceArrow{fx, fy, 0.0, -1e-7, "f = 1e-7 N"};

    CellField f;
    f.nx = 12;
    f.ny = 8;
    f.dx = f.dy = 1e-3;
    for (int j = 0; j < f.ny; ++j)
      for (int i = 0; i < f.nx; ++i) {
        f.values.push_back(std::sin(0.7 * i) * std::cos(0.9 * j) * (j < 4 ? 1.0 : -1.0));
        f.masked.push_back(j == 0 || j == f.ny - 1);
      }
    FieldStyle field;
    field.marks = marks;
    field.marks.cells = {WorldRect{7e-3, 2e-3, 8e-3, 3e-3}};
    field.marks.front_radius = 2.7e-3;
    field.time = 3.25e-6;
    field.header = "front 2.7 mm from the force";
    field.supersample = 2;
    field.underlay = &p;
    write_png(out + "/field.png", draw_field(f, field, 480, 360));
    field.underlay = nullptr;
    field.supersample = 1;
    write_png(out + "/field_plain.png", draw_field(f, field, 333, 250));

    ChainStyle chains;
    chains.marks = marks;
    chains.header = "reference force chains";
    write_png(out + "/chains.png", draw_force_chains(p, chains, 480, 360));

    std::vector<ContactChange> changes;
    for (std::size_t k = 0; k < p.contacts.size(); ++k)
      changes.push_back({p.contacts[k].i, p.contacts[k].j, (k % 3 == 0 ? -1.0 : 1.0) * 1e-9 * (1 + k % 4)});
    ChangeStyle change;
    change.marks = marks;
    change.forced_grain = 4 * nx + 6;
    change.supersample = 3;
    write_png(out + "/changes.png", draw_force_changes(p, changes, change, 400, 300));
    std::printf("%s\n", GlContext::backend());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 1;
  }
  return 0;
}
