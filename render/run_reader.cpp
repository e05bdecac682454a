#include "render/run_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "io/granwave_file.h"
#include "io/packing_io.h"
#include "core/errors.h"

namespace granwave::render {

FileKind detect_file_kind(const std::string& path) {
  const io::FileKind kind = io::file_kind(path);  // InputError: missing, or not HDF5
  if (kind == io::FileKind::packing) return FileKind::packing;
  if (kind == io::FileKind::run) return FileKind::run;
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
  if (io::file_kind(path) != io::FileKind::packing) throw InputError(path + ": not a packing.h5 (no /grains/x)");
  PackingContacts c;
  const Packing pk = read_packing_h5(path, &c);  // io/packing_io: the one reader of packing.h5
  const Grains& g = pk.grains;
  Packing2D p;
  p.x = g.x;
  p.y = g.y;
  p.radius = g.radius;
  p.is_wall = g.is_wall;
  p.lx = pk.box.lx;
  p.ly = pk.box.ly;
  if (!(p.lx > 0) || !(p.ly > 0)) throw InputError(path + ": /box must hold two positive lengths [Lx, Ly]");
  p.periodic_x = true;
  p.contacts.resize(c.i.size());
  for (std::size_t k = 0; k < c.i.size(); ++k)
    p.contacts[k] = {static_cast<std::size_t>(c.i[k]), static_cast<std::size_t>(c.j[k]), c.fn[k]};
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

RunReader::RunReader(const std::string& path) : path_(path), file_(path) {
  const io::RunGrid& g = file_.grid();
  grid_.cell = g.cell;
  grid_.origin_x = g.origin_x;
  grid_.origin_y = g.origin_y;
  grid_.ix_min = g.ix_min;
  grid_.iy_min = g.iy_min;
  grid_.nx = g.nx;
  grid_.ny = g.ny;
}

std::string RunReader::scene_name() const { return file_.attributes().scene_name; }
std::string RunReader::scene_text() const { return file_.attributes().scene_text; }
std::string RunReader::status() const { return file_.attributes().status; }
std::optional<std::size_t> RunReader::force_grain() const { return file_.attributes().force_grain; }

Packing2D RunReader::reference(std::string* box_note) const {
  io::RunReference r = file_.reference();
  Packing2D p;
  p.x = std::move(r.x);
  p.y = std::move(r.y);
  p.radius = std::move(r.radius);
  p.is_wall = std::move(r.is_wall);
  p.contacts.resize(r.contact_i.size());
  for (std::size_t k = 0; k < r.contact_i.size(); ++k)
    p.contacts[k] = {static_cast<std::size_t>(r.contact_i[k]), static_cast<std::size_t>(r.contact_j[k]), r.fn[k]};
  p.periodic_x = true;
  p.lx = file_.grid().lx;
  p.ly = file_.grid().ly;
  if (box_note) *box_note = "box from /box";
  return p;
}

bool RunReader::has_static_field() const { return file_.has_static(); }

bool RunReader::has_force_changes() const { return file_.has_force_changes(); }

CellField RunReader::static_field(StressComponent c) const { return grid_.field(file_.static_field(component_name(c))); }

std::vector<ContactChange> RunReader::force_changes() const {
  const io::RunReference r = file_.reference();
  const auto dfn = file_.contact_change("dfn");
  std::vector<ContactChange> out(r.contact_i.size());
  for (std::size_t k = 0; k < out.size(); ++k)
    out[k] = {static_cast<std::size_t>(r.contact_i[k]), static_cast<std::size_t>(r.contact_j[k]), dfn[k]};
  return out;
}

void RunReader::read_snapshot_values(std::size_t k, StressComponent c, std::vector<double>& out) const {
  file_.read_snapshot(k, component_name(c), out);
}

CellField RunReader::snapshot(std::size_t k, StressComponent c) const {
  std::vector<double> v;
  read_snapshot_values(k, c, v);
  return grid_.field(std::move(v));
}

}  // namespace granwave::render
