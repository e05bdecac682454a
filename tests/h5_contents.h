#pragma once
// Bit-for-bit comparison of HDF5 files for tests: every dataset's raw data and every attribute's
// raw value, keyed by path ("/probes/time", "/probes/time@units").
#include <gtest/gtest.h>
#include <hdf5.h>
#include <hdf5_hl.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace granwave::test {

namespace detail {
struct Contents {
  std::map<std::string, std::string> items;
  std::set<std::string> skip;  // root attributes left out
  std::string object;          // being visited
};

/// Variable-length strings are read as their characters (raw, they are pointers).
inline std::string vl_strings(hid_t t, hid_t space, bool attribute, hid_t id) {
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<char*> p(static_cast<std::size_t>(std::max<hssize_t>(n, 0)), nullptr);
  if (n > 0) attribute ? H5Aread(id, t, p.data()) : H5Dread(id, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data());
  std::string out;
  for (char* s : p) out += (s ? std::string(s) : std::string()) + '\0';
  if (n > 0) H5Dvlen_reclaim(t, space, H5P_DEFAULT, p.data());
  return out;
}

/// The dimension scales of each dimension of a dataset, by name (its DIMENSION_LIST attribute
/// holds file addresses, and raw, pointers to them).
inline std::string dimension_scales(hid_t dataset) {
  const hid_t space = H5Dget_space(dataset);
  const int rank = H5Sget_simple_extent_ndims(space);
  H5Sclose(space);
  std::string out;
  for (int k = 0; k < rank; ++k) {
    H5DSiterate_scales(
        dataset, static_cast<unsigned>(k), nullptr,
        [](hid_t, unsigned, hid_t scale, void* o) -> herr_t {
          char name[1024] = {};
          H5Iget_name(scale, name, sizeof name);
          *static_cast<std::string*>(o) += std::string(name) + ' ';
          return 0;
        },
        &out);
    out += ';';
  }
  return out;
}

inline herr_t add_attribute(hid_t loc, const char* name, const H5A_info_t*, void* data) {
  auto* c = static_cast<Contents*>(data);
  if (c->object == "/" && c->skip.count(name)) return 0;
  // A scale's REFERENCE_LIST is the inverse of its datasets' DIMENSION_LIST, compared by name there.
  if (std::string(name) == "REFERENCE_LIST") return 0;
  if (std::string(name) == "DIMENSION_LIST") {
    c->items[c->object + "@" + name] = dimension_scales(loc);
    return 0;
  }
  const hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  const hid_t t = H5Aget_type(a), s = H5Aget_space(a);
  std::string buf(H5Aget_storage_size(a), '\0');
  if (H5Tis_variable_str(t) > 0)
    buf = vl_strings(t, s, true, a);
  else
    H5Aread(a, t, buf.data());
  c->items[c->object + "@" + name] = buf;
  H5Sclose(s);
  H5Tclose(t);
  H5Aclose(a);
  return 0;
}

inline herr_t add_object(hid_t root, const char* name, const H5O_info_t* info, void* data) {
  auto* c = static_cast<Contents*>(data);
  c->object = std::string(name) == "." ? "/" : "/" + std::string(name);
  const hid_t o = H5Oopen(root, name, H5P_DEFAULT);
  H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_INC, nullptr, add_attribute, data);
  if (info->type == H5O_TYPE_DATASET) {
    const hid_t t = H5Dget_type(o), s = H5Dget_space(o);
    const hssize_t n = H5Sget_simple_extent_npoints(s);
    std::string buf(static_cast<std::size_t>(n) * H5Tget_size(t), '\0');
    if (H5Tis_variable_str(t) > 0)
      buf = vl_strings(t, s, false, o);
    else if (n > 0)
      H5Dread(o, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
    c->items[c->object] = buf;
    H5Sclose(s);
    H5Tclose(t);
  }
  H5Oclose(o);
  return 0;
}
}  // namespace detail

/// The file's objects and attributes as bytes, without the root attributes in `skip`; empty if
/// it cannot be read.
inline std::map<std::string, std::string> h5_contents(const std::string& path, const std::set<std::string>& skip) {
  detail::Contents c;
  c.skip = skip;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return {};
  H5Ovisit(f, H5_INDEX_NAME, H5_ITER_INC, detail::add_object, &c);
  H5Fclose(f);
  return c.items;
}

/// Compares two files object by object; the first difference is the message. The provenance
/// that names how the file was made is left out: the root attributes `command` (the command
/// line), `source` (the path of the file it was made from) and `static_solve_s` (a wall time).
inline ::testing::AssertionResult same_bits(const std::string& a, const std::string& b,
                                            const std::set<std::string>& skip = {"command", "source",
                                                                                 "static_solve_s"}) {
  const auto ca = h5_contents(a, skip), cb = h5_contents(b, skip);
  if (ca.empty()) return ::testing::AssertionFailure() << a << " is empty or unreadable";
  for (const auto& [k, v] : ca) {
    const auto it = cb.find(k);
    if (it == cb.end()) return ::testing::AssertionFailure() << k << " missing in " << b;
    if (it->second != v) return ::testing::AssertionFailure() << k << " differs between " << a << " and " << b;
  }
  for (const auto& [k, v] : cb)
    if (!ca.count(k)) return ::testing::AssertionFailure() << k << " only in " << b;
  return ::testing::AssertionSuccess() << ca.size() << " objects and attributes equal";
}

}  // namespace granwave::test
