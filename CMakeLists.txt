cmake_minimum_required(VERSION 3.25)
project(sedsph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# The instruction set the build targets: "native" is the build machine's own (AVX2, FMA and
# AVX-512 where it has them; the gain is FMA, docs/PERFORMANCE.md); x86-64-v2 makes a binary
# that runs on any x86-64 CPU since 2009 (and under valgrind, which does not know AVX-512).
# -fno-math-errno: nothing reads errno, so sqrt is one instruction without an errno branch.
set(SEDSPH_ARCH "native" CACHE STRING "the -march of the Release build (native, x86-64-v3, x86-64-v2, ...)")
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -march=${SEDSPH_ARCH} -fno-math-errno -DNDEBUG")

option(SEDSPH_SANITIZE "Build with AddressSanitizer + UBSan" OFF)
option(SEDSPH_TSAN "Build with ThreadSanitizer" OFF)
option(SEDSPH_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(SEDSPH_FUZZ "Build the libFuzzer case-parser target (clang only)" OFF)

# The OpenMP runtime. g++'s OpenMP code calls the GNU runtime's entry points (GOMP_*), which LLVM's
# libomp also provides. With SEDSPH_LLVM_OPENMP=ON (and Debian's libomp-14-dev) the build links
# libomp in place of libgomp: on this project's 2-vCPU VM its fork costs 1.4 us against 2.9 us and
# its barrier 0.8-1.0 us against 1.35 us, with the same results. It is off by default because
# the process then holds about 1.5 MB more (the library and its start-up allocations): 75 bytes
# per particle at the DualSPHysics case's 21,001, past the 600-byte target (docs/DECISIONS.md,
# "libomp").
option(SEDSPH_LLVM_OPENMP "With g++, link LLVM's libomp instead of libgomp (faster forks, 1.5 MB more memory)" OFF)
if(SEDSPH_LLVM_OPENMP AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  find_library(SEDSPH_LIBOMP NAMES omp PATHS /usr/lib/llvm-14/lib NO_DEFAULT_PATH)
  if(SEDSPH_LIBOMP)
    set(OpenMP_CXX_FLAGS "-fopenmp" CACHE STRING "" FORCE)
    set(OpenMP_CXX_LIB_NAMES "omp" CACHE STRING "" FORCE)
    set(OpenMP_omp_LIBRARY "${SEDSPH_LIBOMP}" CACHE FILEPATH "" FORCE)
    message(STATUS "OpenMP runtime: LLVM libomp (${SEDSPH_LIBOMP})")
  else()
    message(WARNING "SEDSPH_LLVM_OPENMP: LLVM's libomp not found (Debian: libomp-14-dev); linking libgomp")
  endif()
elseif(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND OpenMP_CXX_LIB_NAMES STREQUAL "omp")
  unset(OpenMP_CXX_FLAGS CACHE)  # (switched off in a build directory that had it: detect libgomp again)
  unset(OpenMP_CXX_LIB_NAMES CACHE)
endif()
find_package(OpenMP REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(Boost REQUIRED)

add_compile_options(-Wall -Wextra)
if(SEDSPH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SEDSPH_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(SEDSPH_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The solver library: every concern in its own folder (core, geometry, physics, solver, io, analysis).
file(GLOB SEDSPH_SOURCES CONFIGURE_DEPENDS
  src/core/*.cpp src/geometry/*.cpp src/physics/*.cpp src/driver/*.cpp src/solver/*.cpp src/io/*.cpp
  src/analysis/*.cpp)
add_library(sedsph_lib STATIC ${SEDSPH_SOURCES})
# The implicit solve writes each of its fused multiply-adds (std::fma): the compiler adds none.
set_source_files_properties(src/solver/implicit_viscosity.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(sedsph_lib PUBLIC src)
target_compile_definitions(sedsph_lib PUBLIC SEDSPH_VERSION="${PROJECT_VERSION}")
target_link_libraries(sedsph_lib PUBLIC OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus Boost::headers)

add_executable(sedsph src/app/main.cpp)
target_link_libraries(sedsph PRIVATE sedsph_lib CLI11::CLI11)

if(SEDSPH_FUZZ)
  add_executable(fuzz_case_parser tests/fuzz/fuzz_case_parser.cpp)
  target_link_libraries(fuzz_case_parser PRIVATE sedsph_lib)
  target_link_options(fuzz_case_parser PRIVATE -fsanitize=fuzzer)
endif()

# `cmake --install build --prefix P` (or `make install PREFIX=P`): P/bin/sedsph and P/bin/sedsph-tools
# (the post-processing tools behind one command), and in P/share/sedsph the tools, the cases,
# the peers' comparison cases, the reference data and the documents.
install(TARGETS sedsph RUNTIME DESTINATION bin)
install(PROGRAMS tools/sedsph_tools.py DESTINATION bin RENAME sedsph-tools)
install(DIRECTORY tools/ DESTINATION share/sedsph/tools FILES_MATCHING PATTERN "*.py"
        PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY cases data docs DESTINATION share/sedsph)
install(DIRECTORY bench/cases DESTINATION share/sedsph/bench)
install(FILES README.md DESTINATION share/sedsph)

enable_testing()
add_subdirectory(tests)
if(SEDSPH_BENCH)
  add_subdirectory(bench)
endif()
