include(GoogleTest)

# Operator and unit tests: fast, exact results.
file(GLOB UNIT_SOURCES CONFIGURE_DEPENDS unit/*.cpp)
add_executable(unit_tests ${UNIT_SOURCES})
target_link_libraries(unit_tests PRIVATE sedsph_lib GTest::gtest_main)
target_compile_definitions(unit_tests PRIVATE SEDSPH_CASES_DIR="${CMAKE_SOURCE_DIR}/cases")
add_test(NAME unit_tests COMMAND unit_tests)

# Validation cases at coarse resolution, each its own CTest so they run in parallel.
file(GLOB VALIDATION_SOURCES CONFIGURE_DEPENDS validation/test_*.cpp)
foreach(src ${VALIDATION_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} validation/validation_util.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE sedsph_lib GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SEDSPH_CASES_DIR="${CMAKE_SOURCE_DIR}/cases"
    SEDSPH_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
  add_test(NAME validation_${name} COMMAND ${name})
endforeach()

# Command-line behaviour: exit codes, error messages, outputs read back by meshio.
add_test(NAME cli_tests COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.py
         $<TARGET_FILE:sedsph> ${CMAKE_SOURCE_DIR})
add_test(NAME hostile_input COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_hostile.py
         $<TARGET_FILE:sedsph> ${CMAKE_SOURCE_DIR})
# docs/CASEFILE.md's key tables are the key declarations (`sedsph keys`).
add_test(NAME casefile_keys COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/casefile_keys.py
         $<TARGET_FILE:sedsph> ${CMAKE_SOURCE_DIR}/docs/CASEFILE.md)
add_test(NAME restart_and_signals COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_restart.py
         $<TARGET_FILE:sedsph> ${CMAKE_SOURCE_DIR})
# The granular collapse at its own dx = 0.002 m against the published laws (about 25 s).
add_test(NAME validation_collapse_case COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_collapse_case.py
         $<TARGET_FILE:sedsph> ${CMAKE_SOURCE_DIR})
# A current held at a target mean velocity by the body force's controller: the Poiseuille channel
# against its exact profile, and its restart; the channel over a fixed bed (about 30 s).
add_test(NAME validation_current COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_current.py
         $<TARGET_FILE:sedsph> ${CMAKE_SOURCE_DIR})
# Rondon's two columns with the pore-pressure feedback, dx = 0.004 m to 1.5 s: the dense/loose
# contrast (about 40 s, the two side by side).
add_test(NAME validation_rondon_contrast COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_rondon_contrast.py
         $<TARGET_FILE:sedsph> ${CMAKE_SOURCE_DIR})
# The Bingham channel at its own 20 across against the exact solution (about 4 min on one thread).
add_test(NAME validation_bingham_case COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_bingham_case.py
         $<TARGET_FILE:sedsph> ${CMAKE_SOURCE_DIR})
# The standing wave at dx = 0.02 m to 4 s: its period and its decay rate against linear theory
# (about 35 s).
add_test(NAME validation_standing_wave COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_standing_wave.py
         $<TARGET_FILE:sedsph> ${CMAKE_SOURCE_DIR})
# The granular layer on a slope at dx = 2 mm: at rest below both static angles, flowing above with
# the pressure of its weight; released on the floor, its momentum in the floor's load (about 70 s).
add_test(NAME validation_granular_incline COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_granular_incline.py
         $<TARGET_FILE:sedsph> ${CMAKE_SOURCE_DIR})
# The repulsive walls as SPHysics2D codes them: a column at rest keeps its bottom row (about 20 s),
# and SPHysics2D's Case1 front against SPHysics2D's own run (about 40 s on one thread).
add_test(NAME validation_resting_column COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_resting_column.py
         $<TARGET_FILE:sedsph> ${CMAKE_SOURCE_DIR})
add_test(NAME validation_sphysics2d_front COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sphysics2d_front.py
         $<TARGET_FILE:sedsph> ${CMAKE_SOURCE_DIR})
# The same input and thread count give the same outputs, byte for byte (three runs on two threads).
add_test(NAME repeatable_runs COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_repeatable.py
         $<TARGET_FILE:sedsph> ${CMAKE_SOURCE_DIR})
# An installed copy (cmake --install into a temporary prefix) runs a case and a tool from another
# directory; the repository stands alone (no file names a folder beside it, every data file has
# its provenance header and is listed in data/README.md).
add_test(NAME install_tree COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_install.py
         ${CMAKE_BINARY_DIR})
add_test(NAME standalone_repository COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_standalone.py
         ${CMAKE_SOURCE_DIR})
# Formatting: every C++ file as clang-format leaves it (.clang-format; `make format` applies it).
find_program(SEDSPH_CLANG_FORMAT clang-format REQUIRED)
file(GLOB_RECURSE SEDSPH_CXX_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp ${CMAKE_SOURCE_DIR}/src/*.hpp
     ${CMAKE_SOURCE_DIR}/tests/*.cpp ${CMAKE_SOURCE_DIR}/tests/*.hpp ${CMAKE_SOURCE_DIR}/bench/*.cpp)
add_test(NAME format_check COMMAND ${SEDSPH_CLANG_FORMAT} --dry-run -Werror ${SEDSPH_CXX_FILES})
# The documents' result tables equal what tools/doc_tables.py makes of docs/results/ (no stale number).
add_test(NAME doc_tables COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/doc_tables.py --check)
add_test(NAME profile_tools COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_profile_tools.py
         ${CMAKE_SOURCE_DIR})

# `make test` runs two tests at a time on two cores: one OpenMP thread each, so no test's threads
# wait at barriers for a core the other test holds; the few runs that ask for two threads wait
# passively (no spinning that would burn a container's CPU quota and get the machine throttled).
# The long tests first (CTest runs higher COST first; a clean build has no timings of its own), so
# that the two longest run side by side instead of one after the other.
set_tests_properties(validation_bingham_case PROPERTIES COST 300)
set_tests_properties(validation_test_spinewine PROPERTIES COST 200)
set_tests_properties(validation_test_still_water_bed PROPERTIES COST 60)
set_tests_properties(validation_sphysics2d_front PROPERTIES COST 50)
set_tests_properties(validation_standing_wave PROPERTIES COST 30)
set_tests_properties(validation_granular_incline PROPERTIES COST 60)
get_property(SEDSPH_ALL_TESTS DIRECTORY PROPERTY TESTS)
set_tests_properties(${SEDSPH_ALL_TESTS} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
