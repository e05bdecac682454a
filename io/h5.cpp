#include "io/h5.h"

#include <hdf5_hl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "io/folder_lock.h"
#include "io/result_set.h"
#include "io/text_file.h"
#include "core/errors.h"

namespace granwave::h5 {

namespace {
struct Silence {
  Silence() {
    // After a failed write (full disk) H5Fclose fails and leaves the file half closed; HDF5's own
    // shutdown at exit then crashes closing it again (1.10). Every file is closed explicitly
    // (File's destructor, commit), so that shutdown has nothing left to do: skip it.
    H5dont_atexit();
    // HDF5 prints its own error stack; the exceptions carry the cause instead (hdf5_cause).
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
};
const Silence silence_once;

// The cause HDF5 recorded for the last failure: the system's message when a system call failed
// (e.g. "No space left on device"), else the innermost HDF5 description.
std::string hdf5_cause() {
  std::vector<std::string> descs;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
        if (e->desc) static_cast<std::vector<std::string>*>(out)->push_back(e->desc);
        return 0;
      },
      &descs);
  H5Eclear2(H5E_DEFAULT);
  for (const auto& d : descs) {
    const auto at = d.find("error message = '");
    if (at == std::string::npos) continue;
    const auto start = at + 17, end = d.find('\'', start);
    return d.substr(start, end == std::string::npos ? std::string::npos : end - start);
  }
  return descs.empty() ? std::string("unknown HDF5 error") : descs.front();
}

// Every call on the write path goes through here: a failure is an I/O error naming the file.
void check(long long status, const std::string& path, const std::string& what) {
  if (status < 0) throw IoError(path + ": cannot " + what + ": " + hdf5_cause());
}

// The type of every string granwave writes: variable-length UTF-8, which h5py reads as str (a
// fixed-length ASCII string is bytes to it). Readers take either (read_attr_string, read_strings).
hid_t utf8_string_type(const std::string& path, const std::string& what) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  check(type, path, "create string type of " + what);
  if (H5Tset_size(type, H5T_VARIABLE) < 0 || H5Tset_cset(type, H5T_CSET_UTF8) < 0) {
    H5Tclose(type);
    check(-1, path, "make the string type of " + what + " variable-length UTF-8");
  }
  return type;
}

// Fletcher32 checksums on every dataset with data (a damaged file is refused on read, not
// analysed); they need chunked layout. Chunks of at most 1 MiB (2^17 doubles),
// whole rows where possible. HDF5 filters no variable-length data: strings are contiguous,
// without a checksum.
hid_t checksummed_layout(const std::vector<hsize_t>& dims, hid_t type, const std::string& path,
                         const std::string& name) {
  const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  check(plist, path, "create properties of " + name);
  if (dims.empty() || std::find(dims.begin(), dims.end(), hsize_t{0}) != dims.end()) return plist;  // no data to protect
  if (H5Tis_variable_str(type) > 0) return plist;
  const std::size_t elem = H5Tget_size(type);
  // Whole trailing dimensions (rows, fields) first, within the budget.
  hsize_t budget = std::max<hsize_t>(1, (hsize_t{1} << 20) / std::max<std::size_t>(elem, 1));
  std::vector<hsize_t> chunk(dims.size());
  for (std::size_t k = dims.size(); k-- > 0;) {
    chunk[k] = std::min(dims[k], budget);
    budget = std::max<hsize_t>(1, budget / chunk[k]);
  }
  check(H5Pset_chunk(plist, static_cast<int>(chunk.size()), chunk.data()), path, "set chunks of " + name);
  check(H5Pset_fletcher32(plist), path, "enable checksums of " + name);
  return plist;
}

/// Closes an HDF5 identifier when it goes out of scope, so a failure midway leaks nothing that
/// would keep the file open (and make its close, or HDF5's own shutdown, fail).
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0 && close_(id_) < 0) H5Eclear2(H5E_DEFAULT);
  }
  operator hid_t() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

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
bool stored_fully(hid_t d, hssize_t n) {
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
  return n >= 0 && size > 0 && (compressed || H5Dget_storage_size(d) / size >= static_cast<hsize_t>(n));
}

void check_stored(hid_t d, hid_t space, const std::string& name, const std::string& path) {
  const hssize_t n = space < 0 ? -1 : H5Sget_simple_extent_npoints(space);
  if (!stored_fully(d, n)) {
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
  if (st < 0) throw InputError(path + ": cannot read dataset " + name + " (damaged?): " + hdf5_cause());
  return v;
}
}  // namespace

File File::open(const std::string& path) {
  {
    const std::string dir = std::filesystem::path(path).parent_path().string();
    io::settle_folder(dir.empty() ? "." : dir);
  }
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path + ": not an HDF5 file");
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw InputError(path + ": cannot open HDF5 file");
  return File(id, path, "");
}

File File::create(const std::string& path) {
  const std::string tmp = io::temporary_name(path);
  hid_t id = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) throw IoError(tmp + ": cannot create file: " + hdf5_cause() + " (is the folder writable?)");
  return File(id, path, tmp);
}

File::File(File&& o) noexcept : id_(o.id_), path_(std::move(o.path_)), tmp_(std::move(o.tmp_)) { o.id_ = -1; }

File::~File() {
  if (id_ >= 0 && H5Fclose(id_) < 0) H5Eclear2(H5E_DEFAULT);  // unwinding: the first error was reported
  if (!tmp_.empty()) std::remove(tmp_.c_str());
}

void File::commit(const std::string& final_path) {
  if (tmp_.empty()) return;
  const std::string dest = final_path.empty() ? path_ : final_path;
  check(H5Fflush(id_, H5F_SCOPE_GLOBAL), tmp_, "flush");
  const herr_t closed = H5Fclose(id_);
  id_ = -1;
  check(closed, tmp_, "close");
  // Only now, with every byte on disk, may the new file replace an earlier one of that name.
  io::commit_file(tmp_, dest);
  tmp_.clear();
}

void File::flush() { check(H5Fflush(id_, H5F_SCOPE_GLOBAL), tmp_.empty() ? path_ : tmp_, "flush"); }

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
  Handle g(H5Gcreate2(id_, group.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  check(g, where(), "create group " + group);
}

void File::write_raw(const std::string& name, hid_t type, const void* data, const std::vector<hsize_t>& dims,
                     const std::string& unit, const std::string& description) {
  ensure_group(parent_of(name));
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  check(space, where(), "create dataspace of " + name);
  Handle plist(checksummed_layout(dims, type, where(), name), H5Pclose);
  Handle d(H5Dcreate2(id_, name.c_str(), type, space, H5P_DEFAULT, plist, H5P_DEFAULT), H5Dclose);
  check(d, where(), "create dataset " + name);
  if (std::find(dims.begin(), dims.end(), hsize_t{0}) == dims.end())
    check(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), where(), "write dataset " + name);
  attr(name, "unit", unit);
  attr(name, "description", description);
}

void File::write(const std::string& name, const std::vector<double>& v, const std::string& units,
                 const std::string& description) {
  write_raw(name, H5T_NATIVE_DOUBLE, v.data(), {v.size()}, units, description);
}
void File::write(const std::string& name, const std::vector<int>& v, const std::string& units,
                 const std::string& description) {
  write_raw(name, H5T_NATIVE_INT, v.data(), {v.size()}, units, description);
}
void File::write(const std::string& name, const std::vector<std::int64_t>& v, const std::string& units,
                 const std::string& description) {
  write_raw(name, H5T_NATIVE_INT64, v.data(), {v.size()}, units, description);
}
void File::write(const std::string& name, const std::vector<std::uint8_t>& v, const std::string& units,
                 const std::string& description) {
  write_raw(name, H5T_NATIVE_UINT8, v.data(), {v.size()}, units, description);
}
void File::write_matrix(const std::string& name, const std::vector<double>& v, std::size_t rows, std::size_t cols,
                        const std::string& units, const std::string& description) {
  write_raw(name, H5T_NATIVE_DOUBLE, v.data(), {rows, cols}, units, description);
}
namespace {
// The dimensions of `shape`, which must hold `values` values.
std::vector<hsize_t> array_dims(const std::string& name, std::size_t values, const std::vector<std::size_t>& shape) {
  std::size_t n = 1;
  for (auto d : shape) n *= d;
  if (n != values)
    throw std::logic_error("h5::File::write_array " + name + ": " + std::to_string(values) + " values for its shape");
  return {shape.begin(), shape.end()};
}
}  // namespace

void File::write_array(const std::string& name, const std::vector<double>& v, const std::vector<std::size_t>& shape,
                       const std::string& unit, const std::string& description) {
  write_raw(name, H5T_NATIVE_DOUBLE, v.data(), array_dims(name, v.size(), shape), unit, description);
}

void File::write_array(const std::string& name, const std::vector<int>& v, const std::vector<std::size_t>& shape,
                       const std::string& unit, const std::string& description) {
  write_raw(name, H5T_NATIVE_INT, v.data(), array_dims(name, v.size(), shape), unit, description);
}
// Variable-length UTF-8 strings, as h5py writes a list of str (contiguous: HDF5 filters no
// variable-length data, so they carry no checksum).
void File::write_strings(const std::string& name, const std::vector<std::string>& v, const std::string& description) {
  Handle type(utf8_string_type(where(), name), H5Tclose);
  std::vector<const char*> ptr;
  for (const std::string& x : v) ptr.push_back(x.c_str());
  write_raw(name, type, ptr.data(), {v.size()}, "1", description);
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
    H5Tset_cset(mem, H5Tget_cset(type));  // HDF5 converts no character set into another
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
    H5Tset_cset(mem, H5Tget_cset(type));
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


// A scalar dataspace cannot be chunked, so these few values carry no checksum.
void File::write_scalar(const std::string& name, double v, const std::string& units, const std::string& description) {
  ensure_group(parent_of(name));
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  check(space, where(), "create dataspace of " + name);
  Handle d(H5Dcreate2(id_, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  check(d, where(), "create dataset " + name);
  check(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v), where(), "write dataset " + name);
  attr(name, "unit", units);
  attr(name, "description", description);
}

void File::write_attr(const std::string& object, const std::string& name, hid_t type, const void* value) {
  const std::string what = "attribute " + object + "@" + name;
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  check(space, where(), "create dataspace of " + what);
  const htri_t had = H5Aexists_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT);
  check(had, where(), "look up " + what);
  if (had > 0) check(H5Adelete_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT), where(), "replace " + what);
  Handle a(H5Acreate_by_name(id_, object.c_str(), name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose);
  check(a, where(), "create " + what);
  check(H5Awrite(a, type, value), where(), "write " + what);
}

void File::attr(const std::string& object, const std::string& name, const std::string& value) {
  Handle type(utf8_string_type(where(), "attribute " + object + "@" + name), H5Tclose);
  const char* text = value.c_str();
  write_attr(object, name, type, &text);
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
std::vector<std::int64_t> File::read_int64s(const std::string& name) const {
  return read_any<std::int64_t>(id_, name, H5T_NATIVE_INT64, path_);
}

void File::require_no_zero_chunk(const std::string& name, const std::vector<double>& v) const {
  Handle d(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (d < 0) throw InputError(path_ + ": missing dataset " + name);
  Handle dcpl(H5Dget_create_plist(d), H5Pclose);
  std::size_t chunk = v.size();  // a contiguous dataset: one piece
  if (dcpl >= 0 && H5Pget_layout(dcpl) == H5D_CHUNKED) {
    hsize_t dims[H5S_MAX_RANK];
    const int rank = H5Pget_chunk(dcpl, H5S_MAX_RANK, dims);
    if (rank > 0) {
      chunk = 1;
      for (int k = 0; k < rank; ++k) chunk *= static_cast<std::size_t>(dims[k]);
    }
  }
  chunk = std::max<std::size_t>(chunk, 1);
  for (std::size_t start = 0; start < v.size(); start += chunk) {
    const std::size_t end = std::min(v.size(), start + chunk);
    if (end - start < 2) continue;  // one zero value may be real (a grain at x = 0)
    if (std::all_of(v.begin() + long(start), v.begin() + long(end), [](double x) { return x == 0.0; }))
      throw InputError(path_ + ": dataset " + name + ": values " + std::to_string(start) + ".." + std::to_string(end - 1) +
                       (end - start == v.size() ? " (all of them)" : " (one whole chunk)") +
                       " are zero, which they cannot be (damaged file: a chunk zeroed with its checksum)");
  }
}

std::vector<std::string> File::dataset_names() const {
  std::vector<std::string> names;
  H5Lvisit(
      id_, H5_INDEX_NAME, H5_ITER_INC,
      [](hid_t group, const char* name, const H5L_info_t* link, void* out) -> herr_t {
        if (link->type != H5L_TYPE_HARD) return 0;
        H5O_info_t info;
        if (H5Oget_info_by_name2(group, name, &info, H5O_INFO_BASIC, H5P_DEFAULT) >= 0 && info.type == H5O_TYPE_DATASET)
          static_cast<std::vector<std::string>*>(out)->push_back(std::string("/") + name);
        return 0;
      },
      &names);
  H5Eclear2(H5E_DEFAULT);
  return names;
}

void File::attach_scale(const std::string& scale, const std::vector<std::string>& datasets, unsigned dim) {
  Handle sc(H5Dopen2(id_, scale.c_str(), H5P_DEFAULT), H5Dclose);
  check(sc, where(), "open dimension scale " + scale);
  const std::string label = scale.substr(scale.find_last_of('/') + 1);
  check(H5DSset_scale(sc, label.c_str()), where(), "make " + scale + " a dimension scale");
  const std::vector<std::size_t> along = shape(scale);
  if (along.size() != 1) throw std::logic_error("h5::File::attach_scale: " + scale + " is not 1D");
  for (const std::string& name : datasets) {
    const std::vector<std::size_t> s = shape(name);
    if (dim >= s.size() || s[dim] != along[0])
      throw std::logic_error("h5::File::attach_scale: dimension " + std::to_string(dim) + " of " + name +
                             " does not run along " + scale);
    Handle d(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose);
    check(d, where(), "open dataset " + name);
    check(H5DSattach_scale(d, sc, dim), where(), "attach " + scale + " to dimension " + std::to_string(dim) + " of " + name);
  }
}

std::vector<std::string> File::dimension_scales(const std::string& name) const {
  const std::size_t rank = shape(name).size();
  Handle d(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose);
  std::vector<std::string> out(rank);
  if (d >= 0 && rank == 1 && H5DSis_scale(d) > 0) out[0] = name.substr(name.find_last_of('/') + 1);  // itself
  for (unsigned k = 0; k < rank; ++k) {
    if (d < 0 || H5DSget_num_scales(d, k) <= 0) continue;
    H5DSiterate_scales(
        d, k, nullptr,
        [](hid_t, unsigned, hid_t scale, void* o) -> herr_t {
          char path[1024] = {};
          H5Iget_name(scale, path, sizeof path);
          const std::string p = path;
          *static_cast<std::string*>(o) = p.substr(p.find_last_of('/') + 1);
          return 1;  // the first scale
        },
        &out[k]);
  }
  H5Eclear2(H5E_DEFAULT);
  return out;
}

std::size_t File::verify_all_datasets() const {
  const std::vector<std::string> names = dataset_names();
  for (const std::string& name : names) {
    Handle d(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose);
    if (d < 0) throw InputError(path_ + ": cannot open dataset " + name + " (damaged?): " + hdf5_cause());
    Handle space(H5Dget_space(d), H5Sclose);
    Handle type(H5Dget_type(d), H5Tclose);
    if (space < 0 || type < 0) throw InputError(path_ + ": cannot read dataset " + name + " (damaged?): " + hdf5_cause());
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    if (n <= 0) continue;
    if (H5Tis_variable_str(type) > 0) {
      read_strings(name);  // the same read, with the strings reclaimed
      continue;
    }
    if (!stored_fully(d, n))
      throw InputError(path_ + ": dataset " + name + " claims " + std::to_string(n) +
                       " values but the file does not hold them (damaged or truncated file)");
    // Slabs of whole rows of the first dimension, at most ~16 MB each: a large snapshot series is
    // not held in memory at once.
    const int rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 1)), 1);
    if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    const std::size_t elem = H5Tget_size(type);
    std::size_t row_bytes = elem;
    for (std::size_t k = 1; k < dims.size(); ++k) row_bytes *= static_cast<std::size_t>(dims[k]);
    const hsize_t rows_per = std::max<hsize_t>(1, (16u << 20) / std::max<std::size_t>(row_bytes, 1));
    std::vector<unsigned char> buf;
    for (hsize_t r = 0; r < dims[0]; r += rows_per) {
      std::vector<hsize_t> start(dims.size(), 0), count(dims);
      start[0] = r;
      count[0] = std::min(rows_per, dims[0] - r);
      buf.resize(static_cast<std::size_t>(count[0]) * row_bytes);
      herr_t st = 0;
      if (rank > 0) {
        Handle fs(H5Scopy(space), H5Sclose);
        Handle ms(H5Screate_simple(rank, count.data(), nullptr), H5Sclose);
        st = H5Sselect_hyperslab(fs, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
        if (st >= 0) st = H5Dread(d, type, ms, fs, H5P_DEFAULT, buf.data());
      } else {
        st = H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
      }
      if (st < 0)
        throw InputError(path_ + ": cannot read dataset " + name + " (damaged? its checksum or storage is wrong): " +
                         hdf5_cause());
    }
  }
  return names.size();
}

std::vector<std::size_t> File::shape(const std::string& name) const {
  if (!exists(name)) throw InputError(path_ + ": missing dataset " + name);
  Handle d(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (d < 0) throw InputError(path_ + ": " + name + " is not a dataset");
  Handle s(H5Dget_space(d), H5Sclose);
  const int rank = s < 0 ? -1 : H5Sget_simple_extent_ndims(s);
  if (rank < 0) throw InputError(path_ + ": cannot read the shape of " + name);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(s, dims.data(), nullptr);
  return {dims.begin(), dims.end()};
}

std::string File::type_class(const std::string& name) const {
  if (!exists(name)) throw InputError(path_ + ": missing dataset " + name);
  Handle d(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (d < 0) throw InputError(path_ + ": " + name + " is not a dataset");
  Handle t(H5Dget_type(d), H5Tclose);
  switch (H5Tget_class(t)) {
    case H5T_INTEGER:
      return "integer";
    case H5T_FLOAT:
      return "float";
    case H5T_STRING:
      return "string";
    default:
      return "other";
  }
}

void File::read_row(const std::string& name, std::size_t k, std::vector<double>& out) const {
  const auto dims = shape(name);
  if (dims.empty() || k >= dims[0])
    throw InputError(path_ + ": row " + std::to_string(k) + " of " + name + " requested but it has " +
                     std::to_string(dims.empty() ? 0 : dims[0]));
  std::size_t per_row = 1;
  for (std::size_t i = 1; i < dims.size(); ++i) per_row *= dims[i];
  Handle d(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose);
  {
    // A damaged header can claim rows of any length: the file must store at least one of them
    // before memory is allocated for it.
    Handle type(H5Dget_type(d), H5Tclose);
    const std::size_t size = type < 0 ? 0 : H5Tget_size(type);
    if (size == 0 || H5Dget_storage_size(d) / size < per_row)
      throw InputError(path_ + ": dataset " + name + " claims rows of " + std::to_string(per_row) +
                       " values but the file does not hold them (damaged or truncated file)");
  }
  out.resize(per_row);
  Handle fspace(H5Dget_space(d), H5Sclose);
  std::vector<hsize_t> start(dims.size(), 0), count(dims.begin(), dims.end());
  start[0] = k;
  count[0] = 1;
  herr_t st = H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle mspace(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
  if (st >= 0 && per_row > 0) st = H5Dread(d, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, out.data());
  if (st < 0) throw InputError(path_ + ": cannot read row " + std::to_string(k) + " of " + name + " (damaged?): " + hdf5_cause());
}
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

Table::Table(File& f, const std::string& name, std::size_t cols, const std::string& unit,
             const std::string& description, std::size_t chunk_rows)
    : Table(f, name, std::vector<std::size_t>{cols}, Type::f64, unit, description, chunk_rows) {}

Table::Table(File& f, const std::string& name, const std::vector<std::size_t>& row_shape, Type type,
             const std::string& unit, const std::string& description, std::size_t chunk_rows)
    : file_(f.where()), name_(name), type_(type), row_shape_(row_shape) {
  f.ensure_group(parent_of(name));
  cols_ = 1;
  for (auto d : row_shape) cols_ *= d;
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{chunk_rows};
  for (auto d : row_shape) dims.push_back(d), maxdims.push_back(d), chunk.push_back(d);
  const int rank = static_cast<int>(dims.size());
  Handle space(H5Screate_simple(rank, dims.data(), maxdims.data()), H5Sclose);
  check(space, file_, "create dataspace of " + name);
  Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  check(plist, file_, "create properties of " + name);
  check(H5Pset_chunk(plist, rank, chunk.data()), file_, "set chunks of " + name);
  check(H5Pset_fletcher32(plist), file_, "enable checksums of " + name);
  dset_ = H5Dcreate2(f.id(), name.c_str(), type == Type::f64 ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64, space, H5P_DEFAULT,
                     plist, H5P_DEFAULT);
  check(dset_, file_, "create table " + name);
  f.attr(name, "unit", unit);
  f.attr(name, "description", description);
}

Table::Table(Table&& o) noexcept
    : file_(std::move(o.file_)),
      name_(std::move(o.name_)),
      type_(o.type_),
      row_shape_(std::move(o.row_shape_)),
      dset_(o.dset_),
      cols_(o.cols_),
      rows_(o.rows_) {
  o.dset_ = -1;
}

Table::~Table() {
  if (dset_ >= 0 && H5Dclose(dset_) < 0) H5Eclear2(H5E_DEFAULT);  // unwinding: the first error was reported
}

void Table::append(const double* row) { append_rows(row, 1); }
void Table::append(const std::int64_t* row) { append_rows(row, 1); }

void Table::append_rows(const double* rows, std::size_t n) {
  if (type_ != Type::f64) throw std::logic_error("h5::Table " + name_ + ": doubles appended to an integer table");
  append_raw(rows, n, H5T_NATIVE_DOUBLE);
}
void Table::append_rows(const std::int64_t* rows, std::size_t n) {
  if (type_ != Type::i64) throw std::logic_error("h5::Table " + name_ + ": integers appended to a float table");
  append_raw(rows, n, H5T_NATIVE_INT64);
}

void Table::append_raw(const void* rows, std::size_t n, hid_t mem_type) {
  if (n == 0) return;
  std::vector<hsize_t> newdims{rows_ + n}, start{rows_}, count{n};
  for (auto d : row_shape_) newdims.push_back(d), start.push_back(0), count.push_back(d);
  check(H5Dset_extent(dset_, newdims.data()), file_, "extend table " + name_);
  Handle fspace(H5Dget_space(dset_), H5Sclose);
  check(fspace, file_, "get dataspace of " + name_);
  check(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr), file_,
        "select rows of " + name_);
  Handle mspace(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
  check(mspace, file_, "create dataspace of " + name_);
  check(H5Dwrite(dset_, mem_type, mspace, fspace, H5P_DEFAULT, rows), file_, "append to table " + name_);
  rows_ += n;
}

}  // namespace granwave::h5
