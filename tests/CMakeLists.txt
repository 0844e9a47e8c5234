include(GoogleTest)

# One GoogleTest executable per test file; ctest runs each test case as its own test.
# An optional second argument labels its tests (ctest -L / -LE): "full_size" tests run the
# issue's full-size checks, in the "full" test preset only (scripts/test.sh --full; 3 to 17
# minutes by machine, too long for every CI run; the debug preset excludes the label too:
# under the sanitizers they would take an hour; the same code runs there at smaller sizes).
function(cdem_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE cdem_config cdem_io Boost::headers GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    CDEM_BINARY="$<TARGET_FILE:cdem>"
    CDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} cdem)
  # Under the sanitizers the test files themselves compile at -O0 (half the time of -O1): the
  # work they test runs in the libraries, compiled at the preset's -O1, and ASan and UBSan
  # instrument both alike. The test command's build is the sanitizer build, in CI's budget.
  if(CDEM_SANITIZE)
    target_compile_options(${name} PRIVATE -O0)
  endif()
  set(label ${ARGN})
  if(NOT label)
    set(label unit)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1200 LABELS ${label})
endfunction()

cdem_test(test_beam)
# test_beam calls the four-lane (AVX2) beam kernel itself, which exists only in optimised code
# (core/lanes.hpp): it keeps the libraries' -O1 under the sanitizers.
if(CDEM_SANITIZE)
  target_compile_options(test_beam PRIVATE -O1)
endif()
cdem_test(test_bonding)
cdem_test(test_step)
cdem_test(test_verification)
cdem_test(test_specimen)
cdem_test(test_geometry)
cdem_test(test_packing_file)
cdem_test(test_packing)
cdem_test(test_stress)
cdem_test(test_mesoscale)
cdem_test(test_voronoi)
cdem_test(test_tension)
cdem_test(test_static_solve)
cdem_test(test_hole_concentration)
cdem_test(test_calibration)
cdem_test(test_fracture)
cdem_test(test_quasi_static)
cdem_test(test_interface)
cdem_test(test_interface_beam)
cdem_test(test_determinism)
cdem_test(test_config)
cdem_test(test_run_file)
cdem_test(test_cli)
cdem_test(test_picture)
find_package(ZLIB REQUIRED) # test_picture reads the PNG back with zlib
target_link_libraries(test_picture PRIVATE ZLIB::ZLIB)
cdem_test(test_contact)
cdem_test(test_crack)
cdem_test(test_debonding)
cdem_test(test_full_size full_size)

# The run file as Python users open it (h5py from Debian's python3).
add_test(NAME h5py_reads_the_run_file
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_run_file.py $<TARGET_FILE:cdem>
                 ${PROJECT_SOURCE_DIR}/configs/demo/lattice_tension.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/h5py_check)

# A failure run's frames, bonds and grid per frame, and their XDMF, as h5py users open them.
add_test(NAME h5py_reads_the_failure_file
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_fracture_file.py $<TARGET_FILE:cdem>
                 ${PROJECT_SOURCE_DIR}/configs/cases/plate_with_hole.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/h5py_failure_check)

# The study runner through the command line (tests/check_study.py): the same results whatever
# the threads, shards, MPI ranks (OpenMPI, 1 and 3 ranks, oversubscribed on 2 cores) or kills
# (20, seeded, in the run, write and collect phases); unwritable output (ulimit -f)
# (seeded, CDEM_TEST_SEED or --seed); failing realisations recorded; a realisation re-run alone;
# another study's folder refused; the layout of study.h5; damaged records (truncated, a failed
# checksum, not HDF5, another schema version) named by collect and run again by study, bad
# study folders refused (part damaged); a quasi-static cell beside the explicit one through
# `cdem study` and `cdem stats` (part quasi_static). Label "study"; both presets (under the
# sanitizers, at -O1, the parts take about 6 minutes of one core, the kills 3 of them).
foreach(part threads shards resume mpi failure rerun refuse layout diskfull kills damaged
        quasi_static)
  add_test(NAME study_${part}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_study.py $<TARGET_FILE:cdem>
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/study_tiny.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/study_check ${part})
  set_tests_properties(study_${part} PROPERTIES TIMEOUT 900 LABELS study)
endforeach()
# A precision study sized in rounds (tests/data/study_precision.toml: stops where SciPy's
# intervals say; the same results on 1 and 2 threads, killed and resumed, over 3 MPI ranks) and
# a study with a sweep and a cross-check (tests/data/study_cross_check.toml: companions on their
# parents' seeds, the sweep equal to its variants written out).
foreach(part precision cross_check)
  add_test(NAME study_${part}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_study.py $<TARGET_FILE:cdem>
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/study_${part}.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/study_check ${part})
  set_tests_properties(study_${part} PROPERTIES TIMEOUT 900 LABELS study)
endforeach()
cdem_test(test_study)
cdem_test(test_specimen_cache)
target_link_libraries(test_specimen_cache PRIVATE cdem_study)
target_link_libraries(test_study PRIVATE cdem_study)
cdem_test(test_stats)
target_link_libraries(test_stats PRIVATE cdem_stats)
cdem_test(test_state_check)
cdem_test(test_feasibility)
cdem_test(test_analysis)
target_link_libraries(test_analysis PRIVATE cdem_study)
# `cdem stats` and `cdem report` through the command line (tests/check_stats.py): the numbers
# against SciPy/NumPy on a small study of two variants (tests/data/study_stats.toml, 15 s), its
# outputs (JSON, CSV, /stats), bad files refused, its report (a grid of two arrangements × two
# interfaces: the two-factor summary and plot); and the report of the quick study's three
# arrangements at a quarter of its size (tests/data/study_report.toml) built and checked by
# tests/check_report.py (the quick study itself is the main job's, scripts/main.sh). The parts
# share their study (a resource lock); label "stats"; both presets.
foreach(part values outputs errors report_grid)
  add_test(NAME stats_${part}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_stats.py $<TARGET_FILE:cdem>
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/study_stats.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/stats_check ${part})
  set_tests_properties(stats_${part} PROPERTIES TIMEOUT 900 LABELS stats
                       RESOURCE_LOCK stats_check_study)
endforeach()
add_test(NAME stats_nested
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_stats.py $<TARGET_FILE:cdem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/study_nested.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/stats_nested_check nested)
set_tests_properties(stats_nested PROPERTIES TIMEOUT 900 LABELS stats)
add_test(NAME stats_report
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_stats.py $<TARGET_FILE:cdem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/study_report.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/report_check report)
set_tests_properties(stats_report PROPERTIES TIMEOUT 1800 LABELS stats)
# The longest tests start first (ctest's COST, for a fresh build without timings), so that the
# two cores stay busy to the end.
set_tests_properties(stats_report PROPERTIES COST 100)
set_tests_properties(study_kills PROPERTIES COST 200)
set_tests_properties(stats_nested PROPERTIES COST 60)

# Every input of the fuzzing corpus (tests/fuzz/corpus/config: the shipped configs, broken ones,
# the regressions the fuzzer found) through `cdem config --check`: exit status 0 or 2, never a
# crash; the fuzzing itself is scripts/fuzz.sh (clang, libFuzzer).
add_test(NAME fuzz_corpus_check
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/check_corpus.py $<TARGET_FILE:cdem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/config)
set_tests_properties(fuzz_corpus_check PROPERTIES TIMEOUT 600 LABELS unit)

# Static analysis (scripts/static-check.sh: cppcheck, warning + performance + portability, zero
# findings). Label "lint", release preset only: the sources, not a build, are what it checks.
add_test(NAME static_check COMMAND ${PROJECT_SOURCE_DIR}/scripts/static-check.sh)
set_tests_properties(static_check PROPERTIES TIMEOUT 1200 LABELS lint)
