#include "render/run_reader.h"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "sim/errors.h"

namespace granwave::render {

namespace {

std::string str(std::size_t v) { return std::to_string(v); }

// Dimensions of a dataset (empty if it is missing).
std::vector<hsize_t> dims_of(const h5::File& f, const std::string& name) {
  if (!f.exists(name)) return {};
  hid_t d = H5Dopen2(f.id(), name.c_str(), H5P_DEFAULT);
  if (d < 0) return {};
  hid_t s = H5Dget_space(d);
  const int rank = H5Sget_simple_extent_ndims(s);
  std::vector<hsize_t> dims(rank > 0 ? static_cast<std::size_t>(rank) : 0);
  if (rank > 0) H5Sget_simple_extent_dims(s, dims.data(), nullptr);
  H5Sclose(s);
  H5Dclose(d);
  return dims;
}

std::string attr_or(const h5::File& f, const std::string& object, const std::string& name) {
  return f.has_attr(object, name) ? f.read_attr_string(object, name) : std::string();
}

int int_attr(const h5::File& f, const std::string& object, const std::string& name) {
  return static_cast<int>(f.read_attr_integer(object, name, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
}

std::vector<Contact> read_contacts(const h5::File& f, const std::string& i_name, const std::string& j_name,
                                   const std::string& fn_name, std::size_t grains) {
  const auto ci = f.read_ints(i_name);
  const auto cj = f.read_ints(j_name);
  const auto fn = f.read_doubles(fn_name);
  if (cj.size() != ci.size() || fn.size() != ci.size())
    throw InputError(f.path() + ": " + i_name + ", " + j_name + " and " + fn_name + " have different lengths (" +
                     str(ci.size()) + ", " + str(cj.size()) + ", " + str(fn.size()) + ")");
  std::vector<Contact> out(ci.size());
  for (std::size_t k = 0; k < ci.size(); ++k) {
    if (ci[k] < 0 || cj[k] < 0 || static_cast<std::size_t>(ci[k]) >= grains ||
        static_cast<std::size_t>(cj[k]) >= grains)
      throw InputError(f.path() + ": contact " + str(k) + " joins grains " + std::to_string(ci[k]) + " and " +
                       std::to_string(cj[k]) + " but there are " + str(grains));
    out[k] = {static_cast<std::size_t>(ci[k]), static_cast<std::size_t>(cj[k]), fn[k]};
  }
  return out;
}

// A sibling packing.h5 describing the same grains, if there is one: its box.
std::optional<std::pair<double, double>> sibling_box(const std::string& run_path, std::size_t grains) {
  const auto candidate = std::filesystem::path(run_path).parent_path() / "packing.h5";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(candidate, ec)) return std::nullopt;
  try {
    auto f = h5::File::open(candidate.string());
    if (!f.exists("/box") || !f.exists("/grains/x")) return std::nullopt;
    if (f.read_doubles("/grains/x").size() != grains) return std::nullopt;
    const auto box = f.read_doubles("/box");
    if (box.size() != 2 || !(box[0] > 0) || !(box[1] > 0)) return std::nullopt;
    return std::make_pair(box[0], box[1]);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

FileKind detect_file_kind(const std::string& path) {
  auto f = h5::File::open(path);  // InputError: missing, or not HDF5
  if (f.exists("/grains/x")) return FileKind::packing;
  if (f.exists("/reference/x")) return FileKind::run;
  throw InputError(path + ": not a granwave packing.h5 (no /grains) or run.h5 (no /reference)");
}

const char* component_name(StressComponent c) {
  switch (c) {
    case StressComponent::xx:
      return "sigma_xx";
    case StressComponent::yy:
      return "sigma_yy";
    case StressComponent::xy:
      return "sigma_xy";
  }
  return "sigma_yy";
}

std::string component_symbol(StressComponent c) {
  const char* sub = c == StressComponent::xx ? "xx" : c == StressComponent::yy ? "yy" : "xy";
  return std::string("\xCF\x83_{") + sub + "}";
}

std::string component_title(StressComponent c) { return component_symbol(c) + " response [N/m]"; }

StressComponent parse_component(const std::string& name) {
  for (auto c : {StressComponent::xx, StressComponent::yy, StressComponent::xy}) {
    const std::string full = component_name(c);
    if (name == full || name == full.substr(6)) return c;
  }
  throw InputError("--field '" + name + "': unknown stress component; choose sigma_xx, sigma_yy or sigma_xy");
}

Packing2D read_packing_picture(const std::string& path) {
  auto f = h5::File::open(path);
  if (!f.exists("/grains/x")) throw InputError(path + ": not a packing.h5 (no /grains/x)");
  Packing2D p;
  p.x = f.read_doubles("/grains/x");
  p.y = f.read_doubles("/grains/y");
  p.radius = f.read_doubles("/grains/radius");
  if (f.exists("/grains/is_wall")) p.is_wall = f.read_bytes("/grains/is_wall");
  const std::size_t n = p.x.size();
  if (p.y.size() != n || p.radius.size() != n || (!p.is_wall.empty() && p.is_wall.size() != n))
    throw InputError(path + ": /grains datasets have different lengths");
  const auto box = f.read_doubles("/box");
  if (box.size() != 2 || !(box[0] > 0) || !(box[1] > 0))
    throw InputError(path + ": /box must hold two positive lengths [Lx, Ly]");
  p.lx = box[0];
  p.ly = box[1];
  p.periodic_x = true;
  p.contacts = read_contacts(f, "/contacts/i", "/contacts/j", "/contacts/fn", n);
  return p;
}

CellField ResponseGrid::field(std::vector<double> values) const {
  CellField f;
  f.nx = nx;
  f.ny = ny;
  f.dx = f.dy = cell;
  // Cell (ix_min, iy_min) is centred at origin + (ix_min, iy_min)·l: its lower-left corner is
  // half a cell further down and left.
  f.x0 = origin_x + (ix_min - 0.5) * cell;
  f.y0 = origin_y + (iy_min - 0.5) * cell;
  f.values = std::move(values);
  return f;
}

RunReader::RunReader(const std::string& path) : path_(path), file_(h5::File::open(path)) {
  if (!file_.exists("/reference/x")) throw InputError(path + ": not a run.h5 (no /reference/x)");
  if (!file_.exists("/grid")) throw InputError(path + ": run.h5 without /grid");
  grid_.cell = file_.read_attr_double("/grid", "cell");
  grid_.origin_x = file_.read_attr_double("/grid", "origin_x");
  grid_.origin_y = file_.read_attr_double("/grid", "origin_y");
  grid_.ix_min = int_attr(file_, "/grid", "ix_min");
  grid_.iy_min = int_attr(file_, "/grid", "iy_min");
  grid_.nx = int_attr(file_, "/grid", "nx");
  grid_.ny = int_attr(file_, "/grid", "ny");
  if (!(grid_.cell > 0) || grid_.nx <= 0 || grid_.ny <= 0 || !std::isfinite(grid_.origin_x) ||
      !std::isfinite(grid_.origin_y))
    throw InputError(path + ": /grid has an empty or invalid cell grid (cell = " + std::to_string(grid_.cell) +
                     " m, nx = " + std::to_string(grid_.nx) + ", ny = " + std::to_string(grid_.ny) + ")");
  if (file_.exists("/snapshots/time")) {
    snapshot_times_ = file_.read_doubles("/snapshots/time");
    for (auto c : {StressComponent::xx, StressComponent::yy, StressComponent::xy}) {
      const std::string name = std::string("/snapshots/") + component_name(c);
      const auto d = dims_of(file_, name);
      // A recorder interrupted between the time row and the field rows may leave them one apart:
      // keep the snapshots every component has.
      if (d.size() != 2 || d[1] != grid_.size())
        throw InputError(path + ": " + name + " must be S x " + str(grid_.size()) + " (ny*nx of /grid)");
      snapshot_times_.resize(std::min<std::size_t>(snapshot_times_.size(), d[0]));
    }
  }
}

std::string RunReader::scene_name() const { return attr_or(file_, "/", "scene_name"); }
std::string RunReader::scene_text() const { return attr_or(file_, "/", "scene"); }
std::string RunReader::status() const { return attr_or(file_, "/", "status"); }

std::optional<std::size_t> RunReader::force_grain() const {
  if (!file_.has_attr("/", "force_grain")) return std::nullopt;
  const double g = file_.read_attr_double("/", "force_grain");
  if (!(g >= 0 && g <= std::numeric_limits<int>::max()) || g != std::floor(g)) return std::nullopt;
  return static_cast<std::size_t>(g);
}

Packing2D RunReader::reference(std::string* box_note) const {
  Packing2D p;
  p.x = file_.read_doubles("/reference/x");
  p.y = file_.read_doubles("/reference/y");
  p.radius = file_.read_doubles("/reference/radius");
  if (file_.exists("/reference/is_wall")) p.is_wall = file_.read_bytes("/reference/is_wall");
  const std::size_t n = p.x.size();
  if (p.y.size() != n || p.radius.size() != n || (!p.is_wall.empty() && p.is_wall.size() != n))
    throw InputError(path_ + ": /reference grain datasets have different lengths");
  if (file_.exists("/reference/contact_i"))
    p.contacts = read_contacts(file_, "/reference/contact_i", "/reference/contact_j", "/reference/fn", n);
  p.periodic_x = true;
  std::string note;
  // The period, most authoritative first.
  for (const char* name : {"/reference/box", "/box"}) {
    if (p.lx > 0 || !file_.exists(name)) continue;
    const auto box = file_.read_doubles(name);
    if (box.size() == 2 && box[0] > 0 && box[1] > 0) {
      p.lx = box[0];
      p.ly = box[1];
      note = std::string("box from ") + name;
    }
  }
  if (!(p.lx > 0) && file_.has_attr("/grid", "lx")) {
    p.lx = file_.read_attr_double("/grid", "lx");
    if (file_.has_attr("/grid", "ly")) p.ly = file_.read_attr_double("/grid", "ly");
    note = "box from /grid@lx";
  }
  if (!(p.lx > 0)) {
    if (auto box = sibling_box(path_, n)) {
      p.lx = box->first;
      p.ly = box->second;
      note = "box from the packing.h5 beside it";
    }
  }
  if (!(p.lx > 0)) {
    p.lx = infer_period_x(p);
    note = p.lx > 0 ? "x period inferred from the contacts crossing the seam" : "";
  }
  if (!(p.lx > 0)) {
    p.periodic_x = false;  // nothing crosses the seam: drawing the grains as they are is exact
    p.lx = 0.0;
    note = "no contact crosses the periodic seam: drawn without periodic images";
  }
  if (box_note) *box_note = note;
  return p;
}

bool RunReader::has_static_field() const {
  return file_.exists("/static/sigma_xx") && file_.exists("/static/sigma_yy") && file_.exists("/static/sigma_xy");
}

bool RunReader::has_force_changes() const {
  return file_.exists("/static/dfn") && file_.exists("/reference/contact_i");
}

CellField RunReader::static_field(StressComponent c) const {
  const std::string name = std::string("/static/") + component_name(c);
  auto v = file_.read_doubles(name);
  if (v.size() != grid_.size())
    throw InputError(path_ + ": " + name + " has " + str(v.size()) + " values for the " + std::to_string(grid_.ny) +
                     " x " + std::to_string(grid_.nx) + " grid");
  return grid_.field(std::move(v));
}

std::vector<ContactChange> RunReader::force_changes() const {
  const auto ci = file_.read_ints("/reference/contact_i");
  const auto cj = file_.read_ints("/reference/contact_j");
  const auto dfn = file_.read_doubles("/static/dfn");
  if (cj.size() != ci.size() || dfn.size() != ci.size())
    throw InputError(path_ + ": /static/dfn has " + str(dfn.size()) + " entries for " + str(ci.size()) +
                     " reference contacts");
  const std::size_t n = file_.read_doubles("/reference/x").size();
  std::vector<ContactChange> out(ci.size());
  for (std::size_t k = 0; k < ci.size(); ++k) {
    if (ci[k] < 0 || cj[k] < 0 || static_cast<std::size_t>(ci[k]) >= n || static_cast<std::size_t>(cj[k]) >= n)
      throw InputError(path_ + ": reference contact " + str(k) + " joins grains out of range");
    out[k] = {static_cast<std::size_t>(ci[k]), static_cast<std::size_t>(cj[k]), dfn[k]};
  }
  return out;
}

void RunReader::read_snapshot_values(std::size_t k, StressComponent c, std::vector<double>& out) const {
  if (k >= snapshot_count())
    throw InputError(path_ + ": snapshot " + str(k) + " requested but there are " + str(snapshot_count()));
  const std::string name = std::string("/snapshots/") + component_name(c);
  hid_t d = H5Dopen2(file_.id(), name.c_str(), H5P_DEFAULT);
  if (d < 0) throw InputError(path_ + ": missing dataset " + name);
  const hsize_t cells = grid_.size();
  out.resize(cells);
  hid_t fspace = H5Dget_space(d);
  hsize_t start[2] = {k, 0}, count[2] = {1, cells};
  H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, count, nullptr);
  hid_t mspace = H5Screate_simple(2, count, nullptr);
  const herr_t st = H5Dread(d, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, out.data());
  H5Sclose(mspace);
  H5Sclose(fspace);
  H5Dclose(d);
  if (st < 0) throw InputError(path_ + ": cannot read row " + str(k) + " of " + name);
}

CellField RunReader::snapshot(std::size_t k, StressComponent c) const {
  std::vector<double> v;
  read_snapshot_values(k, c, v);
  return grid_.field(std::move(v));
}

double infer_period_x(const Packing2D& p) {
  const std::size_t n = std::min({p.x.size(), p.y.size(), p.radius.size()});
  if (n == 0) return 0.0;
  const auto [lo, hi] = std::minmax_element(p.x.begin(), p.x.begin() + static_cast<std::ptrdiff_t>(n));
  const double extent = *hi - *lo;
  std::vector<double> periods;
  for (const Contact& c : p.contacts) {
    if (c.i >= n || c.j >= n) continue;
    const double dx = std::abs(p.x[c.i] - p.x[c.j]);
    if (!(dx > 0.5 * extent)) continue;
    const double d = p.radius[c.i] + p.radius[c.j];
    const double dy = p.y[c.i] - p.y[c.j];
    periods.push_back(dx + std::sqrt(std::max(0.0, d * d - dy * dy)));
  }
  if (periods.empty()) return 0.0;
  auto mid = periods.begin() + static_cast<std::ptrdiff_t>(periods.size() / 2);
  std::nth_element(periods.begin(), mid, periods.end());
  return *mid;
}

}  // namespace granwave::render
