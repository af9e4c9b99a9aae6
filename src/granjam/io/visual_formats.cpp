#include "granjam/io/visual_formats.hpp"

#include <algorithm>
#include <array>
#include <vector>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "granjam/io/atomic_file.hpp"

namespace granjam::io {
namespace {

/// The coordinates of a grain position in 3D (z = 0 in 2D).
template <int D>
std::array<double, 3> xyz(const Vec<D>& x) {
  if constexpr (D == 3)
    return {x[0], x[1], x[2]};
  else
    return {x[0], x[1], 0.0};
}

}  // namespace

template <int D>
void write_extended_xyz(const std::string& path, const PeriodicBox<D>& box, const Particles<D>& p) {
  write_file_atomically(path, [&](std::ostream& os) {
    const double lz = D == 3 ? box.lengths()[D - 1] : 2.0 * p.max_radius();
    fmt::print(os, "{}\nLattice=\"{:.17g} 0 0 0 {:.17g} 0 0 0 {:.17g}\" "
                   "Properties=id:I:1:pos:R:3:radius:R:1:velocity:R:3 pbc=\"T T {}\"\n",
               p.size(), box.lengths()[0], box.lengths()[1], lz, D == 3 ? "T" : "F");
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto x = xyz<D>(p.position[i]);
      const auto v = xyz<D>(p.velocity[i]);
      fmt::print(os, "{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", p.id[i] + 1, x[0], x[1], x[2],
                 p.radius[i], v[0], v[1], v[2]);
    }
  });
}

template <int D>
void write_vtk(const std::string& path, const PeriodicBox<D>& box, const Particles<D>& p) {
  write_file_atomically(path, [&](std::ostream& os) {
    const std::size_t n = p.size();
    fmt::print(os, "# vtk DataFile Version 3.0\ngranjam grains, box {:.17g} x {:.17g}{}\nASCII\nDATASET POLYDATA\n",
               box.lengths()[0], box.lengths()[1], D == 3 ? fmt::format(" x {:.17g}", box.lengths()[D - 1]) : "");
    fmt::print(os, "POINTS {} double\n", n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto x = xyz<D>(p.position[i]);
      fmt::print(os, "{:.17g} {:.17g} {:.17g}\n", x[0], x[1], x[2]);
    }
    fmt::print(os, "VERTICES {} {}\n", n, 2 * n);
    for (std::size_t i = 0; i < n; ++i) fmt::print(os, "1 {}\n", i);
    fmt::print(os, "POINT_DATA {}\nSCALARS radius double 1\nLOOKUP_TABLE default\n", n);
    for (std::size_t i = 0; i < n; ++i) fmt::print(os, "{:.17g}\n", p.radius[i]);
    fmt::print(os, "SCALARS id int 1\nLOOKUP_TABLE default\n");
    for (std::size_t i = 0; i < n; ++i) fmt::print(os, "{}\n", p.id[i] + 1);
    fmt::print(os, "VECTORS velocity double\n");
    for (std::size_t i = 0; i < n; ++i) {
      const auto v = xyz<D>(p.velocity[i]);
      fmt::print(os, "{:.17g} {:.17g} {:.17g}\n", v[0], v[1], v[2]);
    }
  });
}

template <int D>
void write_lammps_dump(const std::string& path, const PeriodicBox<D>& box, const Particles<D>& p, long long timestep) {
  write_file_atomically(path, [&](std::ostream& os) {
    const std::size_t n = p.size();
    const double z_half = p.max_radius();
    fmt::print(os, "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\n", timestep, n);
    fmt::print(os, "ITEM: BOX BOUNDS pp pp {}\n0 {:.17g}\n0 {:.17g}\n", D == 3 ? "pp" : "ff", box.lengths()[0],
               box.lengths()[1]);
    if constexpr (D == 3)
      fmt::print(os, "0 {:.17g}\n", box.lengths()[2]);
    else
      fmt::print(os, "{:.17g} {:.17g}\n", -z_half, z_half);
    fmt::print(os, "ITEM: ATOMS id type x y z radius vx vy vz omegax omegay omegaz\n");
    for (std::size_t i : p.id_order()) {
      const auto x = xyz<D>(p.position[i]);
      const auto v = xyz<D>(p.velocity[i]);
      std::array<double, 3> w{};
      if constexpr (D == 3)
        w = {p.angular_velocity[i][0], p.angular_velocity[i][1], p.angular_velocity[i][2]};
      else
        w = {0.0, 0.0, p.angular_velocity[i]};
      fmt::print(os, "{} 1 {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n",
                 p.id[i] + 1, x[0], x[1], x[2], p.radius[i], v[0], v[1], v[2], w[0], w[1], w[2]);
    }
  });
}

template void write_lammps_dump<2>(const std::string&, const PeriodicBox<2>&, const Particles<2>&, long long);
template void write_lammps_dump<3>(const std::string&, const PeriodicBox<3>&, const Particles<3>&, long long);
template void write_extended_xyz<2>(const std::string&, const PeriodicBox<2>&, const Particles<2>&);
template void write_extended_xyz<3>(const std::string&, const PeriodicBox<3>&, const Particles<3>&);
template void write_vtk<2>(const std::string&, const PeriodicBox<2>&, const Particles<2>&);
template void write_vtk<3>(const std::string&, const PeriodicBox<3>&, const Particles<3>&);

}  // namespace granjam::io
