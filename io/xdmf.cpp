#include "io/xdmf.h"

#include <algorithm>
#include <filesystem>
#include <vector>

#include "io/h5.h"
#include "io/run_file.h"
#include "io/text_file.h"
#include "core/errors.h"

namespace granwave::io {

namespace {

// ParaView offers two XDMF readers, and every element written here is one both read alike: the
// legacy reader (vtkxdmf2, "XDMF Reader") and Xdmf3 (Xdmf3ReaderS, Xdmf3ReaderT). ParaView 5.11's
// Xdmf3 asks an array for its type before reading it, so it skips every Function or HyperSlab
// attribute and crashes on such a geometry (X_Y included, which it builds as a Function); it makes
// no cells of a Polyvertex without connectivity. Hence: arrays straight from HDF5 or inline,
// rows of a time series in the form below, the grain indices listed once and included.

struct Writer {
  TextFile& f;
  std::string h5;  // the HDF5 file as the XDMF refers to it

  void hdf(const std::string& dims, const std::string& dataset, const char* type = "Float", int precision = 8,
           const char* indent = "        ") {
    f.printf("%s<DataItem Dimensions=\"%s\" NumberType=\"%s\" Precision=\"%d\" Format=\"HDF\">%s:%s</DataItem>\n", indent,
             dims.c_str(), type, precision, h5.c_str(), dataset.c_str());
  }
  // Row k of the (count, row...) dataset, as an array of dimensions `shape` (a field "1 ny nx",
  // else the legacy reader takes its rows for components and makes no cell data). The legacy
  // reader reads `Type="HyperSlab"` (Xdmf 1's name of ItemType, which Xdmf3 does not look at)
  // from the two inner items: start, stride and count, then the whole dataset. Xdmf3 reads the
  // item as a plain HDF array from its own text, "file:dataset|start:stride:count:dimensions"
  // (its hyperslab syntax), and ignores the inner items, as the legacy reader ignores the text.
  void slab(std::size_t k, std::size_t count, const std::string& row, const std::string& shape, const std::string& dataset) {
    const std::string full = std::to_string(count) + " " + row, one = "1 " + row;
    const int rank = 2 + static_cast<int>(std::count(row.begin(), row.end(), ' '));  // (count, row...)
    std::string start = std::to_string(k), stride = "1";
    for (int r = 1; r < rank; ++r) start += " 0", stride += " 1";
    f.printf("        <DataItem Type=\"HyperSlab\" Dimensions=\"%s\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
             "%s:%s|%s:%s:%s:%s\n",
             shape.c_str(), h5.c_str(), dataset.c_str(), start.c_str(), stride.c_str(), one.c_str(), full.c_str());
    f.printf("          <DataItem Dimensions=\"3 %d\" NumberType=\"Int\" Format=\"XML\">%s %s %s</DataItem>\n", rank,
             start.c_str(), stride.c_str(), one.c_str());
    hdf(full, dataset, "Float", 8, "          ");
    f.printf("        </DataItem>\n");
  }
  // The coarse-graining cells as one layer of cells of a 3D mesh, nodes at the cell edges: from the
  // first centre − l/2 [m] in x and y, from z = −l to 0 below the grains (a 2DCoRectMesh would
  // land in VTK's y-z plane, and the legacy reader makes no cells of a mesh one node thick).
  // XDMF lists dimensions, origin and spacing slowest first: z, y, x.
  void cell_mesh(const RunGrid& g) {
    const double x_edge = g.origin_x + g.ix_min * g.cell - 0.5 * g.cell;
    const double y_edge = g.origin_y + g.iy_min * g.cell - 0.5 * g.cell;
    f.printf("      <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"2 %d %d\"/>\n", g.ny + 1, g.nx + 1);
    f.printf("      <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n");
    f.printf("        <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">%.17g %.17g %.17g</DataItem>\n",
             -g.cell, y_edge, x_edge);
    f.printf("        <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">%.17g %.17g %.17g</DataItem>\n",
             g.cell, g.cell, g.cell);
    f.printf("      </Geometry>\n");
  }
  void attribute(const char* name, const char* type, const char* center) {
    f.printf("      <Attribute Name=\"%s\" AttributeType=\"%s\" Center=\"%s\">\n", name, type, center);
  }
  void end_attribute() { f.printf("      </Attribute>\n"); }
  void grain_scalars(const std::string& n) {
    attribute("radius", "Scalar", "Node");
    hdf(n, "/reference/radius");
    end_attribute();
    attribute("is_wall", "Scalar", "Node");
    hdf(n, "/reference/is_wall", "UChar", 1);
    end_attribute();
  }
};

std::string relative_name(const std::string& h5, const std::string& xdmf_path, const std::string& h5_name) {
  namespace fs = std::filesystem;
  return !h5_name.empty() ? h5_name : fs::absolute(h5).lexically_proximate(fs::absolute(xdmf_path).parent_path()).string();
}

// The static_grains of the first step, whose vertices and reference positions the other grains
// grids include (a shared Topology or Geometry: an included DataItem Xdmf3 would move
// into its first user).
const char* const first_static_grains = "/Xdmf/Domain/Grid[@Name='snapshots']/Grid[1]/Grid[@Name='static_grains']";

void include(TextFile& f, const std::string& xpath) {
  f.printf("      <xi:include xpointer=\"xpointer(%s)\"/>\n", xpath.c_str());
}

// The final state: the response field and σ^ref as cell data, and the grains at their reference
// positions with the final displacement, each grain a vertex. The vertices and positions are
// inline (run.h5 keeps x and y apart, and Xdmf3 joins no arrays), written once: `shared` (the
// XPath of their first static_grains) or empty to write them here.
void write_static(Writer& w, const RunFile& run, const std::string& shared) {
  TextFile& f = w.f;
  const RunGrid& g = run.grid();
  const std::string dims = "1 " + std::to_string(g.ny) + " " + std::to_string(g.nx);
  f.printf("    <Grid Name=\"static\" GridType=\"Uniform\">\n");
  w.cell_mesh(g);
  for (const char* c : stress_components) {
    w.attribute(c, "Scalar", "Cell");
    w.hdf(dims, std::string("/static/") + c);
    w.end_attribute();
  }
  if (run.has_reference_stress())
    for (const char* c : stress_components) {
      const std::string name = std::string("reference_") + c;
      w.attribute(name.c_str(), "Scalar", "Cell");
      w.hdf(dims, std::string("/reference/") + c);
      w.end_attribute();
    }
  f.printf("    </Grid>\n");
  const std::size_t n = run.grains();
  f.printf("    <Grid Name=\"static_grains\" GridType=\"Uniform\">\n");
  if (!shared.empty()) {
    include(f, shared + "/Topology");
    include(f, shared + "/Geometry");
  } else {
    const RunReference ref = run.reference();
    f.printf("      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%zu\" NodesPerElement=\"1\">\n", n);
    f.printf("        <DataItem Dimensions=\"%zu\" NumberType=\"Int\" Format=\"XML\">", n);
    for (std::size_t a = 0; a < n; ++a) f.printf(a + 1 < n ? "%zu " : "%zu", a);
    f.printf("</DataItem>\n      </Topology>\n");
    f.printf("      <Geometry GeometryType=\"XY\">\n");
    f.printf("        <DataItem Dimensions=\"%zu 2\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">\n", n);
    for (std::size_t a = 0; a < n; ++a) f.printf("%.17g %.17g\n", ref.x[a], ref.y[a]);
    f.printf("        </DataItem>\n      </Geometry>\n");
  }
  w.grain_scalars(std::to_string(n));
  for (const char* u : {"ux", "uy"}) {
    w.attribute(u, "Scalar", "Node");
    w.hdf(std::to_string(n), std::string("/static/") + u);
    w.end_attribute();
  }
  f.printf("    </Grid>\n");
}

// Step k of the run's time series: the stress snapshot k as cell data; the grains of the last
// grain snapshot taken by then (j, at time t_j; none if j < 0); the final state.
void write_step(Writer& w, const RunFile& run, std::size_t k, long j) {
  TextFile& f = w.f;
  const RunGrid& g = run.grid();
  const std::string cells = std::to_string(g.ny) + " " + std::to_string(g.nx);
  f.printf("    <Grid Name=\"snapshot\" GridType=\"Collection\" CollectionType=\"Spatial\">\n");
  f.printf("      <Time Value=\"%.17g\"/>\n", run.snapshot_times()[k]);
  f.printf("    <Grid Name=\"stress\" GridType=\"Uniform\">\n");
  w.cell_mesh(g);
  for (const char* c : stress_components) {
    w.attribute(c, "Scalar", "Cell");
    w.slab(k, run.snapshot_times().size(), cells, "1 " + cells, std::string("/snapshots/") + c);
    w.end_attribute();
  }
  f.printf("    </Grid>\n");
  if (j >= 0) {
    const std::size_t n = run.grains(), gs = run.grain_snapshot_times().size();
    const std::string row = std::to_string(n) + " 2";
    f.printf("    <Grid Name=\"grains\" GridType=\"Uniform\">\n");
    include(f, std::string(first_static_grains) + "/Topology");
    f.printf("      <Geometry GeometryType=\"XY\">\n");
    w.slab(j, gs, row, row, "/grain_snapshots/position");
    f.printf("      </Geometry>\n");
    w.grain_scalars(std::to_string(n));
    for (const char* v : {"displacement", "velocity", "force_change"}) {
      w.attribute(v, "Vector", "Node");
      w.slab(j, gs, row, row, std::string("/grain_snapshots/") + v);
      w.end_attribute();
    }
    w.attribute("snapshot_time", "Scalar", "Grid");
    f.printf("        <DataItem Dimensions=\"1\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">%.17g</DataItem>\n",
             run.grain_snapshot_times()[j]);
    w.end_attribute();
    f.printf("    </Grid>\n");
  }
  write_static(w, run, k == 0 ? "" : first_static_grains);
  f.printf("    </Grid>\n");
}

void header(TextFile& f, const std::string& comment) {
  f.printf("<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<!-- %s -->\n", comment.c_str());
  f.printf("<Xdmf Version=\"2.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n  <Domain>\n");
}

}  // namespace

void write_run_xdmf(const std::string& run_h5, const std::string& xdmf_path, const std::string& h5_name) {
  const RunFile run(run_h5);  // InputError: not a run of this layout
  if (!run.has_static())
    throw InputError(run_h5 + ": has no /static (an interrupted run?); XDMF describes a complete run.h5");
  const std::vector<double>& times = run.snapshot_times();
  const std::vector<double>& grain_times = run.grain_snapshot_times();
  TextFile f(xdmf_path);
  Writer w{f, relative_name(run_h5, xdmf_path, h5_name)};
  header(f, "granwave run " + w.h5 +
                ": the snapshots as one time series [s]; each step holds the stress [N/m] (response sigma^per - "
                "sigma^ref, compression > 0) as cell data on the coarse-graining cells [m], the grains of the last grain "
                "snapshot (its snapshot_time [s]) as points [m] with radius [m], displacement [m], velocity [m/s] and "
                "force change [N], and the final state: static (the response field and sigma^ref), static_grains "
                "(reference positions [m], final displacement ux, uy [m]). Positions (grains and cells) are x, y [m] from the "
                "box's lower-left corner, y upward, as in run.h5's /reference and /grain_snapshots; the force acts at "
                "/grid@origin_x, origin_y");
  if (times.empty()) {
    write_static(w, run, "");
  } else {
    f.printf("    <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    long j = -1;  // the last grain snapshot taken by times[k] (grain snapshots go with field snapshots)
    for (std::size_t k = 0; k < times.size(); ++k) {
      while (j + 1 < static_cast<long>(grain_times.size()) && grain_times[j + 1] <= times[k]) ++j;
      write_step(w, run, k, j);
    }
    f.printf("    </Grid>\n");
  }
  f.printf("  </Domain>\n</Xdmf>\n");
  f.commit();
}

void write_analysis_xdmf(const std::string& analysis_h5, const std::string& xdmf_path, const std::string& h5_name) {
  const auto in = h5::File::open(analysis_h5);
  for (const char* need : {"/statics/x", "/statics/y", "/statics/sigma_yy"})
    if (!in.exists(need)) throw InputError(analysis_h5 + ": has no " + need + "; not an analysis.h5 with statics");
  const std::size_t nx = in.read_doubles("/statics/x").size();
  std::vector<std::string> names{""};  // "" = the statics themselves
  for (const char* r : {"layer_rough", "layer_smooth", "strip_rough", "strip_smooth"})
    if (in.exists(std::string("/elastic/") + r + "/sigma_yy")) names.push_back(r);
  TextFile f(xdmf_path);
  Writer w{f, relative_name(analysis_h5, xdmf_path, h5_name)};
  const std::string comment = "granwave analysis " + w.h5 +
                              ": static response per unit force sigma l / f [1] on the analysed rows, x and y in units "
                              "of l from the force (y upward), and the elastic references";
  header(f, comment);
  for (const auto& name : names) {
    const std::string g = name.empty() ? "/statics" : "/elastic/" + name;
    const std::size_t ny = in.read_doubles(name.empty() ? "/statics/y" : g + "/y").size();
    const std::string dims = "1 " + std::to_string(ny) + " " + std::to_string(nx);
    f.printf("    <Grid Name=\"%s\" GridType=\"Uniform\">\n", name.empty() ? "statics" : name.c_str());
    f.printf("      <Topology TopologyType=\"3DRectMesh\" Dimensions=\"%s\"/>\n", dims.c_str());
    f.printf("      <Geometry GeometryType=\"VXVYVZ\">\n");
    w.hdf(std::to_string(nx), "/statics/x");
    w.hdf(std::to_string(ny), name.empty() ? "/statics/y" : g + "/y");
    f.printf("        <DataItem Dimensions=\"1\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">0</DataItem>\n");
    f.printf("      </Geometry>\n");
    for (const char* c : stress_components) {
      w.attribute(c, "Scalar", "Node");
      w.hdf(dims, g + "/" + c);
      w.end_attribute();
    }
    f.printf("    </Grid>\n");
  }
  f.printf("  </Domain>\n</Xdmf>\n");
  f.commit();
}

}  // namespace granwave::io
