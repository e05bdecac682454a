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

struct Writer {
  TextFile& f;
  std::string h5;  // the run file as the XDMF refers to it

  void hdf(const std::string& dims, const std::string& dataset, const char* type = "Float", int precision = 8,
           const char* indent = "          ") {
    f.printf("%s<DataItem Dimensions=\"%s\" NumberType=\"%s\" Precision=\"%d\" Format=\"HDF\">%s:%s</DataItem>\n", indent,
             dims.c_str(), type, precision, h5.c_str(), dataset.c_str());
  }
  void mesh(long nx, long ny, double x0, double y0, double cell) {
    // A 2DCoRectMesh would land in VTK's y-z plane: one layer of a 3D mesh keeps it in x-y.
    // XDMF lists dimensions, origin and spacing slowest first: z, y, x.
    f.printf("      <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"1 %ld %ld\"/>\n", ny, nx);
    f.printf("      <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n");
    f.printf("        <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">0 %.17g %.17g</DataItem>\n",
             y0, x0);
    f.printf("        <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">%.17g %.17g %.17g</DataItem>\n",
             cell, cell, cell);
    f.printf("      </Geometry>\n");
  }
};

}  // namespace

void write_run_xdmf(const std::string& run_h5, const std::string& xdmf_path, const std::string& h5_name) {
  const RunFile run(run_h5);  // InputError: not a run of this layout
  if (!run.has_static())
    throw InputError(run_h5 + ": has no /static (an interrupted run?); XDMF describes a complete run.h5");
  const RunGrid& g = run.grid();
  const long nx = g.nx, ny = g.ny;
  const double x0 = g.origin_x + g.ix_min * g.cell;  // first cell centre [m]
  const double y0 = g.origin_y + g.iy_min * g.cell;
  const std::size_t n = run.grains();
  const std::vector<double>& times = run.snapshot_times();
  const std::vector<double>& grain_times = run.grain_snapshot_times();
  const std::string cells = std::to_string(ny) + " " + std::to_string(nx);
  const std::string dims = "1 " + cells;
  const std::string ns = std::to_string(n);

  namespace fs = std::filesystem;
  const fs::path dir = fs::absolute(xdmf_path).parent_path();
  TextFile f(xdmf_path);
  Writer w{f, !h5_name.empty() ? h5_name : fs::absolute(run_h5).lexically_proximate(dir).string()};
  f.printf("<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n");
  f.printf("<!-- granwave run %s: stress [N/m] (response sigma^per - sigma^ref and reference sigma^ref, compression > 0) "
           "on the cell centres [m]; grains as points [m] with radius [m], displacement u [m], velocity [m/s] and "
           "force change [N]; times [s] -->\n",
           w.h5.c_str());
  f.printf("<Xdmf Version=\"2.0\">\n  <Domain>\n");
  // Row k of a (count, row...) dataset, read as `shape` (a field: "1 ny nx", the mesh's
  // dimensions, else VTK takes its rows for components).
  auto slab = [&](std::size_t k, std::size_t count, const std::string& row, const std::string& shape,
                  const std::string& dataset) {
    const std::string full = std::to_string(count) + " " + row;
    const int rank = 2 + static_cast<int>(std::count(row.begin(), row.end(), ' '));  // (count, row...)
    std::string start = std::to_string(k), stride = "1";
    for (int r = 1; r < rank; ++r) start += " 0", stride += " 1";
    f.printf("        <DataItem ItemType=\"HyperSlab\" Dimensions=\"%s\" Type=\"HyperSlab\">\n", shape.c_str());
    f.printf("          <DataItem Dimensions=\"3 %d\" NumberType=\"Int\" Format=\"XML\">%s %s 1 %s</DataItem>\n", rank,
             start.c_str(), stride.c_str(), row.c_str());
    w.hdf(full, dataset);
    f.printf("        </DataItem>\n");
  };
  if (!times.empty()) {
    f.printf("    <Grid Name=\"stress\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for (std::size_t k = 0; k < times.size(); ++k) {
      f.printf("    <Grid Name=\"stress_%zu\" GridType=\"Uniform\">\n      <Time Value=\"%.17g\"/>\n", k, times[k]);
      w.mesh(nx, ny, x0, y0, g.cell);
      for (const char* c : stress_components) {
        f.printf("      <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Node\">\n", c);
        slab(k, times.size(), cells, dims, std::string("/snapshots/") + c);
        f.printf("      </Attribute>\n");
      }
      f.printf("    </Grid>\n");
    }
    f.printf("    </Grid>\n");
  }
  f.printf("    <Grid Name=\"static\" GridType=\"Uniform\">\n");
  w.mesh(nx, ny, x0, y0, g.cell);
  for (const char* c : stress_components) {
    f.printf("      <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Node\">\n", c);
    w.hdf(dims, std::string("/static/") + c, "Float", 8, "        ");
    f.printf("      </Attribute>\n");
  }
  if (run.has_reference_stress())
    for (const char* c : stress_components) {
      f.printf("      <Attribute Name=\"reference_%s\" AttributeType=\"Scalar\" Center=\"Node\">\n", c);
      w.hdf(dims, std::string("/reference/") + c, "Float", 8, "        ");
      f.printf("      </Attribute>\n");
    }
  f.printf("    </Grid>\n");
  auto points_header = [&] {
    f.printf("      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%zu\" NodesPerElement=\"1\"/>\n", n);
  };
  auto scalar = [&](const char* name, const char* dataset, const char* type, int precision) {
    f.printf("      <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Node\">\n", name);
    w.hdf(ns, dataset, type, precision, "        ");
    f.printf("      </Attribute>\n");
  };
  // The final state: grains at their reference positions with the final displacement.
  f.printf("    <Grid Name=\"grains\" GridType=\"Uniform\">\n");
  points_header();
  f.printf("      <Geometry GeometryType=\"X_Y\">\n");
  w.hdf(ns, "/reference/x", "Float", 8, "        ");
  w.hdf(ns, "/reference/y", "Float", 8, "        ");
  f.printf("      </Geometry>\n");
  scalar("radius", "/reference/radius", "Float", 8);
  scalar("is_wall", "/reference/is_wall", "UChar", 1);
  scalar("ux", "/static/ux", "Float", 8);
  scalar("uy", "/static/uy", "Float", 8);
  f.printf("      <Attribute Name=\"u\" AttributeType=\"Vector\" Center=\"Node\">\n");
  f.printf("        <DataItem ItemType=\"Function\" Function=\"JOIN($0, $1, 0 * $0)\" Dimensions=\"%zu 3\">\n", n);
  w.hdf(ns, "/static/ux");
  w.hdf(ns, "/static/uy");
  f.printf("        </DataItem>\n      </Attribute>\n");
  f.printf("    </Grid>\n");
  // The grain snapshots: points at their positions then, 2-vectors (VTK pads them with z = 0).
  if (!grain_times.empty()) {
    const std::string row = ns + " 2";
    f.printf("    <Grid Name=\"grain_snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for (std::size_t k = 0; k < grain_times.size(); ++k) {
      f.printf("    <Grid Name=\"grains_%zu\" GridType=\"Uniform\">\n      <Time Value=\"%.17g\"/>\n", k, grain_times[k]);
      points_header();
      f.printf("      <Geometry GeometryType=\"XY\">\n");
      slab(k, grain_times.size(), row, row, "/grain_snapshots/position");
      f.printf("      </Geometry>\n");
      scalar("radius", "/reference/radius", "Float", 8);
      scalar("is_wall", "/reference/is_wall", "UChar", 1);
      for (const char* v : {"displacement", "velocity", "force_change"}) {
        f.printf("      <Attribute Name=\"%s\" AttributeType=\"Vector\" Center=\"Node\">\n", v);
        slab(k, grain_times.size(), row, row, std::string("/grain_snapshots/") + v);
        f.printf("      </Attribute>\n");
      }
      f.printf("    </Grid>\n");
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
  namespace fs = std::filesystem;
  TextFile f(xdmf_path);
  Writer w{f, !h5_name.empty() ? h5_name
                               : fs::absolute(analysis_h5).lexically_proximate(fs::absolute(xdmf_path).parent_path()).string()};
  f.printf("<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n");
  f.printf("<!-- granwave analysis %s: static response per unit force sigma l / f [1/l] on the analysed rows, x and y "
           "in units of l from the force (y upward), and the elastic references -->\n",
           w.h5.c_str());
  f.printf("<Xdmf Version=\"2.0\">\n  <Domain>\n");
  for (const auto& name : names) {
    const std::string g = name.empty() ? "/statics" : "/elastic/" + name;
    const std::size_t ny = in.read_doubles(name.empty() ? "/statics/y" : g + "/y").size();
    const std::string dims = "1 " + std::to_string(ny) + " " + std::to_string(nx);
    f.printf("    <Grid Name=\"%s\" GridType=\"Uniform\">\n", name.empty() ? "statics" : name.c_str());
    f.printf("      <Topology TopologyType=\"3DRectMesh\" Dimensions=\"%s\"/>\n", dims.c_str());
    f.printf("      <Geometry GeometryType=\"VXVYVZ\">\n");
    w.hdf(std::to_string(nx), "/statics/x", "Float", 8, "        ");
    w.hdf(std::to_string(ny), name.empty() ? "/statics/y" : g + "/y", "Float", 8, "        ");
    f.printf("        <DataItem Dimensions=\"1\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">0</DataItem>\n");
    f.printf("      </Geometry>\n");
    for (const char* c : {"sigma_xx", "sigma_yy", "sigma_xy"}) {
      f.printf("      <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Node\">\n", c);
      w.hdf(dims, g + "/" + c, "Float", 8, "        ");
      f.printf("      </Attribute>\n");
    }
    f.printf("    </Grid>\n");
  }
  f.printf("  </Domain>\n</Xdmf>\n");
  f.commit();
}

}  // namespace granwave::io
