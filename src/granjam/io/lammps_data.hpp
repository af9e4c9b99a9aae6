// LAMMPS data files (atom_style sphere): placeholder, being written.
#pragma once
