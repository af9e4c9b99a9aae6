cmake_minimum_required(VERSION 3.20)
project(granjam VERSION 0.1.0 DESCRIPTION "Jammed packings of frictional grains" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRANJAM_OPENMP "Parallel force, gather and integration loops with OpenMP" ON)
option(GRANJAM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRANJAM_NATIVE "Optimise for the build machine's processor (-march=native)" ON)
option(GRANJAM_MPI "granjam sweep distributed with MPI when an MPI library is found" ON)
option(GRANJAM_PYTHON "The Python module granjam (pybind11) when pybind11 and Python headers are found" ON)

find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(SQLite3 REQUIRED)
find_package(tomlplusplus REQUIRED)
if(GRANJAM_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(GRANJAM_OPENMP)
  find_package(OpenMP REQUIRED)
endif()

# -march=native lets the compiler use the machine's vector units (about 15 % faster contact loop,
# docs/benchmarks.md). Floating-point contraction stays off (ISO C++ mode), so results do not
# depend on the instruction set chosen.
if(GRANJAM_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native GRANJAM_HAS_MARCH_NATIVE)
  if(GRANJAM_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()
add_compile_options(-ffp-contract=off)
# sqrt without errno and no trapping floating point: no code reads errno or the FP exception
# flags, and both (the call that could set errno, divisions that could trap) keep the
# compiler from vectorising the batched contact loop (dynamics/pair_force_batch.cpp). The results
# are the same bits (sqrt is correctly rounded either way).
add_compile_options(-fno-math-errno -fno-trapping-math)

add_library(granjam_warnings INTERFACE)
target_compile_options(granjam_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unknown-pragmas)

add_library(granjam_core
  src/granjam/contact/restitution_map.cpp
  src/granjam/material/validate.cpp
  src/granjam/neighbor/verlet_list.cpp
  src/granjam/neighbor/spatial_order.cpp
  src/granjam/dynamics/engine.cpp
  src/granjam/dynamics/grain_gather.cpp
  src/granjam/dynamics/pair_force_batch.cpp
  src/granjam/dynamics/observables.cpp
  src/granjam/dynamics/time_step_advisor.cpp
  src/granjam/dynamics/impact.cpp
  src/granjam/dynamics/fire_relaxation.cpp
  src/granjam/setup/random_gas.cpp
  src/granjam/setup/dense_packing.cpp
  src/granjam/setup/periodic_tiling.cpp
  src/granjam/setup/box_capacity.cpp
  src/granjam/io/lammps_data.cpp
  src/granjam/io/atomic_file.cpp
  src/granjam/io/visual_formats.cpp
  src/granjam/io/packing_file.cpp
  src/granjam/io/checksum.cpp
  src/granjam/analysis/contact_network.cpp
  src/granjam/analysis/network_statistics.cpp
  src/granjam/analysis/bond_order.cpp
  src/granjam/analysis/network_summary.cpp
  src/granjam/setup/grain_sizes.cpp
  src/granjam/protocol/frictionless_gas.cpp
  src/granjam/protocol/jamming_extrapolation.cpp
  src/granjam/protocol/static_criteria.cpp
  src/granjam/protocol/pack_protocol.cpp
  src/granjam/protocol/pack_run.cpp
  src/granjam/theory/maxwell_counting.cpp
  src/granjam/theory/force_distributions.cpp
  src/granjam/analysis/histogram.cpp
  src/granjam/analysis/fits.cpp
  src/granjam/analysis/force_statistics.cpp
  src/granjam/io/csv_table.cpp
  src/granjam/campaign/campaign_file.cpp
  src/granjam/campaign/unit_index.cpp
  src/granjam/io/text_tokens.cpp
  src/granjam/io/numeric_table.cpp
  src/granjam/io/lammps_dump.cpp
  src/granjam/io/yade_text.cpp
  src/granjam/io/import_sources.cpp
  src/granjam/analysis/import_check.cpp
)
target_include_directories(granjam_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The per-grain sums of the slots: scalar (dynamics/grain_gather.cpp says why).
set_source_files_properties(src/granjam/dynamics/grain_gather.cpp PROPERTIES COMPILE_OPTIONS "-fno-tree-vectorize")
target_link_libraries(granjam_core PUBLIC fmt::fmt PRIVATE granjam_warnings)
target_include_directories(granjam_core PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(granjam_core PRIVATE ${HDF5_C_LIBRARIES} SQLite::SQLite3 tomlplusplus::tomlplusplus)
if(GRANJAM_OPENMP)
  target_link_libraries(granjam_core PUBLIC OpenMP::OpenMP_CXX)
endif()
target_compile_definitions(granjam_core PUBLIC GRANJAM_VERSION="${PROJECT_VERSION}")
# Position-independent, so that the Python module (a shared object) can link it.
set_target_properties(granjam_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(granjam
  apps/granjam/main.cpp
  apps/granjam/cli_common.cpp
  apps/granjam/openmp_spin.cpp
  apps/granjam/stop_signals.cpp
  apps/granjam/cmd_impact.cpp
  apps/granjam/cmd_simulate.cpp
  apps/granjam/cmd_bench.cpp
  apps/granjam/cmd_export.cpp
  apps/granjam/cmd_pack.cpp
  apps/granjam/cmd_info.cpp
  apps/granjam/cmd_analyze.cpp
  apps/granjam/cmd_reproduce.cpp
  apps/granjam/cmd_sweep.cpp
  apps/granjam/cmd_theory.cpp
  apps/granjam/cmd_import.cpp
)
target_link_libraries(granjam PRIVATE granjam_core CLI11::CLI11 nlohmann_json::nlohmann_json granjam_warnings)
# granjam reproduce runs scripts/reproduce/main.py from the source tree (or --scripts DIR).
target_compile_definitions(granjam PRIVATE GRANJAM_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
# granjam sweep hands out units over MPI when started by mpirun (docs/campaigns.md).
if(MPI_CXX_FOUND)
  target_link_libraries(granjam PRIVATE MPI::MPI_CXX)
  target_compile_definitions(granjam PRIVATE GRANJAM_HAVE_MPI=1)
  message(STATUS "granjam sweep: MPI found (${MPI_CXX_LIBRARY_VERSION_STRING})")
else()
  message(STATUS "granjam sweep: no MPI, serial only")
endif()
install(TARGETS granjam granjam_core)

# The Python module granjam (python/, docs/python.md); optional: without pybind11 or the Python
# headers the rest builds as before.
if(GRANJAM_PYTHON)
  add_subdirectory(python)
endif()

if(GRANJAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
