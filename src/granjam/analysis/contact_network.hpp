// The contact network of a packing: which contacts carry force, which grains are rattlers, the
// coordination number, force and torque balance, and the Love–Weber stress. One set of routines
// for a live engine (the protocol's static criteria) and for a packing file (granjam info).
// Definitions and defaults: docs/analysis.md.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "granjam/dynamics/love_weber.hpp"
#include "granjam/geometry/periodic_box.hpp"
#include "granjam/geometry/vec.hpp"

namespace granjam {
template <int D>
class Engine;
namespace io {
template <int D>
struct Packing;
}
}  // namespace granjam

namespace granjam::analysis {

/// Grains and their touching grain–grain contacts. Grain indices are rows of the arrays.
template <int D>
struct ContactNetwork {
  PeriodicBox<D> box;
  std::vector<Vec<D>> position;
  std::vector<double> radius;
  std::vector<std::array<std::uint32_t, 2>> pairs;  ///< (i, j), i != j
  std::vector<double> normal_force;                 ///< F_n >= 0 [N]
  std::vector<Vec<D>> tangential_force;             ///< tangential force on grain i [N]
  std::vector<std::uint8_t> sliding;                ///< 1 when at the Coulomb limit

  std::size_t grain_count() const { return position.size(); }
  std::size_t contact_count() const { return pairs.size(); }
};

/// Every touching slot of the engine's last force evaluation, grains in the engine's order,
/// contacts in slot order.
template <int D>
ContactNetwork<D> network_from_engine(const Engine<D>& e);

/// The network of a packing file (grains in file order, contacts as stored).
template <int D>
ContactNetwork<D> network_from_packing(const io::Packing<D>& p);

/// Default of --rattler-min-contacts: d + 1 for frictionless packings, 2 for frictional ones.
int default_rattler_min_contacts(int dim, double mu);

/// Default relative threshold eps of a force-bearing contact, F_n > eps <F_n>.
inline constexpr double kDefaultForceBearingThreshold = 1e-6;

struct RattlerAnalysis {
  double force_threshold = 0.0;  ///< eps <F_n> [N], <F_n> over every contact
  int min_contacts = 0;          ///< m
  std::vector<std::uint8_t> force_bearing;  ///< per contact: F_n > force_threshold
  std::vector<std::uint8_t> rattler;        ///< per grain
  std::vector<int> contacts;     ///< per grain: force-bearing contacts with other non-rattlers (0 for rattlers)
  std::vector<std::uint8_t> in_backbone;    ///< per contact: force-bearing between two non-rattlers
  std::size_t rattler_count = 0;
  std::size_t backbone_contacts = 0;  ///< contacts in the backbone
  double z = 0.0;                ///< 2 backbone_contacts / non-rattlers (0 when all rattle)
  double rattler_fraction = 0.0;
  double mean_normal_force = 0.0;  ///< <F_n> over the backbone contacts
};

/// Iterative rattler removal: grains with fewer than `min_contacts` force-bearing contacts are
/// removed together with their contacts, repeatedly, until every remaining grain has at least
/// `min_contacts`. The result does not depend on the order of removal.
RattlerAnalysis remove_rattlers(std::size_t grain_count, const std::vector<std::array<std::uint32_t, 2>>& pairs,
                                const std::vector<double>& normal_force, double eps, int min_contacts);

/// Largest net contact force and torque on a non-rattler, relative to <F_n> and to <F_n><R>
/// (means over the backbone). Torque arms are R - delta/2 (models.md, M8). Contacts of
/// rattlers count in the sums of the non-rattlers they touch.
struct BalanceResiduals {
  double force = 0.0;
  double torque = 0.0;
};
template <int D>
BalanceResiduals balance_residuals(const ContactNetwork<D>& net, const RattlerAnalysis& r);

/// Love–Weber contact stress of every contact of the network (love_weber.hpp).
template <int D>
Tensor<D> contact_stress(const ContactNetwork<D>& net);

/// Grain volume fraction of the network's box.
template <int D>
double volume_fraction(const ContactNetwork<D>& net);

}  // namespace granjam::analysis
