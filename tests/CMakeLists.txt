find_package(GTest REQUIRED)
include(GoogleTest)

function(granjam_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE granjam_core GTest::gtest GTest::gtest_main granjam_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # One OpenMP thread per test process: ctest runs tests side by side, and spinning OpenMP teams
  # on an oversubscribed 2-core machine slow down by orders of magnitude. Tests that need more
  # threads (determinism) set them explicitly.
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} ENVIRONMENT OMP_NUM_THREADS=1 DISCOVERY_TIMEOUT 60)
endfunction()

granjam_test(test_contact_law unit unit/test_contact_law.cpp)
granjam_test(test_pair_force_batch unit unit/test_pair_force_batch.cpp)
granjam_test(test_restitution_map unit unit/test_restitution_map.cpp)
granjam_test(test_neighbor_list unit unit/test_neighbor_list.cpp)
granjam_test(test_impacts physics physics/test_impacts.cpp)
granjam_test(test_conservation physics physics/test_conservation.cpp)
granjam_test(test_determinism physics physics/test_determinism.cpp)
granjam_test(test_engine_rules physics physics/test_engine_rules.cpp)

add_test(NAME cli_contract COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:granjam>)
set_tests_properties(cli_contract PROPERTIES LABELS cli)
granjam_test(test_lammps_data unit unit/test_lammps_data.cpp)
granjam_test(test_periodic_tiling unit unit/test_periodic_tiling.cpp)
granjam_test(test_balanced_split unit unit/test_balanced_split.cpp)
granjam_test(test_visual_formats unit unit/test_visual_formats.cpp)
granjam_test(test_packing_file unit unit/test_packing_file.cpp)
# The checksum tests alter written files with the HDF5 C API.
target_include_directories(test_packing_file PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(test_packing_file PRIVATE ${HDF5_C_LIBRARIES})

# h5py (Debian's python3-h5py, in /usr/bin/python3) reads a packing file that granjam wrote.
add_test(NAME packing_h5py
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/run_h5py_check.sh
                 $<TARGET_FILE:test_packing_file> ${CMAKE_CURRENT_SOURCE_DIR}/python/test_h5py_reads.py)
set_tests_properties(packing_h5py PROPERTIES LABELS unit SKIP_RETURN_CODE 77 ENVIRONMENT OMP_NUM_THREADS=1)
granjam_test(test_time_step_advisor unit unit/test_time_step_advisor.cpp)
granjam_test(test_contact_network unit unit/test_contact_network.cpp)
granjam_test(test_network_statistics unit unit/test_network_statistics.cpp)
granjam_test(test_pack_protocol physics physics/test_pack_protocol.cpp)
granjam_test(test_jamming_extrapolation unit unit/test_jamming_extrapolation.cpp)
granjam_test(test_jamming_stage_rule unit unit/test_jamming_stage_rule.cpp)
granjam_test(test_log_trend_eta unit unit/test_log_trend_eta.cpp)
granjam_test(test_fire_relaxation unit unit/test_fire_relaxation.cpp)
# Contact forces of mu = 0 packings from geometry alone (scripts/isostatic_forces.py, /usr/bin/python3 with numpy and h5py; about 40 s).
add_test(NAME isostatic_forces COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/run_isostatic_forces.sh $<TARGET_FILE:granjam>)
set_tests_properties(isostatic_forces PROPERTIES LABELS physics SKIP_RETURN_CODE 77 TIMEOUT 600 ENVIRONMENT OMP_NUM_THREADS=1)
granjam_test(test_pressure_controller unit unit/test_pressure_controller.cpp)
granjam_test(test_theory unit unit/test_theory.cpp)
granjam_test(test_force_statistics unit unit/test_force_statistics.cpp)
# granjam import: LAMMPS/LIGGGHTS dumps and YADE tables, the imported packing and its checks.
granjam_test(test_import unit unit/test_import.cpp)
add_test(NAME cli_import COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_import.sh $<TARGET_FILE:granjam>)
set_tests_properties(cli_import PROPERTIES LABELS cli ENVIRONMENT OMP_NUM_THREADS=1)
# granjam import of packings LAMMPS makes in the test (3D and 2D; z, phi, pressure against LAMMPS's
# computes; a few seconds). Skipped when Debian's lammps (lmp) is not installed (.ci/run installs it).
add_test(NAME import_lammps COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_import_lammps.sh $<TARGET_FILE:granjam>)
set_tests_properties(import_lammps PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1)
# granjam import of a packing LIGGGHTS makes in the test (a few seconds). Skipped when Debian's
# liggghts is not installed (.ci/run tries to install it).
add_test(NAME import_liggghts COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_import_liggghts.sh $<TARGET_FILE:granjam>)
set_tests_properties(import_liggghts PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1)
# granjam import of packings YADE makes in the test, exported with the lines of docs/import.md (a few
# seconds). Skipped when Debian's yade is not installed (.ci/run tries to install it).
add_test(NAME import_yade COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_import_yade.sh $<TARGET_FILE:granjam>
                                  ${CMAKE_SOURCE_DIR}/docs/import.md)
set_tests_properties(import_yade PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1)
add_test(NAME cli_analysis COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_analysis.sh $<TARGET_FILE:granjam>)
set_tests_properties(cli_analysis PROPERTIES LABELS cli ENVIRONMENT OMP_NUM_THREADS=1)
add_test(NAME cli_numbers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_numbers.sh $<TARGET_FILE:granjam>)
set_tests_properties(cli_numbers PROPERTIES LABELS cli ENVIRONMENT OMP_NUM_THREADS=1)
# The executable restarts itself with GOMP_SPINCOUNT=1000 unless the user set a wait policy (a second).
add_test(NAME openmp_spin COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_openmp_spin.sh $<TARGET_FILE:granjam>)
set_tests_properties(openmp_spin PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
# Equal disks crystallise, 1:1.4 disks do not (granjam info's crystal-like fraction; about 30 s).
add_test(NAME crystallisation_2d COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_crystallisation_2d.sh $<TARGET_FILE:granjam>)
set_tests_properties(crystallisation_2d PROPERTIES LABELS physics ENVIRONMENT OMP_NUM_THREADS=1)
# granjam reproduce end to end on its smoke recipe (tiny packings, analysis, figures, report.md; about a minute).
add_test(NAME reproduce_smoke COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/run_reproduce_smoke.sh $<TARGET_FILE:granjam>)
set_tests_properties(reproduce_smoke PROPERTIES LABELS physics SKIP_RETURN_CODE 77 TIMEOUT 600 ENVIRONMENT OMP_NUM_THREADS=1)
# The paper's Figures 1-4 from granjam analyze output (scripts/figures, /usr/bin/python3 with numpy and matplotlib; about 30 s).
add_test(NAME figures COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/run_figures.sh $<TARGET_FILE:granjam>)
set_tests_properties(figures PROPERTIES LABELS physics SKIP_RETURN_CODE 77 TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1)
# granjam sweep: campaign files, serial and mpirun runs, kill -9 and rerun (about a minute).
add_test(NAME cli_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sweep.sh $<TARGET_FILE:granjam>)
set_tests_properties(cli_sweep PROPERTIES LABELS cli TIMEOUT 600 ENVIRONMENT OMP_NUM_THREADS=1)
# The Python module granjam against the CLI (tests/python/test_module.py with /usr/bin/python3's
# pytest and numpy; about 60 s on an idle machine: it packs five small 3D packings). Skipped when the module is not built (GRANJAM_PYTHON off, no pybind11).
if(TARGET granjam_python)
  set(granjam_python_dir $<TARGET_FILE_DIR:granjam_python>)
else()
  set(granjam_python_dir ${CMAKE_CURRENT_BINARY_DIR}/no-python-module)  # not built: the script skips
endif()
add_test(NAME python_module
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/run_module_tests.sh ${granjam_python_dir}
                 $<TARGET_FILE:granjam> ${CMAKE_CURRENT_SOURCE_DIR}/python/test_module.py)
set_tests_properties(python_module PROPERTIES LABELS python SKIP_RETURN_CODE 77 TIMEOUT 900 ENVIRONMENT OMP_NUM_THREADS=1)
# cmake --install into a temporary DESTDIR: the CLI and the module, which imports from there alone.
add_test(NAME python_install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/run_install_check.sh ${CMAKE_BINARY_DIR})
set_tests_properties(python_install PROPERTIES LABELS python SKIP_RETURN_CODE 77 TIMEOUT 120 ENVIRONMENT OMP_NUM_THREADS=1)

# Oracles for gaps a mutation review found (springs across rebuilds, tangential damping and G*,
# the file's force signs, every dataset in the content checksum).
granjam_test(test_spring_history physics physics/test_spring_history.cpp)
granjam_test(test_tangential_damping unit unit/test_tangential_damping.cpp)
granjam_test(test_packing_file_forces unit unit/test_packing_file_forces.cpp)
granjam_test(test_packing_checksum_fields unit unit/test_packing_checksum_fields.cpp)
target_include_directories(test_packing_checksum_fields PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(test_packing_checksum_fields PRIVATE ${HDF5_C_LIBRARIES})
# The content checksum recomputed in Python (h5py, numpy) from the byte stream of docs/file-format.md.
add_test(NAME checksum_stream
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/run_checksum_stream.sh
                 $<TARGET_FILE:test_packing_checksum_fields> ${CMAKE_CURRENT_SOURCE_DIR}/python/test_checksum_stream.py
                 ${CMAKE_SOURCE_DIR}/docs/file-format.md)
set_tests_properties(checksum_stream PROPERTIES LABELS unit SKIP_RETURN_CODE 77 ENVIRONMENT OMP_NUM_THREADS=1)
