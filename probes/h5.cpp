#include "probes/h5.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "sim/errors.h"

namespace granwave::h5 {

namespace {
struct Silence {  // HDF5 prints its own error stack; we report our own messages instead.
  Silence() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const Silence silence_once;

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: " + what);
}

// Number of values of an open attribute (−1 if unknown).
hssize_t attr_values(hid_t a) {
  const hid_t space = H5Aget_space(a);
  const hssize_t n = space < 0 ? -1 : H5Sget_simple_extent_npoints(space);
  if (space >= 0) H5Sclose(space);
  return n;
}

std::string parent_of(const std::string& name) {
  const auto pos = name.find_last_of('/');
  return pos == std::string::npos || pos == 0 ? "/" : name.substr(0, pos);
}

// A damaged header can claim any number of values: unless the data are compressed, the file must
// store them all. Checked before memory is allocated for them (else a flipped bit asks for TB);
// on failure the dataset and its dataspace are closed.
void check_stored(hid_t d, hid_t space, const std::string& name, const std::string& path) {
  const hssize_t n = space < 0 ? -1 : H5Sget_simple_extent_npoints(space);
  const hid_t type = H5Dget_type(d), dcpl = H5Dget_create_plist(d);
  const std::size_t size = type < 0 ? 0 : H5Tget_size(type);
  bool compressed = false;
  const int filters = dcpl < 0 ? 0 : H5Pget_nfilters(dcpl);
  for (int k = 0; k < filters; ++k) {
    unsigned flags = 0, config = 0;
    std::size_t nvalues = 0;
    compressed |= H5Pget_filter2(dcpl, static_cast<unsigned>(k), &flags, &nvalues, nullptr, 0, nullptr, &config) !=
                  H5Z_FILTER_FLETCHER32;
  }
  if (dcpl >= 0) H5Pclose(dcpl);
  if (type >= 0) H5Tclose(type);
  const bool ok = n >= 0 && size > 0 && (compressed || H5Dget_storage_size(d) / size >= static_cast<hsize_t>(n));
  if (!ok) {
    if (space >= 0) H5Sclose(space);
    H5Dclose(d);
    throw InputError(path + ": dataset " + name + " claims " + std::to_string(n) +
                     " values but the file does not hold them (damaged or truncated file)");
  }
}

template <class T>
std::vector<T> read_any(hid_t file, const std::string& name, hid_t type, const std::string& path) {
  hid_t d = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (d < 0) throw InputError(path + ": missing dataset " + name);
  hid_t s = H5Dget_space(d);
  check_stored(d, s, name, path);
  const hssize_t n = H5Sget_simple_extent_npoints(s);
  std::vector<T> v(static_cast<std::size_t>(n));
  herr_t st = n > 0 ? H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) : 0;
  H5Sclose(s);
  H5Dclose(d);
  if (st < 0) throw InputError(path + ": cannot read dataset " + name);
  return v;
}
}  // namespace

File File::open(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path + ": not an HDF5 file");
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw InputError(path + ": cannot open HDF5 file");
  return File(id, path, "");
}

File File::create(const std::string& path) {
  const std::string tmp = path + ".tmp";
  hid_t id = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) throw InputError(path + ": cannot create file (is the folder writable?)");
  return File(id, path, tmp);
}

File::File(File&& o) noexcept : id_(o.id_), path_(std::move(o.path_)), tmp_(std::move(o.tmp_)) { o.id_ = -1; }

File::~File() {
  if (id_ >= 0) H5Fclose(id_);
  if (!tmp_.empty()) std::remove(tmp_.c_str());
}

void File::commit() {
  if (tmp_.empty()) return;
  check(H5Fflush(id_, H5F_SCOPE_GLOBAL), "flush " + path_);
  H5Fclose(id_);
  id_ = -1;
  std::filesystem::rename(tmp_, path_);
  tmp_.clear();
}

void File::flush() { check(H5Fflush(id_, H5F_SCOPE_GLOBAL), "flush " + path_); }

bool File::exists(const std::string& object) const {
  if (object == "/") return true;
  // Check each level: H5Lexists fails on a missing intermediate group.
  std::string cur;
  std::size_t start = 1;
  while (start <= object.size()) {
    auto end = object.find('/', start);
    if (end == std::string::npos) end = object.size();
    cur += "/" + object.substr(start, end - start);
    if (H5Lexists(id_, cur.c_str(), H5P_DEFAULT) <= 0) return false;
    start = end + 1;
  }
  return true;
}

void File::ensure_group(const std::string& group) {
  if (group.empty() || group == "/" || exists(group)) return;
  ensure_group(parent_of(group));
  hid_t g = H5Gcreate2(id_, group.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  check(g, "create group " + group);
  H5Gclose(g);
}

void File::write_raw(const std::string& name, hid_t type, const void* data, std::size_t rows, std::size_t cols,
                     const std::string& units, const std::string& description) {
  ensure_group(parent_of(name));
  hsize_t dims[2] = {rows, cols};
  hid_t space = H5Screate_simple(cols ? 2 : 1, dims, nullptr);
  hid_t d = H5Dcreate2(id_, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  check(d, "create dataset " + name);
  if (rows > 0) check(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + name);
  H5Dclose(d);
  H5Sclose(space);
  attr(name, "units", units);
  attr(name, "description", description);
}

void File::write(const std::string& name, const std::vector<double>& v, const std::string& units,
                 const std::string& description) {
  write_raw(name, H5T_NATIVE_DOUBLE, v.data(), v.size(), 0, units, description);
}
void File::write(const std::string& name, const std::vector<int>& v, const std::string& units,
                 const std::string& description) {
  write_raw(name, H5T_NATIVE_INT, v.data(), v.size(), 0, units, description);
}
void File::write(const std::string& name, const std::vector<std::uint8_t>& v, const std::string& units,
                 const std::string& description) {
  write_raw(name, H5T_NATIVE_UINT8, v.data(), v.size(), 0, units, description);
}
void File::write_matrix(const std::string& name, const std::vector<double>& v, std::size_t rows, std::size_t cols,
                        const std::string& units, const std::string& description) {
  write_raw(name, H5T_NATIVE_DOUBLE, v.data(), rows, cols, units, description);
}
void File::write_strings(const std::string& name, const std::vector<std::string>& v, const std::string& description) {
  ensure_group(parent_of(name));
  std::size_t len = 1;
  for (const auto& x : v) len = std::max(len, x.size() + 1);
  std::vector<char> buf(len * v.size(), '\0');
  for (std::size_t i = 0; i < v.size(); ++i) std::copy(v[i].begin(), v[i].end(), buf.begin() + i * len);
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, len);
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  hsize_t dims[1] = {v.size()};
  hid_t space = H5Screate_simple(1, dims, nullptr);
  hid_t d = H5Dcreate2(id_, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  check(d, "create dataset " + name);
  if (!v.empty()) check(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), "write " + name);
  H5Dclose(d);
  H5Sclose(space);
  H5Tclose(type);
  attr(name, "units", std::string("1"));
  attr(name, "description", description);
}

// Fixed- or variable-length strings (files from other tools may use either).
std::vector<std::string> File::read_strings(const std::string& name) const {
  if (!exists(name)) throw InputError(path_ + ": missing dataset " + name);
  const hid_t d = H5Dopen2(id_, name.c_str(), H5P_DEFAULT);
  if (d < 0) throw InputError(path_ + ": cannot open dataset " + name);
  const hid_t space = H5Dget_space(d);
  check_stored(d, space, name, path_);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  const hid_t type = H5Dget_type(d);
  std::vector<std::string> out;
  herr_t st = 0;
  if (H5Tget_class(type) != H5T_STRING) {
    st = -1;
  } else if (n > 0 && H5Tis_variable_str(type) > 0) {
    const hid_t mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, H5T_VARIABLE);
    std::vector<char*> buf(static_cast<std::size_t>(n), nullptr);
    st = H5Dread(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
    if (st >= 0) {
      for (char* s : buf) out.emplace_back(s ? s : "");
      H5Dvlen_reclaim(mem, space, H5P_DEFAULT, buf.data());
    }
    H5Tclose(mem);
  } else if (n > 0) {
    const std::size_t size = H5Tget_size(type);
    const hid_t mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, size);
    H5Tset_strpad(mem, H5T_STR_NULLPAD);
    std::vector<char> buf(static_cast<std::size_t>(n) * size + 1, '\0');
    st = H5Dread(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
    if (st >= 0)
      for (hssize_t i = 0; i < n; ++i) {
        const char* s = buf.data() + static_cast<std::size_t>(i) * size;
        out.emplace_back(s, strnlen(s, size));
      }
    H5Tclose(mem);
  }
  H5Sclose(space);
  H5Tclose(type);
  H5Dclose(d);
  if (st < 0) throw InputError(path_ + ": dataset " + name + " is not readable as strings");
  return out;
}


void File::write_scalar(const std::string& name, double v, const std::string& units, const std::string& description) {
  ensure_group(parent_of(name));
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t d = H5Dcreate2(id_, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  check(d, "create dataset " + name);
  check(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v), "write " + name);
  H5Dclose(d);
  H5Sclose(space);
  attr(name, "units", units);
  attr(name, "description", description);
}

void File::write_attr(const std::string& object, const std::string& name, hid_t type, const void* value) {
  hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0)
    H5Adelete_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT);
  hid_t a = H5Acreate_by_name(id_, object.c_str(), name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  check(a, "attribute " + object + "@" + name);
  check(H5Awrite(a, type, value), "write attribute " + name);
  H5Aclose(a);
  H5Sclose(space);
}

void File::attr(const std::string& object, const std::string& name, const std::string& value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() ? value.size() : 1);
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  write_attr(object, name, type, value.empty() ? "" : value.c_str());
  H5Tclose(type);
}

void File::attr(const std::string& object, const std::string& name, double value) {
  write_attr(object, name, H5T_NATIVE_DOUBLE, &value);
}

void File::attr(const std::string& object, const std::string& name, long value) {
  write_attr(object, name, H5T_NATIVE_LONG, &value);
}

std::vector<double> File::read_doubles(const std::string& name) const {
  return read_any<double>(id_, name, H5T_NATIVE_DOUBLE, path_);
}
std::vector<int> File::read_ints(const std::string& name) const { return read_any<int>(id_, name, H5T_NATIVE_INT, path_); }
std::vector<std::uint8_t> File::read_bytes(const std::string& name) const {
  return read_any<std::uint8_t>(id_, name, H5T_NATIVE_UINT8, path_);
}
double File::read_scalar(const std::string& name) const {
  auto v = read_doubles(name);
  if (v.size() != 1) throw InputError(path_ + ": dataset " + name + " is not a scalar");
  return v[0];
}

bool File::has_attr(const std::string& object, const std::string& name) const {
  return H5Aexists_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

std::string File::read_attr_string(const std::string& object, const std::string& name) const {
  hid_t a = H5Aopen_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) throw InputError(path_ + ": missing attribute " + object + "@" + name);
  hid_t type = H5Aget_type(a);
  std::string out;
  herr_t st = -1;
  // One string: a damaged or foreign attribute may hold several values, or none, or numbers.
  if (attr_values(a) == 1 && H5Tget_class(type) == H5T_STRING) {
    if (H5Tis_variable_str(type) > 0) {
      char* s = nullptr;
      st = H5Aread(a, type, &s);
      if (s) out = s;
      H5free_memory(s);
    } else {
      std::vector<char> buf(H5Tget_size(type) + 1, '\0');
      st = H5Aread(a, type, buf.data());
      out = buf.data();
    }
  }
  H5Tclose(type);
  H5Aclose(a);
  if (st < 0) throw InputError(path_ + ": attribute " + object + "@" + name + " is not a string");
  return out;
}

double File::read_attr_double(const std::string& object, const std::string& name) const {
  hid_t a = H5Aopen_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) throw InputError(path_ + ": missing attribute " + object + "@" + name);
  double v = 0.0;
  const herr_t st = attr_values(a) == 1 ? H5Aread(a, H5T_NATIVE_DOUBLE, &v) : -1;
  H5Aclose(a);
  if (st < 0) throw InputError(path_ + ": attribute " + object + "@" + name + " is not a number");
  return v;
}

long File::read_attr_integer(const std::string& object, const std::string& name, long lo, long hi) const {
  const double v = read_attr_double(object, name);
  // Compared as doubles (casting an out-of-range double to an integer is undefined); hi + 1 is
  // exact for int limits and for LONG_MAX, whose double is already 2^63.
  if (!(v >= static_cast<double>(lo) && v < static_cast<double>(hi) + 1.0) || v != std::floor(v)) {
    char got[32];
    std::snprintf(got, sizeof got, "%.17g", v);
    throw InputError(path_ + ": attribute " + object + "@" + name + " must be an integer in [" + std::to_string(lo) +
                     ", " + std::to_string(hi) + "], got " + got);
  }
  return static_cast<long>(v);
}

Table::Table(File& f, const std::string& name, std::size_t cols, const std::string& units,
             const std::string& description, std::size_t chunk_rows)
    : cols_(cols) {
  f.ensure_group(parent_of(name));
  hsize_t dims[2] = {0, cols}, maxdims[2] = {H5S_UNLIMITED, cols}, chunk[2] = {chunk_rows, cols};
  hid_t space = H5Screate_simple(2, dims, maxdims);
  hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(plist, 2, chunk);
  dset_ = H5Dcreate2(f.id(), name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, plist, H5P_DEFAULT);
  H5Pclose(plist);
  H5Sclose(space);
  check(dset_, "create table " + name);
  f.attr(name, "units", units);
  f.attr(name, "description", description);
}

Table::Table(Table&& o) noexcept : dset_(o.dset_), cols_(o.cols_), rows_(o.rows_) { o.dset_ = -1; }

Table::~Table() {
  if (dset_ >= 0) H5Dclose(dset_);
}

void Table::append(const double* row) {
  hsize_t newdims[2] = {rows_ + 1, cols_};
  check(H5Dset_extent(dset_, newdims), "extend table");
  hid_t fspace = H5Dget_space(dset_);
  hsize_t start[2] = {rows_, 0}, count[2] = {1, cols_};
  H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, count, nullptr);
  hid_t mspace = H5Screate_simple(2, count, nullptr);
  check(H5Dwrite(dset_, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, row), "append row");
  H5Sclose(mspace);
  H5Sclose(fspace);
  ++rows_;
}

}  // namespace granwave::h5
