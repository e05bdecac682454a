#pragma once
/// A thin RAII layer over the HDF5 C API: every dataset carries `unit` (H5MD's name) and
/// `description` (DESIGN §5), and a file is written under a temporary name and renamed when complete.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace granwave::h5 {

/// An HDF5 file. Writers create a temporary file (io::temporary_name) and `commit()` renames it to its final name; a
/// writer destroyed without commit removes the temporary file, so no half-written file looks
/// complete and an earlier file of the final name survives any failure. Every dataset with data
/// is chunked with a Fletcher32 checksum (a damaged file fails to read, InputError naming it),
/// except strings: HDF5 filters no variable-length data.
/// Write failures throw IoError naming the file and the cause (e.g. "No space left on device").
class File {
 public:
  /// Opens for reading; throws InputError naming the file if it is not a readable HDF5 file.
  /// A result set whose commit was cut short in its folder is completed first (io::settle_folder).
  static File open(const std::string& path);
  /// Creates its temporary file for writing.
  static File create(const std::string& path);
  File(File&& o) noexcept;
  File& operator=(File&&) = delete;
  File(const File&) = delete;
  ~File();

  hid_t id() const { return id_; }
  const std::string& path() const { return path_; }
  /// The file on disk now: the temporary file of a writer, else path().
  const std::string& where() const { return tmp_.empty() ? path_ : tmp_; }
  /// Flushes, closes and renames the temporary file to `final_path` (default: the path given to
  /// create). Until this returns, a file already at the final name is untouched.
  void commit(const std::string& final_path = "");
  /// Flushes what was written so far to disk (an interrupted run keeps it).
  void flush();

  /// Creates the group (and its parents) if missing.
  void ensure_group(const std::string& group);
  bool exists(const std::string& object) const;

  void write(const std::string& name, const std::vector<double>& v, const std::string& units,
             const std::string& description);
  void write(const std::string& name, const std::vector<int>& v, const std::string& units,
             const std::string& description);
  void write(const std::string& name, const std::vector<std::int64_t>& v, const std::string& units,
             const std::string& description);
  void write(const std::string& name, const std::vector<std::uint8_t>& v, const std::string& units,
             const std::string& description);
  /// A row-major 2D dataset of rows × cols doubles.
  void write_matrix(const std::string& name, const std::vector<double>& v, std::size_t rows, std::size_t cols,
                    const std::string& units, const std::string& description);
  /// A row-major dataset of doubles of any rank (`shape`, slowest first).
  void write_array(const std::string& name, const std::vector<double>& v, const std::vector<std::size_t>& shape,
                   const std::string& unit, const std::string& description);
  void write_array(const std::string& name, const std::vector<int>& v, const std::vector<std::size_t>& shape,
                   const std::string& unit, const std::string& description);
  /// A 1D dataset of variable-length UTF-8 strings (unit "1"), as h5py writes a list of str.
  void write_strings(const std::string& name, const std::vector<std::string>& v, const std::string& description);
  /// A 1D dataset of strings, variable- or fixed-length (granwave's earlier files, other tools' files).
  std::vector<std::string> read_strings(const std::string& name) const;
  void write_scalar(const std::string& name, double v, const std::string& units, const std::string& description);

  /// Attributes on an object ("/" for the root); a string is variable-length UTF-8 (h5py: str).
  void attr(const std::string& object, const std::string& name, const std::string& value);
  void attr(const std::string& object, const std::string& name, double value);
  void attr(const std::string& object, const std::string& name, long value);

  std::vector<double> read_doubles(const std::string& name) const;
  std::vector<int> read_ints(const std::string& name) const;
  std::vector<std::int64_t> read_int64s(const std::string& name) const;
  /// The dimensions of a dataset, slowest first (empty for a scalar); InputError if missing.
  std::vector<std::size_t> shape(const std::string& name) const;
  /// "integer", "float", "string" or "other": the class of the dataset's stored type.
  std::string type_class(const std::string& name) const;
  /// Row `k` of the first dimension alone (all further dimensions, row-major) into `out`.
  void read_row(const std::string& name, std::size_t k, std::vector<double>& out) const;
  std::vector<std::uint8_t> read_bytes(const std::string& name) const;
  double read_scalar(const std::string& name) const;
  std::string read_attr_string(const std::string& object, const std::string& name) const;
  double read_attr_double(const std::string& object, const std::string& name) const;
  /// An integer stored as any number; InputError unless it is one in [lo, hi].
  long read_attr_integer(const std::string& object, const std::string& name, long lo, long hi) const;
  bool has_attr(const std::string& object, const std::string& name) const;

  /// Makes the 1D dataset `scale` an HDF5 dimension scale named after it (as netCDF-4, h5netcdf and
  /// xarray read a coordinate) and attaches it to dimension `dim` of each of `datasets`, which must
  /// have the scale's length there (std::logic_error otherwise).
  void attach_scale(const std::string& scale, const std::vector<std::string>& datasets, unsigned dim = 0);
  /// Every dataset of the file, by full name in name order ("/box", "/events/kind", ...).
  std::vector<std::string> dataset_names() const;
  /// Per dimension of dataset `name`, the name of its (first) dimension scale; empty where none.
  /// A scale is its own: "time" for /probes/time.
  std::vector<std::string> dimension_scales(const std::string& name) const;

  /// InputError naming the file and dataset `name` if a whole chunk of `v` (its values, read
  /// already) with at least two values is zero. For data that cannot be zero there (positions,
  /// radii, masses, contact forces): a chunk zeroed with its Fletcher32 checksum passes HDF5's check.
  void require_no_zero_chunk(const std::string& name, const std::vector<double>& v) const;
  /// Reads every dataset of the file once, so each chunk's checksum is verified; InputError naming
  /// the file and the first dataset that cannot be read. Returns how many datasets were read.
  std::size_t verify_all_datasets() const;

 private:
  File(hid_t id, std::string path, std::string tmp) : id_(id), path_(std::move(path)), tmp_(std::move(tmp)) {}
  void write_attr(const std::string& object, const std::string& name, hid_t type, const void* value);
  void write_raw(const std::string& name, hid_t type, const void* data, const std::vector<hsize_t>& dims,
                 const std::string& unit, const std::string& description);
  hid_t id_ = -1;
  std::string path_;
  std::string tmp_;  // non-empty for a writer not yet committed
};

/// An extendible, chunked table: rows of a fixed shape appended over time (a time series).
class Table {
 public:
  enum class Type { f64, i64 };
  /// Rows of `cols` doubles: a T × cols dataset.
  Table(File& f, const std::string& name, std::size_t cols, const std::string& units,
        const std::string& description, std::size_t chunk_rows = 256);
  /// Rows of shape `row_shape` (empty: one value per row, a 1D dataset of T values).
  Table(File& f, const std::string& name, const std::vector<std::size_t>& row_shape, Type type,
        const std::string& unit, const std::string& description, std::size_t chunk_rows = 256);
  Table(Table&& o) noexcept;
  Table(const Table&) = delete;
  ~Table();
  /// Appends one row of `cols()` values.
  void append(const double* row);
  void append(const std::int64_t* row);
  void append(const std::vector<double>& row) { append(row.data()); }
  /// Appends `n` rows at once (row-major, n × cols values).
  void append_rows(const double* rows, std::size_t n);
  void append_rows(const std::int64_t* rows, std::size_t n);
  std::size_t rows() const { return rows_; }
  /// Values per row.
  std::size_t cols() const { return cols_; }
  Type type() const { return type_; }
  /// The shape of one row (empty: one value).
  const std::vector<std::size_t>& row_shape() const { return row_shape_; }
  const std::string& name() const { return name_; }

 private:
  void append_raw(const void* rows, std::size_t n, hid_t mem_type);
  std::string file_, name_;  // for messages
  Type type_ = Type::f64;
  std::vector<std::size_t> row_shape_;
  hid_t dset_ = -1;
  std::size_t cols_ = 0, rows_ = 0;
};

}  // namespace granwave::h5
