#include "granjam/io/packing_file.hpp"

#include <fstream>

#include "granjam/io/atomic_file.hpp"
#include "granjam/io/checksum.hpp"
#include "granjam/io/text_tokens.hpp"

#include <hdf5.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <sys/stat.h>
#include <tuple>
#include <type_traits>
#include <utility>

#include <fmt/format.h>

#include "granjam/dynamics/engine.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::io {
namespace {

// ---------------------------------------------------------------------------------------------
// HDF5 handles

/// Owns an HDF5 identifier and closes it with the matching H5?close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), closer_(o.closer_) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      closer_ = o.closer_;
    }
    return *this;
  }
  ~Handle() { reset(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Closes now; returns false when the close failed (for a file: data not written).
  bool close() {
    if (id_ < 0) return true;
    const herr_t rc = closer_(id_);
    id_ = H5I_INVALID_HID;
    return rc >= 0;
  }

 private:
  void reset() {
    if (id_ >= 0) (void)closer_(id_);
    id_ = H5I_INVALID_HID;
  }
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

/// The root attribute holding the content checksum (packing_checksum).
constexpr const char* kChecksumAttribute = "content_checksum";

/// Metadata names the writer ignores: dim is always D, the checksum is always computed.
bool reserved_name(const std::string& name) { return name == "dim" || name == kChecksumAttribute; }

/// One-line errors: HDF5 must not print its error stack on stderr.
void silence_hdf5() { (void)H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

/// A variable-length UTF-8 string type (h5py reads its values as str).
Handle utf8_string_type() {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!t.valid() || H5Tset_size(t.get(), H5T_VARIABLE) < 0 || H5Tset_cset(t.get(), H5T_CSET_UTF8) < 0)
    return Handle();
  return t;
}

// ---------------------------------------------------------------------------------------------
// Writing

class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Creation properties without modification times, so that the same state gives the same bytes.
Handle untimed_objects(hid_t property_class) {
  Handle p(H5Pcreate(property_class), H5Pclose);
  if (!p.valid() || H5Pset_obj_track_times(p.get(), false) < 0) throw WriteError("cannot create HDF5 properties");
  return p;
}

/// Creates a dataset `name` (relative to `loc`) of the given shape and file type and writes
/// `data` (memory type `mem_type`) into it. Zero-sized shapes give empty datasets.
void write_dataset(hid_t loc, const char* name, const std::vector<hsize_t>& dims, hid_t file_type, hid_t mem_type,
                   const void* data) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  if (!space.valid()) throw WriteError(fmt::format("cannot create the dataspace of {}", name));
  Handle set(H5Dcreate2(loc, name, file_type, space.get(), H5P_DEFAULT, untimed_objects(H5P_DATASET_CREATE).get(),
                        H5P_DEFAULT),
             H5Dclose);
  if (!set.valid()) throw WriteError(fmt::format("cannot create dataset {}", name));
  hsize_t count = 1;
  for (hsize_t d : dims) count *= d;
  if (count > 0 && H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw WriteError(fmt::format("cannot write dataset {}", name));
  if (!set.close()) throw WriteError(fmt::format("cannot close dataset {}", name));
}

void write_attribute(hid_t loc, const std::string& name, hid_t file_type, hid_t mem_type, const void* data) {
  if (H5Aexists(loc, name.c_str()) > 0)
    throw WriteError(fmt::format("metadata name '{}' is used twice", name));
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  if (!space.valid()) throw WriteError("cannot create a scalar dataspace");
  Handle attr(H5Acreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.valid() || H5Awrite(attr.get(), mem_type, data) < 0)
    throw WriteError(fmt::format("cannot write attribute '{}'", name));
}

Handle make_group(hid_t file, const char* name) {
  Handle g(H5Gcreate2(file, name, H5P_DEFAULT, untimed_objects(H5P_GROUP_CREATE).get(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) throw WriteError(fmt::format("cannot create group {}", name));
  return g;
}

template <int D>
void check_consistent(const Packing<D>& p) {
  const auto& g = p.particles;
  const std::size_t n = g.size();
  if (g.radius.size() != n || g.velocity.size() != n || g.angular_velocity.size() != n || g.mass.size() != n ||
      g.id.size() != n)
    throw WriteError("the particle arrays have different sizes");
  const auto& c = p.contacts;
  const std::size_t m = c.pairs.size();
  if (c.normal_force.size() != m || c.tangential_force.size() != m || c.sliding.size() != m)
    throw WriteError("the contact arrays have different sizes");
  for (const auto& pr : c.pairs)
    if (pr[0] >= n || pr[1] >= n)
      throw WriteError(fmt::format("contact ({}, {}) refers to a grain beyond the {} grains", pr[0], pr[1], n));
}

template <int D>
void write_content(hid_t file, const Packing<D>& p) {
  const auto& g = p.particles;
  const std::size_t n = g.size();
  const auto nn = static_cast<hsize_t>(n);

  // Grains in increasing id order.
  const std::vector<std::size_t> order = g.id_order();
  for (std::size_t k = 1; k < n; ++k)
    if (g.id[order[k]] == g.id[order[k - 1]]) throw WriteError(fmt::format("grain id {} appears twice", g.id[order[k]]));

  // Root attributes: dim first, then the metadata (entries named dim or content_checksum are
  // ignored), then the checksum of all of it and of the datasets.
  {
    const std::int64_t dim = D;
    write_attribute(file, "dim", H5T_STD_I64LE, H5T_NATIVE_INT64, &dim);
    for (const auto& [name, value] : p.metadata.numbers)
      if (!reserved_name(name)) write_attribute(file, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
    for (const auto& [name, value] : p.metadata.integers)
      if (!reserved_name(name)) write_attribute(file, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value);
    Handle str = utf8_string_type();
    if (!str.valid()) throw WriteError("cannot create the string type");
    for (const auto& [name, value] : p.metadata.strings) {
      if (reserved_name(name)) continue;
      const char* text = value.c_str();
      write_attribute(file, name, str.get(), str.get(), &text);
    }
    const std::string checksum = packing_checksum(p);
    const char* text = checksum.c_str();
    write_attribute(file, kChecksumAttribute, str.get(), str.get(), &text);
  }

  {
    Handle box = make_group(file, "box");
    write_dataset(box.get(), "lengths", {static_cast<hsize_t>(D)}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                  p.box.lengths().c.data());
  }

  {
    Handle grp = make_group(file, "particles");
    auto vectors = [&](const std::vector<Vec<D>>& field) {
      std::vector<double> flat(n * D);
      for (std::size_t k = 0; k < n; ++k)
        for (int a = 0; a < D; ++a) flat[k * D + a] = field[order[k]][a];
      return flat;
    };
    auto scalars = [&](const auto& field) {
      std::vector<std::decay_t<decltype(field[0])>> out(n);
      for (std::size_t k = 0; k < n; ++k) out[k] = field[order[k]];
      return out;
    };
    const std::vector<hsize_t> shape_nd{nn, static_cast<hsize_t>(D)};
    const std::vector<hsize_t> shape_n{nn};
    write_dataset(grp.get(), "position", shape_nd, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, vectors(g.position).data());
    write_dataset(grp.get(), "radius", shape_n, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, scalars(g.radius).data());
    write_dataset(grp.get(), "velocity", shape_nd, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, vectors(g.velocity).data());
    if constexpr (D == 2) {
      write_dataset(grp.get(), "angular_velocity", shape_n, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                    scalars(g.angular_velocity).data());
    } else {
      write_dataset(grp.get(), "angular_velocity", {nn, 3}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                    vectors(g.angular_velocity).data());
    }
    write_dataset(grp.get(), "mass", shape_n, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, scalars(g.mass).data());
    write_dataset(grp.get(), "id", shape_n, H5T_STD_U32LE, H5T_NATIVE_UINT32, scalars(g.id).data());
  }

  {
    const auto& c = p.contacts;
    const std::size_t m = c.pairs.size();
    const auto mm = static_cast<hsize_t>(m);
    Handle grp = make_group(file, "contacts");
    std::vector<std::uint32_t> pairs(2 * m);
    std::vector<double> tangential(m * D);
    for (std::size_t k = 0; k < m; ++k) {
      pairs[2 * k] = c.pairs[k][0];
      pairs[2 * k + 1] = c.pairs[k][1];
      for (int a = 0; a < D; ++a) tangential[k * D + a] = c.tangential_force[k][a];
    }
    write_dataset(grp.get(), "pairs", {mm, 2}, H5T_STD_U32LE, H5T_NATIVE_UINT32, pairs.data());
    write_dataset(grp.get(), "normal_force", {mm}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, c.normal_force.data());
    write_dataset(grp.get(), "tangential_force", {mm, static_cast<hsize_t>(D)}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                  tangential.data());
    write_dataset(grp.get(), "sliding", {mm}, H5T_STD_U8LE, H5T_NATIVE_UINT8, c.sliding.data());
  }
  if (!p.metadata.series.empty()) {
    Handle grp = make_group(file, "protocol");
    for (const auto& [name, values] : p.metadata.series)
      write_dataset(grp.get(), name.c_str(), {static_cast<hsize_t>(values.size())}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                    values.data());
  }
}

// ---------------------------------------------------------------------------------------------
// Reading

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {
    silence_hdf5();
    struct stat st {};
    if (::stat(path_.c_str(), &st) != 0) fail(fmt::format("cannot open: {}", std::strerror(errno)));
    if (!S_ISREG(st.st_mode)) fail("not a regular file");
    if (H5Fis_hdf5(path_.c_str()) <= 0) fail("not an HDF5 file");
    file_ = Handle(H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file_.valid()) fail("cannot open the HDF5 file");
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path_, fmt::format("packing file '{}': {}", path_, what));
  }

  int dimension() const {
    if (H5Aexists(file_.get(), "dim") <= 0) fail("missing root attribute dim");
    Handle attr(H5Aopen(file_.get(), "dim", H5P_DEFAULT), H5Aclose);
    if (!attr.valid()) fail("cannot open root attribute dim");
    std::int64_t dim = 0;
    if (!read_integer_attribute(attr.get(), dim)) fail("root attribute dim is not an integer scalar");
    if (dim != 2 && dim != 3) fail(fmt::format("dim is {}, expected 2 or 3", dim));
    return static_cast<int>(dim);
  }

  /// The root attributes but dim; content_checksum (if present) goes into `checksum`.
  PackingMetadata metadata(std::optional<std::string>& checksum) const {
    Iteration it{this, {}, {}, {}};
    hsize_t index = 0;
    if (H5Aiterate2(file_.get(), H5_INDEX_NAME, H5_ITER_INC, &index, &Reader::visit_attribute, &it) < 0) {
      if (!it.error.empty()) fail(it.error);
      fail("cannot read the root attributes");
    }
    checksum = std::move(it.checksum);
    return it.metadata;
  }

  /// Reads dataset `name` of the given shape (exact) and type class into `out` (memory type).
  template <typename T>
  std::vector<T> dataset(const char* name, const std::vector<hsize_t>& shape, H5T_class_t cls, hid_t mem_type) const {
    Handle set = open_dataset(name);
    check_type(set.get(), name, cls);
    const std::vector<hsize_t> dims = dims_of(set.get(), name);
    if (dims != shape) fail(fmt::format("{} has shape {}, expected {}", name, shape_text(dims), shape_text(shape)));
    hsize_t count = 1;
    for (hsize_t d : dims) count *= d;
    std::vector<T> out(count);
    if (count > 0 && H5Dread(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
      fail(fmt::format("cannot read {}", name));
    return out;
  }

  /// Reads the float64 dataset `name` of the given shape and fails naming its first row (rows of
  /// shape[1] values, or single values) that holds a NaN or an infinity: such a state is no
  /// packing, and analyses of it print nan instead of an error.
  std::vector<double> finite_dataset(const char* name, const std::vector<hsize_t>& shape) const {
    std::vector<double> values = dataset<double>(name, shape, H5T_FLOAT, H5T_NATIVE_DOUBLE);
    const std::size_t width = shape.size() > 1 ? static_cast<std::size_t>(shape[1]) : 1;
    for (std::size_t k = 0; k < values.size(); ++k)
      if (!std::isfinite(values[k]))
        fail(fmt::format("{}: row {} holds {} (every value must be finite)", name, k / width, values[k]));
    return values;
  }

  /// Every one-dimensional float64 dataset of group /protocol, if the group exists.
  std::map<std::string, std::vector<double>> series() const {
    std::map<std::string, std::vector<double>> out;
    if (H5Lexists(file_.get(), "/protocol", H5P_DEFAULT) <= 0) return out;
    std::vector<std::string> names;
    auto collect = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
      static_cast<std::vector<std::string>*>(data)->push_back(name);
      return 0;
    };
    hsize_t index = 0;
    if (H5Literate_by_name(file_.get(), "/protocol", H5_INDEX_NAME, H5_ITER_INC, &index, collect, &names,
                            H5P_DEFAULT) < 0)
      fail("cannot list /protocol");
    for (const std::string& name : names) {
      const std::string path = "/protocol/" + name;
      out[name] = dataset<double>(path.c_str(), {length(path.c_str())}, H5T_FLOAT, H5T_NATIVE_DOUBLE);
    }
    return out;
  }

  /// The length of the one-dimensional dataset `name`.
  hsize_t length(const char* name) const {
    Handle set = open_dataset(name);
    const std::vector<hsize_t> dims = dims_of(set.get(), name);
    if (dims.size() != 1) fail(fmt::format("{} has shape {}, expected one dimension", name, shape_text(dims)));
    return dims[0];
  }

 private:
  struct Iteration {
    const Reader* reader;
    PackingMetadata metadata;
    std::optional<std::string> checksum;
    std::string error;
  };

  static herr_t visit_attribute(hid_t loc, const char* name, const H5A_info_t*, void* data) {
    auto* it = static_cast<Iteration*>(data);
    const std::string key = name;
    if (key == "dim") return 0;
    Handle attr(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
    if (!attr.valid()) {
      it->error = fmt::format("cannot open root attribute {}", key);
      return -1;
    }
    Handle space(H5Aget_space(attr.get()), H5Sclose);
    if (!space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1 ||
        H5Sget_simple_extent_ndims(space.get()) != 0) {
      it->error = fmt::format("root attribute {} is not a scalar", key);
      return -1;
    }
    Handle type(H5Aget_type(attr.get()), H5Tclose);
    if (key == kChecksumAttribute && H5Tget_class(type.get()) != H5T_STRING) {
      it->error = fmt::format("root attribute {} is not a string", key);
      return -1;
    }
    switch (H5Tget_class(type.get())) {
      case H5T_FLOAT: {
        double v = 0.0;
        if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v) < 0) break;
        it->metadata.numbers[key] = v;
        return 0;
      }
      case H5T_INTEGER: {
        std::int64_t v = 0;
        if (!read_integer_attribute(attr.get(), v)) break;
        it->metadata.integers[key] = v;
        return 0;
      }
      case H5T_STRING: {
        std::string v;
        if (!read_string_attribute(attr.get(), type.get(), v)) break;
        if (key == kChecksumAttribute)
          it->checksum = std::move(v);
        else
          it->metadata.strings[key] = std::move(v);
        return 0;
      }
      default:
        it->error = fmt::format("root attribute {} is neither a number, an integer nor a string", key);
        return -1;
    }
    it->error = fmt::format("cannot read root attribute {}", key);
    return -1;
  }

  static bool read_integer_attribute(hid_t attr, std::int64_t& v) {
    Handle space(H5Aget_space(attr), H5Sclose);
    if (!space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1) return false;
    Handle type(H5Aget_type(attr), H5Tclose);
    if (!type.valid() || H5Tget_class(type.get()) != H5T_INTEGER) return false;
    if (H5Tget_sign(type.get()) == H5T_SGN_NONE && H5Tget_size(type.get()) >= 8) {
      std::uint64_t u = 0;
      if (H5Aread(attr, H5T_NATIVE_UINT64, &u) < 0 || u > static_cast<std::uint64_t>(INT64_MAX)) return false;
      v = static_cast<std::int64_t>(u);
      return true;
    }
    return H5Aread(attr, H5T_NATIVE_INT64, &v) >= 0;
  }

  static bool read_string_attribute(hid_t attr, hid_t type, std::string& v) {
    const htri_t variable = H5Tis_variable_str(type);
    if (variable < 0) return false;
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    if (!mem.valid() || H5Tset_cset(mem.get(), H5Tget_cset(type)) < 0) return false;
    if (variable > 0) {
      if (H5Tset_size(mem.get(), H5T_VARIABLE) < 0) return false;
      char* text = nullptr;
      if (H5Aread(attr, mem.get(), &text) < 0) return false;
      v = text != nullptr ? std::string(text) : std::string();
      if (text != nullptr) H5free_memory(text);
      return true;
    }
    const std::size_t size = H5Tget_size(type);
    if (size == 0) return false;
    std::vector<char> buffer(size + 1, '\0');
    // Read with the file's size and padding: the text is the bytes before the first NUL (null
    // terminated / padded) or before trailing spaces (space padded).
    if (H5Tset_size(mem.get(), size) < 0 || H5Tset_strpad(mem.get(), H5Tget_strpad(type)) < 0) return false;
    if (H5Aread(attr, mem.get(), buffer.data()) < 0) return false;
    std::size_t end = std::find(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(size), '\0') -
                      buffer.begin();
    if (H5Tget_strpad(type) == H5T_STR_SPACEPAD)
      while (end > 0 && buffer[end - 1] == ' ') --end;
    v.assign(buffer.data(), end);
    return true;
  }

  Handle open_dataset(const char* name) const {
    // Check each link on the way so that a missing group reads as a missing dataset.
    const std::string full = name;
    for (std::size_t pos = full.find('/', 1);; pos = full.find('/', pos + 1)) {
      const std::string prefix = full.substr(0, pos);
      if (H5Lexists(file_.get(), prefix.c_str(), H5P_DEFAULT) <= 0) fail(fmt::format("missing dataset {}", name));
      if (pos == std::string::npos) break;
    }
    Handle set(H5Dopen2(file_.get(), name, H5P_DEFAULT), H5Dclose);
    if (!set.valid()) fail(fmt::format("{} is not a dataset", name));
    return set;
  }

  void check_type(hid_t set, const char* name, H5T_class_t cls) const {
    Handle type(H5Dget_type(set), H5Tclose);
    if (!type.valid() || H5Tget_class(type.get()) != cls)
      fail(fmt::format("{} is not of {} type", name, cls == H5T_FLOAT ? "floating-point" : "integer"));
  }

  std::vector<hsize_t> dims_of(hid_t set, const char* name) const {
    Handle space(H5Dget_space(set), H5Sclose);
    const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
    if (rank < 0) fail(fmt::format("cannot read the shape of {}", name));
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    if (rank > 0 && H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0)
      fail(fmt::format("cannot read the shape of {}", name));
    return dims;
  }

  static std::string shape_text(const std::vector<hsize_t>& dims) {
    std::string s = "(";
    for (std::size_t k = 0; k < dims.size(); ++k) s += (k > 0 ? ", " : "") + std::to_string(dims[k]);
    return s + (dims.size() == 1 ? ",)" : ")");
  }

  std::string path_;
  Handle file_;
};

template <int D>
Vec<D> vec_at(const std::vector<double>& flat, std::size_t k) {
  Vec<D> v;
  for (int a = 0; a < D; ++a) v[a] = flat[k * D + a];
  return v;
}

// ---------------------------------------------------------------------------------------------
// Content checksum: the byte stream of docs/file-format.md ("Content checksum"), fed to SHA-256.

/// The text as stored in the file: HDF5 names and strings end at the first NUL.
std::string_view stored_text(const std::string& s) { return std::string_view(s.c_str()); }

class ContentStream {
 public:
  void u64(std::uint64_t v) {
    std::uint8_t b[8];
    for (int k = 0; k < 8; ++k) b[k] = static_cast<std::uint8_t>(v >> (8 * k));
    hash_.update(b, 8);
  }
  void text(std::string_view s) {
    u64(s.size());
    hash_.update(s);
  }
  void kind(char c) { hash_.update(&c, 1); }

  /// One dataset: path, kind, element size, rank, shape, then the elements little-endian.
  template <typename T>
  void dataset(std::string_view path, const std::vector<std::uint64_t>& shape, const std::vector<T>& values) {
    static_assert(std::is_floating_point_v<T> || std::is_unsigned_v<T>);
    text(path);
    kind(std::is_floating_point_v<T> ? 'f' : 'u');
    u64(sizeof(T));
    u64(shape.size());
    for (std::uint64_t d : shape) u64(d);
    std::vector<std::uint8_t> bytes(values.size() * sizeof(T));
    for (std::size_t k = 0; k < values.size(); ++k) {
      std::uint64_t bits = 0;
      if constexpr (std::is_same_v<T, double>)
        bits = std::bit_cast<std::uint64_t>(values[k]);
      else
        bits = values[k];
      for (std::size_t b = 0; b < sizeof(T); ++b) bytes[k * sizeof(T) + b] = static_cast<std::uint8_t>(bits >> (8 * b));
    }
    hash_.update(bytes.data(), bytes.size());
  }

  std::string finish() { return "sha256:" + hash_.hex_digest(); }

 private:
  Sha256 hash_;
};

}  // namespace

template <int D>
std::string packing_checksum(const Packing<D>& p) {
  const auto& g = p.particles;
  const std::size_t n = g.size();
  const std::vector<std::size_t> order = g.id_order();  // the file's row order
  auto vectors = [&](const auto& field, int width) {
    std::vector<double> flat(n * static_cast<std::size_t>(width));
    for (std::size_t k = 0; k < n; ++k)
      for (int a = 0; a < width; ++a) flat[k * width + a] = field[order[k]][a];
    return flat;
  };
  auto scalars = [&](const auto& field) {
    std::vector<std::decay_t<decltype(field[0])>> out(n);
    for (std::size_t k = 0; k < n; ++k) out[k] = field[order[k]];
    return out;
  };
  const std::uint64_t nn = n, dd = D;
  const auto& c = p.contacts;
  const std::uint64_t mm = c.pairs.size();
  std::vector<std::uint32_t> pairs;
  std::vector<double> tangential;
  for (std::size_t k = 0; k < c.pairs.size(); ++k) {
    pairs.push_back(c.pairs[k][0]);
    pairs.push_back(c.pairs[k][1]);
    for (int a = 0; a < D; ++a) tangential.push_back(k < c.tangential_force.size() ? c.tangential_force[k][a] : 0.0);
  }

  ContentStream s;
  s.text("granjam packing v1");
  s.u64(11 + p.metadata.series.size());
  // Groups box, particles, contacts, protocol; the datasets of each group sorted by name.
  s.dataset("box/lengths", {dd}, std::vector<double>(p.box.lengths().c.begin(), p.box.lengths().c.end()));
  if constexpr (D == 2)
    s.dataset("particles/angular_velocity", {nn}, scalars(g.angular_velocity));
  else
    s.dataset("particles/angular_velocity", {nn, 3}, vectors(g.angular_velocity, 3));
  s.dataset("particles/id", {nn}, scalars(g.id));
  s.dataset("particles/mass", {nn}, scalars(g.mass));
  s.dataset("particles/position", {nn, dd}, vectors(g.position, D));
  s.dataset("particles/radius", {nn}, scalars(g.radius));
  s.dataset("particles/velocity", {nn, dd}, vectors(g.velocity, D));
  s.dataset("contacts/normal_force", {mm}, c.normal_force);
  s.dataset("contacts/pairs", {mm, 2}, pairs);
  s.dataset("contacts/sliding", {mm}, c.sliding);
  s.dataset("contacts/tangential_force", {mm, dd}, tangential);
  for (const auto& [name, values] : p.metadata.series)  // std::map: sorted by name
    s.dataset("protocol/" + std::string(stored_text(name)), {values.size()}, values);

  // Root attributes sorted by name: dim and the metadata as written, not content_checksum.
  std::vector<std::tuple<std::string_view, char, const void*>> attributes;  // name, kind, value
  const std::int64_t dim = D;
  attributes.emplace_back("dim", 'i', &dim);
  for (const auto& [name, value] : p.metadata.numbers)
    if (!reserved_name(name)) attributes.emplace_back(stored_text(name), 'f', &value);
  for (const auto& [name, value] : p.metadata.integers)
    if (!reserved_name(name)) attributes.emplace_back(stored_text(name), 'i', &value);
  for (const auto& [name, value] : p.metadata.strings)
    if (!reserved_name(name)) attributes.emplace_back(stored_text(name), 's', &value);
  std::stable_sort(attributes.begin(), attributes.end(),
                   [](const auto& a, const auto& b) { return std::get<0>(a) < std::get<0>(b); });
  s.u64(attributes.size());
  for (const auto& [name, kind, value] : attributes) {
    s.text(name);
    s.kind(kind);
    if (kind == 'f')
      s.u64(std::bit_cast<std::uint64_t>(*static_cast<const double*>(value)));
    else if (kind == 'i')
      s.u64(static_cast<std::uint64_t>(*static_cast<const std::int64_t*>(value)));
    else
      s.text(stored_text(*static_cast<const std::string*>(value)));
  }
  return s.finish();
}

template <int D>
ChecksumCheck verify_checksum(const Packing<D>& p) {
  ChecksumCheck check;
  check.stored = p.stored_checksum;
  check.computed = packing_checksum(p);
  check.ok = check.stored.has_value() && *check.stored == check.computed;
  return check;
}

// ---------------------------------------------------------------------------------------------

template <int D>
PackingContacts<D> contacts_from_engine(const Engine<D>& e) {
  const auto& p = e.particles();
  const ContactArrays<D>& engine_contacts = e.contacts();
  const auto& nb = e.neighbors();
  const std::size_t n = p.size();

  // Row of each engine grain in the file: the rank of its id (the id itself for ids 0..N-1).
  const std::vector<std::size_t> by_id = p.id_order();
  std::vector<std::uint32_t> row(n);
  for (std::size_t k = 0; k < n; ++k) row[by_id[k]] = static_cast<std::uint32_t>(k);

  struct Item {
    std::uint32_t i, j;
    double fn;
    Vec<D> ft;
    bool sliding;
  };
  std::vector<Item> items;
  for (std::size_t s = 0; s < engine_contacts.count; ++s) {
    if (!(engine_contacts.overlap[s] > 0.0)) continue;
    const auto a = static_cast<std::size_t>(nb.first(s));
    const auto b = static_cast<std::size_t>(nb.second(s));
    Vec<D> ft = slot_tangential_force(e, s);
    std::uint32_t i = row[a], j = row[b];
    if (i > j) {
      std::swap(i, j);
      ft = -ft;
    }
    items.push_back(Item{i, j, engine_contacts.normal_force_of(s), ft, engine_contacts.sliding_of(s)});
  }
  std::sort(items.begin(), items.end(),
            [](const Item& x, const Item& y) { return x.i != y.i ? x.i < y.i : x.j < y.j; });

  PackingContacts<D> c;
  c.pairs.reserve(items.size());
  c.normal_force.reserve(items.size());
  c.tangential_force.reserve(items.size());
  c.sliding.reserve(items.size());
  for (const Item& it : items) {
    c.pairs.push_back({it.i, it.j});
    c.normal_force.push_back(it.fn);
    c.tangential_force.push_back(it.ft);
    c.sliding.push_back(it.sliding ? 1 : 0);
  }
  return c;
}

template <int D>
void write_packing(const std::string& path, const Packing<D>& p) {
  silence_hdf5();
  auto fail = [&](const std::string& what) -> void {
    throw std::runtime_error(fmt::format("cannot write '{}': {}", path, what));
  };
  try {
    check_consistent(p);
  } catch (const WriteError& err) {
    fail(err.what());
  }
  try {
    write_named_file_atomically(path, [&](const std::string& temp) {
      Handle file(H5Fcreate(temp.c_str(), H5F_ACC_TRUNC, untimed_objects(H5P_FILE_CREATE).get(), H5P_DEFAULT), H5Fclose);
      if (!file.valid()) throw WriteError(fmt::format("cannot create HDF5 file '{}'", temp));
      write_content(file.get(), p);
      if (H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0 || !file.close())
        throw WriteError(fmt::format("cannot close HDF5 file '{}' (disk full?)", temp));
    });
  } catch (const WriteError& err) {
    fail(err.what());
  }
}

template <int D>
Packing<D> read_packing(const std::string& path) {
  const Reader in(path);
  const int dim = in.dimension();
  if (dim != D) in.fail(fmt::format("dim is {}, expected {}", dim, D));

  Packing<D> out;
  out.metadata = in.metadata(out.stored_checksum);
  out.metadata.series = in.series();

  const auto lengths = in.dataset<double>("/box/lengths", {static_cast<hsize_t>(D)}, H5T_FLOAT, H5T_NATIVE_DOUBLE);
  Vec<D> l;
  for (int a = 0; a < D; ++a) {
    if (!(lengths[a] > 0.0) || !std::isfinite(lengths[a]))
      in.fail(fmt::format("/box/lengths: length {} is not positive and finite", lengths[a]));
    l[a] = lengths[a];
  }
  out.box = PeriodicBox<D>(l);

  const hsize_t n = in.length("/particles/radius");
  const std::vector<hsize_t> shape_nd{n, static_cast<hsize_t>(D)}, shape_n{n};
  const auto position = in.finite_dataset("/particles/position", shape_nd);
  const auto radius = in.dataset<double>("/particles/radius", shape_n, H5T_FLOAT, H5T_NATIVE_DOUBLE);
  const auto velocity = in.finite_dataset("/particles/velocity", shape_nd);
  const auto spin = in.finite_dataset("/particles/angular_velocity", D == 2 ? shape_n : std::vector<hsize_t>{n, 3});
  const auto mass = in.dataset<double>("/particles/mass", shape_n, H5T_FLOAT, H5T_NATIVE_DOUBLE);
  const auto id = in.dataset<std::uint32_t>("/particles/id", shape_n, H5T_INTEGER, H5T_NATIVE_UINT32);

  Particles<D>& g = out.particles;
  const auto count = static_cast<std::size_t>(n);
  g.position.resize(count);
  g.velocity.resize(count);
  g.angular_velocity.resize(count);
  g.force.assign(count, Vec<D>{});
  g.torque.assign(count, Angular<D>{});
  g.radius = radius;
  g.mass = mass;
  g.inverse_mass.resize(count);
  g.inverse_inertia.resize(count);
  g.id = id;
  for (std::size_t k = 0; k < count; ++k) {
    g.position[k] = vec_at<D>(position, k);
    g.velocity[k] = vec_at<D>(velocity, k);
    if constexpr (D == 2) {
      g.angular_velocity[k] = spin[k];
    } else {
      g.angular_velocity[k] = vec_at<3>(spin, k);
    }
    if (!(radius[k] > 0.0) || !std::isfinite(radius[k]))
      in.fail(fmt::format("/particles/radius: grain {} has radius {}", k, radius[k]));
    if (!(mass[k] > 0.0) || !std::isfinite(mass[k]))
      in.fail(fmt::format("/particles/mass: grain {} has mass {}", k, mass[k]));
    if (k > 0 && id[k] <= id[k - 1]) in.fail(fmt::format("/particles/id: ids not strictly increasing at row {}", k));
    g.inverse_mass[k] = 1.0 / mass[k];
    g.inverse_inertia[k] = 1.0 / sphere_moment_of_inertia(mass[k], radius[k]);
  }

  const hsize_t m = in.length("/contacts/normal_force");
  const auto pairs = in.dataset<std::uint32_t>("/contacts/pairs", {m, 2}, H5T_INTEGER, H5T_NATIVE_UINT32);
  const auto normal = in.finite_dataset("/contacts/normal_force", {m});
  const auto tangential = in.finite_dataset("/contacts/tangential_force", {m, static_cast<hsize_t>(D)});
  const auto sliding = in.dataset<std::uint8_t>("/contacts/sliding", {m}, H5T_INTEGER, H5T_NATIVE_UINT8);
  PackingContacts<D>& c = out.contacts;
  const auto mc = static_cast<std::size_t>(m);
  c.pairs.resize(mc);
  c.tangential_force.resize(mc);
  c.normal_force = normal;
  c.sliding = sliding;
  for (std::size_t k = 0; k < mc; ++k) {
    c.pairs[k] = {pairs[2 * k], pairs[2 * k + 1]};
    if (pairs[2 * k + 1] >= n)
      in.fail(fmt::format("/contacts/pairs: contact {} refers to grain {} of {}", k, pairs[2 * k + 1], n));
    if (pairs[2 * k] >= pairs[2 * k + 1])
      in.fail(fmt::format("/contacts/pairs: contact {} ({}, {}) does not have i < j", k, pairs[2 * k],
                          pairs[2 * k + 1]));
    c.tangential_force[k] = vec_at<D>(tangential, k);
  }
  return out;
}

int packing_dimension(const std::string& path) { return Reader(path).dimension(); }

bool is_hdf5_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[8] = {};
  in.read(head, 8);
  return in && binary_format_of(std::string_view(head, 8)) == "HDF5";
}

template std::string packing_checksum<2>(const Packing<2>&);
template std::string packing_checksum<3>(const Packing<3>&);
template ChecksumCheck verify_checksum<2>(const Packing<2>&);
template ChecksumCheck verify_checksum<3>(const Packing<3>&);
template PackingContacts<2> contacts_from_engine<2>(const Engine<2>&);
template PackingContacts<3> contacts_from_engine<3>(const Engine<3>&);
template void write_packing<2>(const std::string&, const Packing<2>&);
template void write_packing<3>(const std::string&, const Packing<3>&);
template Packing<2> read_packing<2>(const std::string&);
template Packing<3> read_packing<3>(const std::string&);

}  // namespace granjam::io
