#include "io/grain_tables.h"

#include <algorithm>
#include <cstdio>

#include "granwave_version.h"
#include "io/lammps.h"
#include "io/packing_io.h"
#include "io/text_file.h"

namespace granwave::io {

void write_xyz(const std::string& path, const ExportSource& s, const FrameProgress& progress) {
  const Grains& g = s.grains;
  const double split = lammps_radius_split(g);
  const double lz = std::max(s.box.lx, s.box.ly);  // a slab: OVITO wants a 3D cell
  const GrainFrames* fr = grain_frames(s);
  TextFile f(path);
  // The count and the comment line of a frame: the cell, the columns, and for a frame its time.
  auto head = [&](const char* columns, const std::string& time, const char* units) {
    f.printf("%zu\n", g.size());
    f.printf("Lattice=\"%.17g 0 0 0 %.17g 0 0 0 %.17g\" Origin=\"0 0 %.17g\" pbc=\"T %s F\" "
             "Properties=id:I:1:type:I:1:pos:R:3:radius:R:1:mass:R:1%s%s source=\"%s\" units=\"SI: %s\" "
             "granwave_version=\"%s\"\n",
             s.box.lx, s.box.ly, lz, -0.5 * lz, s.box.periodic_y ? "T" : "F", columns, time.c_str(), s.path.c_str(),
             units, GRANWAVE_VERSION);
  };
  if (!fr) {
    head(s.run ? ":disp:R:3" : "", "", "m, kg");
    for (std::size_t a = 0; a < g.size(); ++a) {
      f.printf("%zu %d %.17g %.17g 0 %.17g %.17g", a + 1, lammps_type(g, a, split), g.x[a], g.y[a], g.radius[a], g.mass[a]);
      if (s.run) f.printf(" %.17g %.17g 0", s.run->ux[a], s.run->uy[a]);
      f.printf("\n");
    }
    f.commit();
    return;
  }
  for (std::size_t k = 0; k < fr->size(); ++k) {
    const GrainState st = fr->read(k);
    char time[96];
    std::snprintf(time, sizeof time, " Time=%.17g step=%lld", fr->time[k], static_cast<long long>(fr->step[k]));
    head(":disp:R:3:velo:R:3:force_change:R:3", time, "m, kg, s, N");
    for (std::size_t a = 0; a < g.size(); ++a)
      f.printf("%zu %d %.17g %.17g 0 %.17g %.17g %.17g %.17g 0 %.17g %.17g 0 %.17g %.17g 0\n", a + 1,
               lammps_type(g, a, split), st.position[2 * a], st.position[2 * a + 1], g.radius[a], g.mass[a],
               st.displacement[2 * a], st.displacement[2 * a + 1], st.velocity[2 * a], st.velocity[2 * a + 1],
               st.force_change[2 * a], st.force_change[2 * a + 1]);
    if (progress) progress(k + 1, fr->size());
  }
  f.commit();
}

void write_csv(const std::string& path, const ExportSource& s) {
  if (!s.run) {
    Packing pk;
    pk.grains = s.grains;
    pk.box = s.box;
    write_packing_csv(path, pk);
    return;
  }
  const Grains& g = s.grains;
  TextFile f(path);
  f.printf("# box Lx=%.17g Ly=%.17g (granwave %s; metres; final displacement of %s)\n", s.box.lx, s.box.ly,
           GRANWAVE_VERSION, s.path.c_str());
  f.printf("x,y,radius,is_wall,ux,uy\n");
  for (std::size_t a = 0; a < g.size(); ++a)
    f.printf("%.17g,%.17g,%.17g,%d,%.17g,%.17g\n", g.x[a], g.y[a], g.radius[a], g.is_wall[a] ? 1 : 0, s.run->ux[a],
             s.run->uy[a]);
  f.commit();
}

}  // namespace granwave::io
