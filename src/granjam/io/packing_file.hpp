// The granjam packing file: one state (box, grains, grain–grain contacts, metadata) in HDF5,
// written and read with the HDF5 C API and readable by h5py. Layout and conventions:
// docs/file-format.md.
//
//   /                     attributes: dim (int64, = D), every metadata entry and
//                         content_checksum (string, "sha256:<hex>": packing_checksum)
//   /box/lengths          (D)      float64 [m]
//   /particles/position   (N, D)   float64 [m]
//   /particles/radius     (N)      float64 [m]
//   /particles/velocity   (N, D)   float64 [m/s] (peculiar velocity)
//   /particles/angular_velocity (N, 3) in 3D, (N) in 2D, float64 [rad/s]
//   /particles/mass       (N)      float64 [kg] (sphere mass, also in 2D)
//   /particles/id         (N)      uint32, strictly increasing
//   /contacts/pairs       (M, 2)   uint32, row indices i < j, rows sorted by (i, j)
//   /contacts/normal_force      (M)    float64 [N] (also in 2D: the grains are spheres)
//   /contacts/tangential_force  (M, D) float64, force on the first grain i
//   /contacts/sliding     (M)      uint8 (1: at the Coulomb limit)
//   /protocol/<name>      (K)      float64, optional: the metadata's series (e.g. the ladder)
//
// Grains are stored sorted by their stable id, so that a contact's indices refer to rows of the
// /particles datasets (for ids 0..N-1, the row is the id). The box's strain rate is not stored:
// a read box has strain rate 0.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "granjam/geometry/periodic_box.hpp"
#include "granjam/geometry/vec.hpp"
#include "granjam/particles/particles.hpp"

namespace granjam {
template <int D>
class Engine;
}

namespace granjam::io {

/// Free-form scalars stored as root attributes: float64, int64 and UTF-8 strings. Names must be
/// unique across the three maps; entries named "dim" or "content_checksum" are ignored on writing
/// (dim is always D, the checksum is always computed).
struct PackingMetadata {
  std::map<std::string, double> numbers;
  std::map<std::string, std::int64_t> integers;
  std::map<std::string, std::string> strings;
  /// One-dimensional float64 series (the protocol's ladder: /protocol/<name>).
  std::map<std::string, std::vector<double>> series;

  friend bool operator==(const PackingMetadata&, const PackingMetadata&) = default;
};

template <int D>
struct PackingContacts {
  std::vector<std::array<std::uint32_t, 2>> pairs;  ///< (i, j), i < j, indices of grains in id order
  std::vector<double> normal_force;                 ///< F_n >= 0 [N]
  std::vector<Vec<D>> tangential_force;             ///< tangential force on grain i [N]
  std::vector<std::uint8_t> sliding;                ///< 1 when the contact slides

  std::size_t size() const { return pairs.size(); }
};

template <int D>
struct Packing {
  PeriodicBox<D> box;
  Particles<D> particles;
  PackingContacts<D> contacts;
  PackingMetadata metadata;
  /// The file's root attribute content_checksum as read (unset for a file without one, e.g.
  /// older files, and for a packing not read from a file). Ignored on writing.
  std::optional<std::string> stored_checksum = std::nullopt;
};

/// The content checksum of `p` as it is (or would be) stored in its file: "sha256:<64 hex>", the
/// SHA-256 of every dataset (grains in id order) and every root attribute (dim and the metadata;
/// not content_checksum itself) in the byte stream defined in docs/file-format.md. The same
/// function serves writing (the stored value) and verification (recomputed from a read packing).
template <int D>
std::string packing_checksum(const Packing<D>& p);

/// The outcome of checking a read packing against its stored checksum.
struct ChecksumCheck {
  std::optional<std::string> stored;  ///< unset: the file has no content_checksum
  std::string computed;
  bool ok = false;  ///< stored and equal to computed
};

template <int D>
ChecksumCheck verify_checksum(const Packing<D>& p);

/// Every touching slot (overlap > 0) of the engine's last force evaluation as a contact, with the
/// grains numbered by the rank of their stable id (= the id for ids 0..N-1), i < j, sorted by
/// (i, j). The tangential force is the slot's force on the first grain minus its normal part;
/// it is negated when the pair is swapped to make i < j.
template <int D>
PackingContacts<D> contacts_from_engine(const Engine<D>& e);

/// Writes `p` (grains sorted by id on the way) atomically: the file is created as
/// "<path>.tmp.<pid>.<counter>" in the same directory, closed, fsync'ed and renamed onto `path`.
/// Throws std::runtime_error naming `path` (which is then untouched, and the temporary file
/// removed) on inconsistent array sizes, duplicate ids, contact indices out of range, duplicate
/// metadata names and I/O errors.
template <int D>
void write_packing(const std::string& path, const Packing<D>& p);

/// Reads a packing file written for dimension D. Masses are read, not recomputed; inverse mass
/// and inverse inertia follow from them (1/m, 1/(2/5 m R^2)); forces and torques are zero.
/// Every root attribute but dim and content_checksum goes into the metadata by type;
/// content_checksum (a string, optional) goes into stored_checksum. Errors (missing file, not HDF5,
/// missing dataset or attribute, wrong shape or type, dim other than D, invalid values such as a
/// NaN or infinite position, velocity, spin or contact force, named by dataset and row) throw
/// granjam::InputError(path, "packing file '<path>': <what>").
template <int D>
Packing<D> read_packing(const std::string& path);

/// The dim attribute of a packing file (2 or 3); throws InputError like read_packing.
int packing_dimension(const std::string& path);
/// Whether `path` starts with the HDF5 signature (a packing file, or another HDF5 file that
/// read_packing will name), as opposed to a text format such as a LAMMPS data file.
bool is_hdf5_file(const std::string& path);

extern template std::string packing_checksum<2>(const Packing<2>&);
extern template std::string packing_checksum<3>(const Packing<3>&);
extern template ChecksumCheck verify_checksum<2>(const Packing<2>&);
extern template ChecksumCheck verify_checksum<3>(const Packing<3>&);
extern template PackingContacts<2> contacts_from_engine<2>(const Engine<2>&);
extern template PackingContacts<3> contacts_from_engine<3>(const Engine<3>&);
extern template void write_packing<2>(const std::string&, const Packing<2>&);
extern template void write_packing<3>(const std::string&, const Packing<3>&);
extern template Packing<2> read_packing<2>(const std::string&);
extern template Packing<3> read_packing<3>(const std::string&);

}  // namespace granjam::io
