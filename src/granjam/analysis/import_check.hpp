// The packing of another code (io/import_sources.hpp) as a granjam packing, with the checks
// granjam applies to its own: contact forces split into normal and tangential parts along the
// minimum-image branch vector, contacts recomputed from positions and radii and compared with
// the listed ones, and the network summary (z, phi, pressure, force and torque balance) that
// says whether the other code's packing was static. Conventions: docs/import.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "granjam/analysis/network_summary.hpp"
#include "granjam/io/import_sources.hpp"
#include "granjam/io/packing_file.hpp"

namespace granjam::analysis {

struct ImportSettings {
  std::optional<int> dim;          ///< unset: 2 when every grain has the same z, else 3
  double mu = 0.0;                 ///< friction (validated by the caller)
  std::optional<double> density;   ///< grain density for sources without masses [kg/m^3]
  double force_threshold = kDefaultForceBearingThreshold;
  std::optional<int> rattler_min_contacts;
  double sliding_tolerance = 1e-3;   ///< eps_s of S, n_m and the isostatic margin
  double force_tolerance = 1e-4;     ///< static: force residual below this (as granjam pack)
  double torque_tolerance = 1e-4;    ///< static: torque residual below this
};

/// Relative tolerance of the sliding flag: a contact slides when |F_t| >= (1 - 1e-6) mu F_n.
inline constexpr double kImportSlidingFlagTolerance = 1e-6;

struct ImportCheck {
  std::size_t listed = 0;                      ///< rows of the contacts file
  std::size_t kept = 0;                        ///< listed pairs that touch: the packing's contacts
  std::size_t not_touching_without_force = 0;  ///< listed, not touching, zero force (dropped)
  std::size_t not_touching_with_force = 0;     ///< listed, not touching, with a force (dropped)
  double max_force_not_touching = 0.0;         ///< largest |F| of those, over <F_n>
  std::size_t geometric = 0;                   ///< touching pairs recomputed from positions and radii
  std::size_t missing = 0;                     ///< touching pairs the contacts file does not list
  double max_missing_overlap = 0.0;            ///< largest overlap of those, over <R>
  std::size_t attractive = 0;                  ///< kept contacts with F_n < 0 (set to 0)
  double max_attractive = 0.0;                 ///< largest |F_n| of those, over <F_n>
  std::optional<double> normal_misalignment;   ///< largest sine between a listed normal part and the branch vector
  std::optional<double> out_of_plane;          ///< 2D: largest |F_z| / |F| of a listed force
  std::size_t sliding = 0;                     ///< kept contacts at the Coulomb limit
  bool static_reached = false;                 ///< a backbone, and force and torque residuals within the tolerances
  std::vector<std::string> warnings;           ///< one line each
};

template <int D>
struct ImportedPacking {
  io::Packing<D> packing;  ///< grains sorted by id, contacts sorted by (i, j); metadata of the import
  ImportCheck check;
  NetworkSummary<D> summary;
};

/// The dimension of an imported state: `requested`, checked (2 needs every grain at the same z),
/// or 2 when every grain has the same z (or the source has no z), else 3. Throws InputError("--dim").
int imported_dimension(const io::ImportedState& s, std::optional<int> requested);

/// The packing and its checks. Errors (ids out of range or repeated, contacts naming unknown
/// ids, repeated pairs, coincident centres, a non-periodic boundary, grains without mass and no
/// density) throw InputError naming the file and line, or the option.
template <int D>
ImportedPacking<D> build_imported_packing(const io::ImportedState& s, const ImportSettings& settings);

extern template ImportedPacking<2> build_imported_packing<2>(const io::ImportedState&, const ImportSettings&);
extern template ImportedPacking<3> build_imported_packing<3>(const io::ImportedState&, const ImportSettings&);

}  // namespace granjam::analysis
