// The packing protocol (protocol/pack_protocol.hpp, docs/protocol.md) at small N, checked on
// the packing file it writes with computations of the test's own, independent of the code
// that produced the packing: brute-force overlaps from positions and radii, the Hertz law of
// each overlap, the Coulomb bound, per-grain force and torque sums; the isostatic count of
// frictionless packings near jamming; and a resume from a checkpoint that gives the same bits.
#include <gtest/gtest.h>

#include "support/dimensions.hpp"
#include "support/temp_dir.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <thread>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "granjam/analysis/contact_network.hpp"
#include "granjam/contact/hertz_mindlin.hpp"
#include "granjam/contact/restitution_map.hpp"
#include "granjam/dynamics/observables.hpp"
#include "granjam/dynamics/time_step_advisor.hpp"
#include "granjam/io/binary_stream.hpp"
#include "granjam/io/checksum.hpp"
#include "granjam/io/packing_file.hpp"
#include "granjam/protocol/frictionless_gas.hpp"
#include "granjam/protocol/pack_protocol.hpp"
#include "granjam/protocol/pack_run.hpp"
#include "granjam/util/errors.hpp"

namespace granjam {
namespace {

constexpr double kRadius = kDefaultRadius;

template <int D>
GasState<D> small_gas(std::size_t n, std::uint64_t seed, double phi = D == 3 ? 0.55 : 0.75) {
  GasReport report;
  GasState<D> gas = frictionless_gas<D>(std::vector<double>(n, kRadius), Material::glass(), phi, seed, report);
  EXPECT_TRUE(report.overlaps_removed);
  return gas;
}

/// Target pressure p_hat E* (times d in 2D, where pressures are forces per length).
template <int D>
double reduced_pressure(double p_hat) {
  const Material m = Material::glass();
  return p_hat * effective_moduli(m, m).youngs * (D == 2 ? 2.0 * kRadius : 1.0);
}

template <int D>
PackProtocolSettings settings(double mu, double p_hat) {
  PackProtocolSettings s;
  s.engine.material = Material::glass();
  s.engine.friction = mu;
  s.pressures = {reduced_pressure<D>(p_hat)};
  s.inertial_number = 1e-3;  // ten times the default: seconds per packing at this size
  s.criteria.rattler_min_contacts = analysis::default_rattler_min_contacts(D, mu);
  return s;
}

template <int D>
PackProtocol<D> run_to_end(PackProtocol<D> p) {
  while (!p.finished()) {
    EXPECT_FALSE(p.step_cap_reached());
    if (p.step_cap_reached()) break;
    p.advance();
  }
  return p;
}

/// Written and read back, as a user would see it.
template <int D>
io::Packing<D> through_file(const Engine<D>& e) {
  testing_support::TempDir dir;
  const std::string path = (dir.path() / "pack.h5").string();
  io::write_packing<D>(path, io::Packing<D>{e.box(), e.particles(), io::contacts_from_engine(e), {}});
  return io::read_packing<D>(path);
}

/// A resumed run against an uninterrupted one: the same steps and, bit for bit, the same grains.
template <int D>
void expect_same_bits(const PackProtocol<D>& whole, const PackProtocol<D>& resumed) {
  ASSERT_EQ(resumed.steps(), whole.steps());
  const auto& a = whole.engine().particles();
  const auto& b = resumed.engine().particles();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.position.data(), b.position.data(), a.size() * sizeof(Vec<D>)), 0);
  EXPECT_EQ(std::memcmp(a.velocity.data(), b.velocity.data(), a.size() * sizeof(Vec<D>)), 0);
  EXPECT_EQ(std::memcmp(a.angular_velocity.data(), b.angular_velocity.data(), a.size() * sizeof(Angular<D>)), 0);
  EXPECT_EQ(whole.engine().box().lengths(), resumed.engine().box().lengths());
  EXPECT_EQ(whole.engine().time_step(), resumed.engine().time_step());
}

/// The rungs' step accounts of a resumed run (format 5) against an uninterrupted one's.
template <int D>
void expect_same_step_accounts(const PackProtocol<D>& whole, const PackProtocol<D>& resumed) {
  ASSERT_EQ(whole.step_accounts().size(), resumed.step_accounts().size());
  for (std::size_t k = 0; k < whole.step_accounts().size(); ++k) {
    const RungStepAccount &a = whole.step_accounts()[k], &b = resumed.step_accounts()[k];
    EXPECT_EQ(a.compressing, b.compressing) << "rung " << k;
    EXPECT_EQ(a.at_rest, b.at_rest) << "rung " << k;
    EXPECT_EQ(a.recompressions, b.recompressions) << "rung " << k;
    EXPECT_TRUE(b.complete) << "rung " << k;
  }
}

template <typename T>
class pack_protocol : public ::testing::Test {};
TYPED_TEST_SUITE(pack_protocol, testing_support::Dimensions, testing_support::DimensionName);

TYPED_TEST(pack_protocol, gas_is_at_rest_without_overlaps_at_phi_init) {
  constexpr int D = TypeParam::value;
  const double phi = D == 3 ? 0.55 : 0.75;
  const GasState<D> gas = small_gas<D>(300, 3, phi);
  double grains = 0.0;
  for (double r : gas.particles.radius) grains += grain_volume<D>(r);
  EXPECT_NEAR(grains / gas.box.volume(), phi, 1e-12);
  const auto& x = gas.particles.position;
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(norm(gas.particles.velocity[i]), 0.0);
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      const Vec<D> d = gas.box.minimum_image(x[j] - x[i]);
      ASSERT_GT(norm(d), 2.0 * kRadius * (1.0 - kGasOverlapTolerance));
    }
  }
}

/// A mu = 0.3 packing relaxed by `method`, checked on its file: the contact list against brute
/// force, F_n against the Hertz law, Coulomb, force and torque balance per non-rattler, and the
/// kinetic-energy criterion, all recomputed here.
template <int D>
void expect_static_frictional_packing_in_file(RelaxationMethod method) {
  const double mu = 0.3;
  PackProtocolSettings s = settings<D>(mu, 1e-5);
  s.relaxation = method;
  const PackProtocol<D> p = run_to_end(PackProtocol<D>(s, small_gas<D>(300, 11)));
  ASSERT_TRUE(p.finished());
  const io::Packing<D> f = through_file(p.engine());
  const std::size_t n = f.particles.size();
  const Material m = Material::glass();
  const EffectiveModuli moduli = effective_moduli(m, m);

  // Every listed contact overlaps and every overlapping pair is listed (brute force).
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> listed;
  for (std::size_t c = 0; c < f.contacts.size(); ++c) listed[{f.contacts.pairs[c][0], f.contacts.pairs[c][1]}] = c;
  std::size_t overlapping = 0;
  std::vector<double> hertz_forces(f.contacts.size()), damped_forces(f.contacts.size());
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j) {
      const Vec<D> d = f.box.minimum_image(f.particles.position[j] - f.particles.position[i]);
      const double overlap = f.particles.radius[i] + f.particles.radius[j] - norm(d);
      const auto it = listed.find({i, j});
      if (overlap > 0.0) {
        ++overlapping;
        ASSERT_NE(it, listed.end()) << "overlapping pair " << i << ", " << j << " not listed";
        // F_n is the Hertz force of the overlap plus the Tsuji damping of the normal speed
        // (models.md M1-M3); the damping part is negligible between grains at rest.
        const double hertz = hertz_normal_force(moduli.youngs, 0.5 * kRadius, overlap);
        const Vec<D> normal = (1.0 / norm(d)) * d;
        const double normal_speed = dot(f.particles.velocity[j] - f.particles.velocity[i], normal);
        const double stiffness = 4.0 / 3.0 * moduli.youngs * std::sqrt(0.5 * kRadius * overlap);
        const double damped = std::fmax(
            0.0, hertz - damping_from_restitution(0.5) * std::sqrt(0.5 * f.particles.mass[i] * stiffness) * normal_speed);
        hertz_forces[it->second] = hertz;
        damped_forces[it->second] = damped;
        // Coulomb.
        EXPECT_LE(norm(f.contacts.tangential_force[it->second]), mu * f.contacts.normal_force[it->second] * (1 + 1e-12));
      } else {
        EXPECT_EQ(it, listed.end()) << "listed pair " << i << ", " << j << " does not overlap";
      }
    }
  EXPECT_EQ(overlapping, f.contacts.size());

  // Force and torque balance on every non-rattler, summed here from the file's forces.
  const analysis::RattlerAnalysis r =
      analysis::remove_rattlers(n, f.contacts.pairs, f.contacts.normal_force, s.criteria.force_bearing_threshold,
                                s.criteria.rattler_min_contacts);
  std::vector<Vec<D>> force(n);
  std::vector<Angular<D>> torque(n);
  double mean_fn = 0.0;
  std::size_t backbone = 0;
  for (std::size_t c = 0; c < f.contacts.size(); ++c) {
    const auto [i, j] = f.contacts.pairs[c];
    const Vec<D> d = f.box.minimum_image(f.particles.position[j] - f.particles.position[i]);
    const double dist = norm(d);
    const Vec<D> normal = (1.0 / dist) * d;
    const double overlap = f.particles.radius[i] + f.particles.radius[j] - dist;
    const Vec<D> on_i = f.contacts.tangential_force[c] - f.contacts.normal_force[c] * normal;
    force[i] += on_i;
    force[j] -= on_i;
    const Angular<D> arm_cross = cross(normal, f.contacts.tangential_force[c]);
    torque[i] += (f.particles.radius[i] - 0.5 * overlap) * arm_cross;
    torque[j] += (f.particles.radius[j] - 0.5 * overlap) * arm_cross;
    if (r.in_backbone[c]) {
      mean_fn += f.contacts.normal_force[c];
      ++backbone;
    }
  }
  ASSERT_GT(backbone, n);
  mean_fn /= static_cast<double>(backbone);
  // The Tsuji-damped Hertz force of the file's overlaps and velocities, which are half a kick
  // later than those of the force evaluation. FIRE mixes the velocities after that kick, which
  // leaves the (static) backbone at rest but changes the speeds of moving rattlers: there the
  // check holds on the backbone only.
  for (std::size_t c = 0; c < f.contacts.size(); ++c) {
    if (method == RelaxationMethod::fire && !r.in_backbone[c]) continue;
    EXPECT_NEAR(f.contacts.normal_force[c], damped_forces[c], 1e-3 * hertz_forces[c]) << "contact " << c;
  }
  // Between grains of the backbone, at rest: the Hertz force itself, to the precision of force
  // balance (a fraction of <F_n>).
  for (std::size_t c = 0; c < f.contacts.size(); ++c) {
    if (r.in_backbone[c]) {
      EXPECT_NEAR(f.contacts.normal_force[c], hertz_forces[c], s.criteria.force_tolerance * mean_fn);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (r.rattler[i]) continue;
    EXPECT_LT(norm(force[i]), s.criteria.force_tolerance * mean_fn) << "grain " << i;
    EXPECT_LT(std::sqrt(angular_dot(torque[i], torque[i])), s.criteria.torque_tolerance * mean_fn * kRadius)
        << "grain " << i;
  }
  // Kinetic energy of the non-rattlers per grain over the elastic energy per grain, from the
  // file: Hertz energy of each overlap plus the spring energy |F_t|^2 / (2 k_t), k_t = 8 G* a
  // (at rest the tangential force is the spring's).
  double kinetic = 0.0, elastic = 0.0;
  std::size_t moving = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (r.rattler[i]) continue;
    ++moving;
    kinetic += 0.5 * f.particles.mass[i] * dot(f.particles.velocity[i], f.particles.velocity[i]) +
               0.5 * sphere_moment_of_inertia(f.particles.mass[i], kRadius) *
                   angular_dot(f.particles.angular_velocity[i], f.particles.angular_velocity[i]);
  }
  for (std::size_t c = 0; c < f.contacts.size(); ++c) {
    const auto [i, j] = f.contacts.pairs[c];
    const double overlap = 2.0 * kRadius - norm(f.box.minimum_image(f.particles.position[j] - f.particles.position[i]));
    const double a = std::sqrt(0.5 * kRadius * overlap);
    elastic += hertz_normal_energy(moduli.youngs, 0.5 * kRadius, overlap) +
               dot(f.contacts.tangential_force[c], f.contacts.tangential_force[c]) / (16.0 * moduli.shear * a);
  }
  const double kinetic_ratio = kinetic / static_cast<double>(moving) / (elastic / static_cast<double>(n));
  EXPECT_LT(kinetic_ratio, s.criteria.kinetic_tolerance);
  // The reported state is the one in the file, and it met the criteria.
  const StaticState& st = p.last_result().state;
  EXPECT_TRUE(st.satisfies(s.criteria));
  EXPECT_EQ(st.contacts, f.contacts.size());
  // The pressure from the file alone, by the virial of the contact forces (Love-Weber, at rest):
  // p = sum_c |r_ij| F_n / (D V). The tangential force is normal to the branch vector r_ij and
  // adds nothing. It must meet the target, as the code's own st.pressure claims.
  double virial = 0.0, volume = 1.0;
  for (std::size_t c = 0; c < f.contacts.size(); ++c) {
    const auto [i, j] = f.contacts.pairs[c];
    virial += norm(f.box.minimum_image(f.particles.position[j] - f.particles.position[i])) * f.contacts.normal_force[c];
  }
  for (int k = 0; k < D; ++k) volume *= f.box.lengths()[k];
  const double file_pressure = virial / (D * volume);
  EXPECT_NEAR(file_pressure, s.pressures[0], s.criteria.pressure_tolerance * s.pressures[0]);
  EXPECT_NEAR(st.pressure, file_pressure, 1e-6 * file_pressure);
  EXPECT_NEAR(st.kinetic_ratio, kinetic_ratio, 0.01 * kinetic_ratio);
}

TYPED_TEST(pack_protocol, frictional_packing_in_the_file_is_static_and_obeys_the_contact_law) {
  constexpr int D = TypeParam::value;
  // Both rest phases: damped dynamics (the default with friction) and FIRE with spins (on request).
  {
    SCOPED_TRACE("damped");
    expect_static_frictional_packing_in_file<D>(RelaxationMethod::damped);
  }
  {
    SCOPED_TRACE("fire");
    expect_static_frictional_packing_in_file<D>(RelaxationMethod::fire);
  }
}

TYPED_TEST(pack_protocol, frictionless_packing_near_jamming_is_isostatic) {
  constexpr int D = TypeParam::value;
  // A bidisperse 2D packing: monodisperse disks crystallise, and a crystal is not isostatic.
  GasState<D> gas;
  if constexpr (D == 2) {
    std::vector<double> radii(300, kRadius);
    for (std::size_t i = 0; i < 150; ++i) radii[i] = 1.4 * kRadius;
    GasReport report;
    gas = frictionless_gas<D>(radii, Material::glass(), 0.75, 5, report);
  } else {
    gas = small_gas<D>(300, 5);
  }
  // Both rest phases, damped dynamics and FIRE (an energy minimiser at mu = 0), must give static,
  // isostatic packings at random close packing: phi_J = 0.639 in 3D and 0.842 for 1:1.4 disks
  // (O'Hern, Silbert, Liu & Nagel, PRE 68, 011306 (2003)), lower by up to about 0.015 at
  // N = 300, where phi_J also varies by about 0.005 from one packing to the next. The two
  // runs share the gas and the first compression, then part ways.
  const double phi_j = D == 3 ? 0.639 : 0.842;
  for (const RelaxationMethod method : {RelaxationMethod::damped, RelaxationMethod::fire}) {
    SCOPED_TRACE(method == RelaxationMethod::fire ? "fire" : "damped");
    PackProtocolSettings s = settings<D>(0.0, 1e-6);
    s.relaxation = method;
    const PackProtocol<D> p = run_to_end(PackProtocol<D>(s, gas));
    ASSERT_TRUE(p.finished());
    const StaticState& st = p.last_result().state;
    EXPECT_TRUE(st.satisfies(s.criteria));
    // Rigidity needs at least D (N' - 1) + 1 contacts among the N' non-rattlers; near jamming
    // there are hardly more: z = 2D up to a fraction of a contact per grain.
    const double non_rattlers = (1.0 - st.rattler_fraction) * 300.0;
    EXPECT_GE(st.z, 2.0 * (D * (non_rattlers - 1.0) + 1.0) / non_rattlers - 1e-12);
    EXPECT_LT(st.z, 2.0 * D + 0.25);
    EXPECT_GT(st.phi, phi_j - 0.02);
    EXPECT_LT(st.phi, phi_j + 0.005);
  }
}

TYPED_TEST(pack_protocol, resume_inside_a_fire_relaxation_ends_with_the_same_bits) {
  constexpr int D = TypeParam::value;
  const GasState<D> gas = small_gas<D>(200, 8);
  for (const double mu : {0.0, 0.3}) {  // FIRE on velocities alone, and with spins and springs
    SCOPED_TRACE(mu);
    PackProtocolSettings s = settings<D>(mu, 1e-5);
    s.relaxation = RelaxationMethod::fire;
    const PackProtocol<D> whole = run_to_end(PackProtocol<D>(s, gas));

    PackProtocol<D> first(s, gas);
    while (!first.finished() && first.progress().stage != PackStage::relaxation) first.advance();
    for (int k = 0; k < 3 && !first.finished(); ++k) first.advance();  // into FIRE's run
    ASSERT_FALSE(first.finished());
    ASSERT_EQ(first.progress().stage, PackStage::relaxation);
    const PackProtocol<D> resumed = run_to_end(PackProtocol<D>::resume(s, first.checkpoint()));

    expect_same_bits(whole, resumed);
    expect_same_step_accounts(whole, resumed);
  }
}

TYPED_TEST(pack_protocol, resumed_checkpoint_ends_with_the_same_bits) {
  constexpr int D = TypeParam::value;
  const PackProtocolSettings s = settings<D>(0.5, 1e-5);
  const GasState<D> gas = small_gas<D>(300, 21);
  const PackProtocol<D> whole = run_to_end(PackProtocol<D>(s, gas));

  PackProtocol<D> first(s, gas);
  for (int k = 0; k < 150 && !first.finished(); ++k) first.advance();
  ASSERT_FALSE(first.finished());
  const std::string bytes = first.checkpoint();
  const PackProtocol<D> resumed = run_to_end(PackProtocol<D>::resume(s, bytes));

  expect_same_bits(whole, resumed);
  expect_same_step_accounts(whole, resumed);
  EXPECT_EQ(whole.last_result().state.z, resumed.last_result().state.z);
}

// Where the steps went: each rung's account, kept by the protocol, against a tally the test keeps
// from outside, interval by interval (the box's strain rate and the stage after each advance()),
// and every step of the run in exactly one rung's account. A --jamming ladder at mu = 0 near
// jamming, where the rest stage does go back to compression.
TYPED_TEST(pack_protocol, step_accounts_match_a_tally_of_the_intervals) {
  constexpr int D = TypeParam::value;
  PackProtocolSettings s = settings<D>(0.0, 3e-7);
  s.pressures = {reduced_pressure<D>(3e-7), reduced_pressure<D>(1e-6)};
  s.compression_only = true;
  PackProtocol<D> p(s, small_gas<D>(120, 9));
  std::vector<RungStepAccount> tally(1);
  PackStage last = PackStage::compression;
  while (!p.finished()) {
    ASSERT_FALSE(p.step_cap_reached());
    const bool rung_done = p.advance();
    const PackProgress g = p.progress();
    // A finished rung ends in a rest interval (the static check needs a box at rest); then the
    // next rung has begun, in compression.
    const PackStage stage = rung_done ? PackStage::relaxation : g.stage;
    RungStepAccount& t = tally.back();
    if (last == PackStage::relaxation && stage == PackStage::compression) ++t.recompressions;
    (g.strain_rate != 0.0 ? t.compressing : t.at_rest) += s.control_interval;
    last = stage;
    if (rung_done) {
      tally.emplace_back();
      last = PackStage::compression;
    }
  }
  tally.pop_back();
  ASSERT_EQ(p.step_accounts().size(), s.pressures.size());
  ASSERT_EQ(tally.size(), s.pressures.size());
  std::uint64_t previous = 0, counted = 0, recompressions = 0;
  for (std::size_t k = 0; k < tally.size(); ++k) {
    SCOPED_TRACE(::testing::Message() << "rung " << k);
    const RungStepAccount& a = p.step_accounts()[k];
    EXPECT_EQ(a.compressing, tally[k].compressing);
    EXPECT_EQ(a.at_rest, tally[k].at_rest);
    EXPECT_EQ(a.recompressions, tally[k].recompressions);
    EXPECT_TRUE(a.complete);
    EXPECT_EQ(a.compressing + a.at_rest, p.results()[k].steps - previous);
    EXPECT_GT(a.compressing, 0u);
    EXPECT_GT(a.at_rest, 0u);
    previous = p.results()[k].steps;
    counted += a.compressing + a.at_rest;
    recompressions += a.recompressions;
  }
  EXPECT_EQ(counted, p.steps());
  EXPECT_GT(recompressions, 0u);  // near jamming the first rung goes back to compression
}

// The tail of a format-5 checkpoint written before any rung has finished: the step accounts (a
// count of finished rungs, 0, then the current rung's three counters and its flag), then the
// SHA-256 of all the bytes before it. Older formats are these bytes shorter.
constexpr std::size_t kStepAccounts = 8 + 3 * 8 + 1;
constexpr std::size_t kDigest = 32;

// Checkpoints of formats 1 to 3 still resume: made here from a format-4 checkpoint by the older
// layouts. Format 3 lacks the gas's origin; format 2 also the trailing wall-clock seconds; format 1
// also the relaxation setting in its fingerprint and FIRE's fields. Under damped relaxation FIRE's state is never used, so both
// runs must end with the bits of an uninterrupted one.
TEST(pack_protocol_resume, format_1_2_and_3_checkpoints_resume_with_the_same_bits) {
  PackProtocolSettings s = settings<3>(0.5, 1e-5);
  s.gas_origin = "--n 200 --seed 4";
  const GasState<3> gas = small_gas<3>(200, 4);
  const PackProtocol<3> whole = run_to_end(PackProtocol<3>(s, gas));
  PackProtocol<3> first(s, gas);
  for (int k = 0; k < 100; ++k) first.advance();
  ASSERT_FALSE(first.finished());
  const std::string v5 = first.checkpoint(12.5);
  const std::string magic5 = "granjam pack checkpoint, format 5";
  const std::size_t header = 8 + magic5.size() + 4 + 8 + s.fingerprint().size() + 8 + s.gas_origin.size();
  ASSERT_EQ(v5.substr(8, magic5.size()), magic5);
  constexpr std::size_t kWallField = 8;
  constexpr std::size_t kFireFields = 1 + 4 * 8;  // active flag, alpha, step factor, two counters
  ASSERT_TRUE(first.results().empty());
  const std::string body = v5.substr(header, v5.size() - header - kStepAccounts - kDigest);
  // Format 4: format 5 without the digest.
  io::BinaryWriter v4w;
  v4w.put_string("granjam pack checkpoint, format 4");
  v4w.put<std::int32_t>(3);
  v4w.put_string(s.fingerprint());
  v4w.put_string(s.gas_origin);
  const std::string v4 = v4w.bytes() + body;
  ASSERT_EQ(v4.substr(8 + magic5.size()), v5.substr(8 + magic5.size(), v4.size() - 8 - magic5.size()));
  expect_same_bits(whole, run_to_end(PackProtocol<3>::resume(s, v5)));
  // Format 3: no gas origin (it resumes under any, as before).
  io::BinaryWriter v3;
  v3.put_string("granjam pack checkpoint, format 3");
  v3.put<std::int32_t>(3);
  v3.put_string(s.fingerprint());
  const std::string bytes3 = v3.bytes() + body;
  PackProtocolSettings other_gas = s;
  other_gas.gas_origin = "--n 200 --seed 5";
  expect_same_bits(whole, run_to_end(PackProtocol<3>::resume(other_gas, bytes3)));
  EXPECT_EQ(PackProtocol<3>::resume(s, bytes3).wall_seconds_before_resume(), 12.5);
  // Format 4 resumes only under the gas it was made from; its step accounts count from the resume.
  const PackProtocol<3> resumed4 = run_to_end(PackProtocol<3>::resume(s, v4));
  expect_same_bits(whole, resumed4);
  ASSERT_EQ(resumed4.step_accounts().size(), whole.step_accounts().size());
  EXPECT_FALSE(resumed4.step_accounts()[0].complete);
  EXPECT_EQ(resumed4.step_accounts()[0].compressing + resumed4.step_accounts()[0].at_rest, whole.steps() - 100 * s.control_interval);
  EXPECT_TRUE(whole.step_accounts()[0].complete);
  EXPECT_THROW((void)PackProtocol<3>::resume(other_gas, v4), InputError);
  io::BinaryWriter v2;
  v2.put_string("granjam pack checkpoint, format 2");
  v2.put<std::int32_t>(3);
  v2.put_string(s.fingerprint());
  const std::string bytes2 = v2.bytes() + body.substr(0, body.size() - kWallField);
  const PackProtocol<3> resumed2 = run_to_end(PackProtocol<3>::resume(s, bytes2));
  expect_same_bits(whole, resumed2);
  EXPECT_EQ(PackProtocol<3>::resume(s, bytes2).wall_seconds_before_resume(), 0.0);
  io::BinaryWriter v1;
  v1.put_string("granjam pack checkpoint, format 1");
  v1.put<std::int32_t>(3);
  v1.put_string(s.fingerprint(false));
  const std::string bytes1 = v1.bytes() + body.substr(0, body.size() - kWallField - kFireFields);
  const PackProtocol<3> resumed1 = run_to_end(PackProtocol<3>::resume(s, bytes1));
  expect_same_bits(whole, resumed1);
  // No reader takes another format's bytes for its own.
  EXPECT_THROW((void)PackProtocol<3>::resume(s, v4.substr(0, v4.size() - kWallField)), InputError);
  EXPECT_THROW((void)PackProtocol<3>::resume(s, bytes3.substr(0, bytes3.size() - kWallField)), InputError);
  EXPECT_THROW((void)PackProtocol<3>::resume(s, bytes2 + std::string(kWallField, '\0')), InputError);
}

/// The message of the InputError that resuming `bytes` throws ("" if it resumes).
static std::string resume_refusal(const PackProtocolSettings& s, const std::string& bytes) {
  try {
    (void)PackProtocol<3>::resume(s, bytes);
  } catch (const InputError& e) {
    EXPECT_EQ(e.parameter(), "--resume");
    return e.what();
  }
  return "";
}

// A format-5 checkpoint ends with the SHA-256 of its bytes (FIPS 180-4, io/checksum.hpp): one
// flipped bit anywhere, in the state or in the digest, or a cut, is refused as damage. Before,
// a flipped byte in a position resumed without complaint. Bytes that do not begin as a checkpoint
// are called that, not damaged.
TEST(pack_protocol_resume, a_changed_or_cut_checkpoint_is_refused) {
  const PackProtocolSettings s = settings<3>(0.5, 1e-5);
  PackProtocol<3> first(s, small_gas<3>(200, 4));
  for (int k = 0; k < 20; ++k) first.advance();
  const std::string bytes = first.checkpoint(3.0);
  ASSERT_EQ(resume_refusal(s, bytes), "");
  // The digest is the SHA-256 of all that comes before it, as written out by the hash alone.
  EXPECT_EQ(io::sha256_hex(bytes.substr(0, bytes.size() - kDigest)),
            [&] {
              std::string hex;
              for (std::size_t k = bytes.size() - kDigest; k < bytes.size(); ++k)
                hex += fmt::format("{:02x}", static_cast<unsigned char>(bytes[k]));
              return hex;
            }());
  for (const std::size_t at : {std::size_t{100}, bytes.size() / 2, bytes.size() - 40, bytes.size() - 1}) {
    std::string flipped = bytes;
    flipped[at] = static_cast<char>(flipped[at] ^ 0x10);
    EXPECT_NE(resume_refusal(s, flipped).find("SHA-256 does not match"), std::string::npos) << at;
  }
  EXPECT_NE(resume_refusal(s, bytes.substr(0, bytes.size() - 7)).find("damaged"), std::string::npos);
  for (const std::string& foreign : {std::string("not a checkpoint at all, just text"), std::string(),
                                     std::string(4096, '\xff'), bytes.substr(0, 20)})
    EXPECT_NE(resume_refusal(s, foreign).find("not a granjam pack checkpoint"), std::string::npos);
}

// A run stopped by its step budget resumes with a larger one (it was refused: max_steps was part of
// the fingerprint) and ends with the bits of a run that had the larger budget from the start; a
// checkpoint written before, whose fingerprint holds "max N", resumes the same way.
TEST(pack_protocol_resume, a_larger_step_budget_resumes_with_the_same_bits) {
  PackProtocolSettings s = settings<3>(0.3, 3e-5);  // about 1 MPa: a few 10^4 steps at this size
  const GasState<3> gas = small_gas<3>(120, 6);
  const PackProtocol<3> whole = run_to_end(PackProtocol<3>(s, gas));
  PackProtocolSettings small_budget = s;
  small_budget.max_steps = whole.steps() / 2;
  PackProtocol<3> capped(small_budget, gas);
  while (!capped.finished() && !capped.step_cap_reached()) capped.advance();
  ASSERT_TRUE(capped.step_cap_reached());
  ASSERT_FALSE(capped.finished());
  const std::string bytes = capped.checkpoint();
  expect_same_bits(whole, run_to_end(PackProtocol<3>::resume(s, bytes)));

  // The same checkpoint with the fingerprint of before: " max N" after the check interval.
  const std::string magic = "granjam pack checkpoint, format 4";
  const std::string fingerprint = small_budget.fingerprint();
  const std::size_t header = 8 + magic.size() + 4 + 8 + fingerprint.size();
  ASSERT_EQ(bytes.substr(header - fingerprint.size(), fingerprint.size()), fingerprint);
  std::string legacy = fingerprint;
  const std::string check = fmt::format("check {} ", s.check_interval);
  ASSERT_NE(legacy.find(check), std::string::npos);
  legacy.insert(legacy.find(check) + check.size(), fmt::format("max {} ", small_budget.max_steps));
  io::BinaryWriter old;
  old.put_string(magic);
  old.put<std::int32_t>(3);
  old.put_string(legacy);
  // Format 4 (its magic above): without format 5's step accounts and digest.
  ASSERT_TRUE(capped.results().empty());
  const std::string legacy_bytes =
      old.bytes() + bytes.substr(header, bytes.size() - header - kStepAccounts - kDigest);
  expect_same_bits(whole, run_to_end(PackProtocol<3>::resume(s, legacy_bytes)));
  // Its other fields are still compared.
  PackProtocolSettings other = s;
  other.controller_gain = 2.0;
  EXPECT_THROW((void)PackProtocol<3>::resume(other, legacy_bytes), InputError);
}

// The checkpoint carries the run's wall-clock seconds so far, so that a resumed run reports the
// time of all its legs; the number is not part of the state and leaves the bits alone.
TEST(pack_protocol_resume, wall_seconds_travel_with_the_checkpoint) {
  const PackProtocolSettings s = settings<3>(0.5, 1e-5);
  PackProtocol<3> fresh(s, small_gas<3>(200, 4));
  EXPECT_EQ(fresh.wall_seconds_before_resume(), 0.0);
  for (int k = 0; k < 20; ++k) fresh.advance();
  const PackProtocol<3> resumed = PackProtocol<3>::resume(s, fresh.checkpoint(4321.25));
  EXPECT_EQ(resumed.wall_seconds_before_resume(), 4321.25);
  EXPECT_EQ(resumed.checkpoint(4321.25), fresh.checkpoint(4321.25));
  EXPECT_NE(resumed.checkpoint(1.0), fresh.checkpoint(4321.25));
  // A negative or non-finite total (a damaged file, or a caller's bug) is refused, not reported.
  for (const double bad : {-1.0, std::nan(""), std::numeric_limits<double>::infinity()})
    EXPECT_THROW((void)PackProtocol<3>::resume(s, fresh.checkpoint(bad)), InputError) << bad;
}

// A resumed run's progress line counts the earlier legs in its elapsed time, and rates only the
// steps of this process: the first line after a resume once reported all the run's steps over
// two seconds (millions of steps/s).
TEST(pack_progress_meter, a_resumed_run_rates_only_its_own_steps) {
  using Clock = std::chrono::steady_clock;
  const PackProtocolSettings s = settings<3>(0.5, 1e-5);
  PackProtocol<3> fresh(s, small_gas<3>(200, 4));
  for (int k = 0; k < 40; ++k) fresh.advance();
  PackProtocol<3> resumed = PackProtocol<3>::resume(s, fresh.checkpoint(500.0));
  const std::uint64_t steps_at_resume = resumed.steps();
  PackProgressMeter meter(0.0);
  meter.resumed(resumed.wall_seconds_before_resume(), steps_at_resume);
  const auto after_start = Clock::now();
  resumed.advance();
  resumed.advance();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const double lower_bound_seconds = std::chrono::duration<double>(Clock::now() - after_start).count();
  const std::optional<PackProgressLine> line = meter.poll(resumed, 1);
  ASSERT_TRUE(line.has_value());
  const auto own_steps = static_cast<double>(resumed.steps() - steps_at_resume);
  ASSERT_GT(own_steps, 0.0);
  ASSERT_GT(steps_at_resume, 10 * (resumed.steps() - steps_at_resume));
  EXPECT_LE(line->steps_per_second, own_steps / lower_bound_seconds);
  EXPECT_GE(line->elapsed, 500.0 + lower_bound_seconds);
  const double this_process = meter.elapsed_this_process();  // read first: the clock moves on
  EXPECT_GE(meter.elapsed(), 500.0 + this_process);
}

// While a rung relaxes, the progress line's ETA comes from the decay of KE/U to the kinetic
// tolerance (protocol/log_trend_eta.hpp); before, a relaxing run said only "relaxing".
TEST(pack_progress_meter, a_relaxing_rung_gets_an_eta_from_the_kinetic_decay) {
  const PackProtocolSettings s = settings<3>(0.3, 1e-5);
  PackProtocol<3> p(s, small_gas<3>(200, 4));
  while (!p.finished() && p.progress().stage != PackStage::relaxation) p.advance();
  ASSERT_EQ(p.progress().stage, PackStage::relaxation);
  PackProgressMeter meter(0.0);
  int lines = 0, with_eta = 0;
  while (!p.finished() && p.progress().stage == PackStage::relaxation && lines < 400) {
    p.advance();
    const std::optional<PackProgressLine> line = meter.poll(p, 1);
    ASSERT_TRUE(line.has_value());
    ++lines;
    if (line->at.stage != PackStage::relaxation || !line->eta_seconds) continue;
    ++with_eta;
    EXPECT_TRUE(std::isfinite(*line->eta_seconds) && *line->eta_seconds > 0.0) << *line->eta_seconds;
    EXPECT_GT(line->at.kinetic_ratio, s.criteria.kinetic_tolerance);
  }
  EXPECT_GT(with_eta, 0) << lines << " relaxation lines";
}

// While the gas is compressed, the ETA is the windowed trend of ln p to the target. Once the
// window holds a few lines every line has one, and each is within a factor 4 of the steps the
// compression then takes, the median within a factor 2 (the controller slows as p nears the
// target, so late estimates are low). The two-point rate of the last interval that it replaced
// fails both on the same lines: this small gas's pressure falls between some lines (no
// estimate, "unknown") and its estimate is off by up to a factor 10 on others.
TEST(pack_progress_meter, a_compression_gets_an_eta_from_the_trend_of_ln_p) {
  const PackProtocolSettings s = settings<3>(0.3, 1e-5);
  PackProtocol<3> p(s, small_gas<3>(200, 4));
  PackProgressMeter meter(0.0);
  // A line every 8 control intervals (400 steps), so that the window spans most of this short
  // compression, as 30 lines of 2 s span a minute of an N = 10,000 one.
  struct Estimate {
    std::uint64_t step;
    double fitted, two_point;  // steps left: the meter's, and from the last interval's rate alone
  };
  std::vector<Estimate> estimates;
  std::size_t loaded_lines = 0;  // consecutive compression lines with p > 0
  std::uint64_t last_step = 0;
  double last_pressure = 0.0;
  for (int k = 1; !p.finished() && p.progress().stage == PackStage::compression; ++k) {
    p.advance();
    if (k % 8 != 0) continue;
    const std::optional<PackProgressLine> line = meter.poll(p, 1);
    ASSERT_TRUE(line.has_value());
    const PackProgress& g = line->at;
    if (g.stage != PackStage::compression) break;
    loaded_lines = g.pressure > 0.0 ? loaded_lines + 1 : 0;
    if (loaded_lines > LogTrendEta::kMinSamples + 1) {
      ASSERT_TRUE(line->eta_seconds.has_value()) << "step " << g.steps;
      EXPECT_TRUE(std::isfinite(*line->eta_seconds) && *line->eta_seconds > 0.0) << *line->eta_seconds;
      const double rate = std::log(g.pressure / last_pressure) / static_cast<double>(g.steps - last_step);
      estimates.push_back({g.steps, *line->eta_seconds * line->steps_per_second,
                           rate > 0.0 ? std::log(g.target_pressure / g.pressure) / rate : 1e300});
    }
    last_step = g.steps;
    last_pressure = g.pressure;
  }
  ASSERT_EQ(p.progress().stage, PackStage::relaxation);
  ASSERT_GT(estimates.size(), 20u);
  const std::uint64_t end = p.progress().steps;
  std::vector<double> ratios;
  double worst_two_point = 1.0;
  for (const Estimate& e : estimates) {
    const auto actual = static_cast<double>(end - e.step);
    ratios.push_back(e.fitted / actual);
    EXPECT_GT(e.fitted, actual / 4.0) << "at step " << e.step << " of " << end;
    EXPECT_LT(e.fitted, actual * 4.0) << "at step " << e.step << " of " << end;
    worst_two_point = std::max({worst_two_point, e.two_point / actual, actual / e.two_point});
  }
  std::sort(ratios.begin(), ratios.end());
  EXPECT_GT(ratios[ratios.size() / 2], 0.5);
  EXPECT_LT(ratios[ratios.size() / 2], 2.0);
  EXPECT_GT(worst_two_point, 4.0);  // the old estimate misses the bounds on these very lines
}

TEST(pack_protocol_resume, other_settings_or_damaged_bytes_are_rejected) {
  const PackProtocolSettings s = settings<3>(0.3, 1e-5);
  PackProtocol<3> p(s, small_gas<3>(200, 2));
  p.advance();
  const std::string bytes = p.checkpoint();
  PackProtocolSettings other = s;
  other.engine.friction = 0.5;
  EXPECT_THROW((void)PackProtocol<3>::resume(other, bytes), InputError);
  // The message names the setting that differs, with both values ("other settings" before).
  const auto message = [&](const PackProtocolSettings& t) {
    try {
      (void)PackProtocol<3>::resume(t, bytes);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("resumed");
  };
  EXPECT_NE(message(other).find("written with --mu 0.3, not 0.5"), std::string::npos) << message(other);
  other = s;
  other.inertial_number = 2e-3;
  EXPECT_NE(message(other).find("--inertial-number 0.001, not 0.002"), std::string::npos) << message(other);
  other = s;
  other.background_damping = 10.0;
  EXPECT_NE(message(other).find("--background-damping the default, not 10"), std::string::npos) << message(other);
  other = s;
  other.pressures = {2.0 * s.pressures[0]};
  EXPECT_NE(message(other).find("--pressure "), std::string::npos) << message(other);
  other.compression_only = true;  // the first field that differs: --jamming
  EXPECT_NE(message(other).find("--jamming false, not true"), std::string::npos) << message(other);
  other = s;
  other.max_steps = 7;  // a budget, not a setting of the trajectory
  EXPECT_EQ(message(other), "resumed");
  EXPECT_THROW((void)PackProtocol<3>::resume(s, bytes.substr(0, bytes.size() / 2)), InputError);
  EXPECT_THROW((void)PackProtocol<2>::resume(s, bytes), InputError);
}

// --time-step: the engine integrates with exactly the given dt from the first interval on, and a
// dt that resolves the loaded contacts in fewer than kMinStepsPerOscillation steps stops the run
// with a message naming the option. The advisor's dt at the end of an advised run is t_k / 50 of
// the loaded packing (the oscillation bound, checked against the advice of its overlap), so 8
// times it gives t_k / dt = 6.25 steps by the time the packing carries the target pressure, while
// velocity Verlet is still stable there (omega dt = 0.5 < 2).
TEST(pack_protocol_time_step, a_fixed_step_is_used_and_too_coarse_a_step_stops_the_run) {
  PackProtocolSettings s = settings<3>(0.3, 1e-5);
  const GasState<3> gas = small_gas<3>(200, 5);
  const PackProtocol<3> advised = run_to_end(PackProtocol<3>(s, gas));
  ASSERT_TRUE(advised.finished());
  const double advised_dt = advised.engine().time_step();
  const TimeStepAdvice advice =
      advise_time_step(Material::glass(), kRadius, 0.0, max_overlap(advised.engine()));
  ASSERT_NEAR(advised_dt, advice.oscillation_time / kStepsPerCollision, 1e-3 * advised_dt);

  s.time_step = 0.5 * advised_dt;
  PackProtocol<3> fine(s, gas);
  fine.advance();
  EXPECT_EQ(fine.engine().time_step(), 0.5 * advised_dt);
  EXPECT_NE(fine.checkpoint().find(" dt "), std::string::npos);  // part of the settings a resume must match
  EXPECT_THROW((void)PackProtocol<3>::resume(settings<3>(0.3, 1e-5), fine.checkpoint()), InputError);

  s.time_step = 8.0 * advised_dt;
  s.max_steps = 4 * advised.steps();  // without the check the run goes on, far slower than the advised one
  PackProtocol<3> coarse(s, gas);
  try {
    while (!coarse.finished() && !coarse.step_cap_reached()) coarse.advance();
    ADD_FAILURE() << "a step of 8 times the advisor's ran on to step " << coarse.steps();
  } catch (const BlowUpError& e) {
    EXPECT_NE(std::string(e.what()).find("--time-step"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("step "), std::string::npos) << e.what();
  }
}

// FIRE scales the step by up to 5 (docs/protocol.md, section 3). Under the advisor that stays
// within t_k / 10 (5 dt_a <= 5 t_k / 50); with --time-step DT it is capped at t_k /
// kMinStepsPerOscillation of the interval's stiffest contact. Here DT = 4 dt_a of the final
// packing: the guard lets it pass (t_k / DT = 12.5), and FIRE's scaling alone would take the
// step to 20 dt_a = t_k / 2.5. Checked against the advice of the overlaps after each interval
// (which moved a little within it: 2 % allowed).
TEST(pack_protocol_time_step, fire_under_a_fixed_step_keeps_the_oscillation_bound) {
  PackProtocolSettings s = settings<3>(0.0, 1e-4);
  s.relaxation = RelaxationMethod::fire;
  const GasState<3> gas = small_gas<3>(200, 5);
  const PackProtocol<3> advised = run_to_end(PackProtocol<3>(s, gas));
  ASSERT_TRUE(advised.finished());
  const double dt_a = advise_time_step(Material::glass(), kRadius, 0.0, max_overlap(advised.engine())).time_step;
  s.time_step = 4.0 * dt_a;
  PackProtocol<3> fixed(s, gas);
  double worst = 0.0, largest = 0.0;
  while (!fixed.finished() && !fixed.step_cap_reached()) {
    fixed.advance();
    const double t_k = advise_time_step(Material::glass(), kRadius, 0.0, max_overlap(fixed.engine())).oscillation_time;
    worst = std::fmax(worst, fixed.engine().time_step() * kMinStepsPerOscillation / t_k);
    largest = std::fmax(largest, fixed.engine().time_step());
  }
  EXPECT_TRUE(fixed.finished());
  EXPECT_GT(largest, 1.1 * *s.time_step);  // FIRE did scale the step up, so the cap was what held it
  EXPECT_LE(worst, 1.02);
}

TEST(pack_protocol_settings, bad_values_name_their_option) {
  auto expect_option = [](PackProtocolSettings s, const std::string& option) {
    try {
      s.validate();
      ADD_FAILURE() << "no error for " << option;
    } catch (const InputError& e) {
      EXPECT_EQ(e.parameter(), option);
    }
  };
  PackProtocolSettings s = settings<3>(0.3, 1e-5);
  PackProtocolSettings bad = s;
  bad.pressures = {-1.0};
  expect_option(bad, "--pressure");
  bad = s;
  bad.pressures = {2e5, 1e5};
  expect_option(bad, "--pressure");
  // Under --jamming the targets are the ladder's: --ladder 2,1 and 1,nan had named --pressure.
  bad.compression_only = true;
  expect_option(bad, "--ladder");
  bad.pressures = {1e5, std::nan("")};
  expect_option(bad, "--ladder");
  bad = s;
  bad.inertial_number = 0.0;
  expect_option(bad, "--inertial-number");
  // 1e300 had made the time step 0 and been blamed on --time-step.
  for (const double too_fast : {0.2, 1e300}) {
    bad.inertial_number = too_fast;
    expect_option(bad, "--inertial-number");
  }
  bad.inertial_number = kMaxInertialNumber;
  EXPECT_NO_THROW(bad.validate());
  bad = s;
  bad.check_interval = 75;
  expect_option(bad, "--check-interval");
  bad = s;
  bad.engine.friction = -1.0;
  expect_option(bad, "--mu");
  bad = s;
  bad.time_step = 0.0;
  expect_option(bad, "--time-step");
  bad.time_step = std::numeric_limits<double>::infinity();
  expect_option(bad, "--time-step");
}

// The pressure bound (docs/protocol.md, "Pressure bound"): targets whose Hertz overlap would pass
// the blow-up limit are refused naming their option, before any work; the pressures the project
// uses pass. --pressure 1e300 and 2D 2e4 N/m had passed and blown up.
TEST(pack_protocol_settings, target_pressures_stay_within_the_overlap_bound) {
  PackOptions o;
  o.material = Material::glass();
  o.n = 200;
  const auto refused_as = [](const PackOptions& opts) {
    try {
      (void)validated_pack_settings(opts);
      return std::string();
    } catch (const InputError& e) {
      return e.parameter();
    }
  };
  // The bound in closed form: <delta>/R = 0.05 at p_hat = 0.05^1.5 x 2.2 / (3 sqrt(2) pi) = 1.84e-3.
  const double blow_up = EngineSettings{}.max_overlap_fraction;
  EXPECT_NEAR(max_target_pressure(o, blow_up) / pressure_scale(o), 1.8446e-3, 1e-6);
  EXPECT_NEAR(mean_hertz_overlap(max_target_pressure(o, blow_up) / pressure_scale(o)), 0.5 * blow_up, 1e-12);
  for (const double p : {500e3, 1500e3, 6e7}) {
    o.pressure = p;
    EXPECT_EQ(refused_as(o), "") << p;
  }
  for (const double p : {7e7, 1e300}) {
    o.pressure = p;
    EXPECT_EQ(refused_as(o), "--pressure") << p;
  }
  PackOptions lammps = o;  // the LAMMPS comparison: 1 MPa at E = 70 GPa
  lammps.material = Material{70e9, 0.2, 2500.0};
  lammps.pressure = 1e6;
  EXPECT_EQ(refused_as(lammps), "");
  PackOptions two = o;
  two.dim = 2;
  two.n = 100;
  two.pressure = 2e4;
  EXPECT_EQ(refused_as(two), "--pressure");
  two.pressure = 6e3;  // static at N = 100 (largest overlap 0.073 R)
  EXPECT_EQ(refused_as(two), "");
  PackOptions jam = o;
  jam.pressure.reset();
  jam.jamming = true;
  for (const int dim : {2, 3}) {
    jam.dim = dim;
    jam.ladder.clear();  // the default ladder, up to 1e-5 E* (d)
    EXPECT_EQ(refused_as(jam), "") << dim;
  }
  jam.dim = 2;
  jam.ladder = {1.09, 3.63, 10.9, 36.3};  // the project's 2D ladder [N/m]
  EXPECT_EQ(refused_as(jam), "");
  jam.ladder = {1.0, 10.0, 1e5};
  EXPECT_EQ(refused_as(jam), "--ladder");
}

}  // namespace
}  // namespace granjam
