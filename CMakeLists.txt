# ewdls-virial: second-virial EWDLS tables near a wall.
cmake_minimum_required(VERSION 3.20)
project(ewdls-virial VERSION 3.0.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(EWDLS_WERROR "Treat compiler warnings as errors" OFF)
option(EWDLS_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

# ---- dependencies: Debian packages libgsl-dev, libhdf5-dev, libfftw3-dev ----
find_package(GSL)
if(NOT GSL_FOUND)
  message(FATAL_ERROR "GSL not found: install it with 'apt-get install libgsl-dev'")
endif()
find_package(HDF5 COMPONENTS C)
if(NOT HDF5_FOUND)
  message(FATAL_ERROR "HDF5 (C API) not found: install it with 'apt-get install libhdf5-dev'")
endif()
find_package(PkgConfig)
if(PkgConfig_FOUND)
  pkg_check_modules(FFTW3 IMPORTED_TARGET fftw3)
endif()
if(NOT FFTW3_FOUND)
  message(FATAL_ERROR "FFTW3 not found: install it with 'apt-get install libfftw3-dev pkg-config'")
endif()
if(PkgConfig_FOUND)
  pkg_check_modules(PLPLOT IMPORTED_TARGET plplot)
endif()
# The CBLAS behind GSL's dense LU (the pair solver's factorisation, docs/hydrodynamics.md
# "Convergence and cost"): Debian's OpenBLAS when found, GSL's reference CBLAS otherwise.
# ./run deps installs the pthreads build (libopenblas-pthread-dev, Debian's default): it
# may be called from several threads at once, while Debian's serial build may not (with it,
# 1-14 of 240 solves on two OpenMP threads differed from the serial ones in a pass of
# tests/test_pair_threads.c, in each of three runs); the OpenMP build is safe too but its idle BLAS
# threads spin.  ewdls-gen sets one BLAS thread per OpenMP thread (gen/main.c): the
# solver's matrices (150-500 rows) gain nothing from BLAS threads.
# Off by default in the sanitizer build: OpenBLAS's pthreads server starts its threads when
# the library loads and never joins them, which LeakSanitizer reports in every program
# (glibc's thread-attribute allocation of each started thread); that build checks our
# code, not the speed of the LU.
if(EWDLS_SANITIZE)
  set(_ewdls_openblas_default OFF)
else()
  set(_ewdls_openblas_default ON)
endif()
option(EWDLS_OPENBLAS "link OpenBLAS as the CBLAS of GSL when found" ${_ewdls_openblas_default})
set(EWDLS_GSL GSL::gsl GSL::gslcblas)
set(EWDLS_PC_CBLAS "")
if(EWDLS_OPENBLAS AND PkgConfig_FOUND)
  pkg_check_modules(OPENBLAS IMPORTED_TARGET openblas)
  if(OPENBLAS_FOUND)
    # libgsl alone (FindGSL's GSL::gsl drags libgslcblas in, whose symbols would win)
    add_library(ewdls_gsl_only INTERFACE IMPORTED)
    set_target_properties(ewdls_gsl_only PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${GSL_INCLUDE_DIRS}"
      INTERFACE_LINK_LIBRARIES "${GSL_LIBRARY}")
    # ewdls-query (EWDLS_REFERENCE_CBLAS, set below) gets GSL's reference CBLAS instead: the
    # property is read from the program being linked, through the static core's link interface.
    set(EWDLS_GSL ewdls_gsl_only
      "$<IF:$<BOOL:$<TARGET_PROPERTY:EWDLS_REFERENCE_CBLAS>>,GSL::gslcblas,PkgConfig::OPENBLAS>")
    set(EWDLS_PC_CBLAS " openblas")
    message(STATUS "CBLAS: OpenBLAS ${OPENBLAS_VERSION} (${OPENBLAS_LIBDIR})")
  else()
    message(STATUS "CBLAS: GSL's reference CBLAS (install libopenblas-pthread-dev for a faster pair solver)")
  endif()
endif()
if(NOT PLPLOT_FOUND)
  message(FATAL_ERROR "PLplot not found: install it with 'apt-get install libplplot-dev plplot-driver-cairo' (PNG output needs the cairo driver)")
endif()

include(GNUInstallDirs)

# ---- version and git commit ----
# ewdls_version.h (public, installed): the release numbers, fixed at configure time.
# ewdls_commit.h (internal): the git commit, refreshed at every build so that --version
# and the database provenance name the commit actually built; only src/core/version.c
# includes it, so a new commit recompiles one file.
configure_file(${CMAKE_SOURCE_DIR}/src/core/ewdls_version.h.in ${CMAKE_BINARY_DIR}/generated/ewdls_version.h @ONLY)
add_custom_target(ewdls_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/private/ewdls_commit.h
          -P ${CMAKE_SOURCE_DIR}/src/core/version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/private/ewdls_commit.h
  COMMENT "" VERBATIM)

set(EWDLS_WARN -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes
  -Wformat=2 -Wundef -Wcast-qual -Wvla)
if(EWDLS_WERROR)
  list(APPEND EWDLS_WARN -Werror)
endif()
if(EWDLS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- the core library: one folder per stage of the data flow (docs/library.md) ----
# configurations -> mobilities -> cluster integrals -> database -> interpolation -> Gamma,
# experiments, correlation functions.  Needs GSL, HDF5, FFTW3 only, all PRIVATE: no public
# header includes theirs.  Built once as position-independent objects, then packed into
# libewdls.so (SONAME libewdls.so.MAJOR, symbols ewdls_* only, docs/library.md "ABI") and
# libewdls.a.
set(EWDLS_MODULES core config mobility cluster db interp experiment cache gamma correlation alvfile)
set(EWDLS_SOURCES)
set(EWDLS_PUBLIC_HEADERS ${CMAKE_BINARY_DIR}/generated/ewdls_version.h)
foreach(m ${EWDLS_MODULES})
  file(GLOB _s CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${m}/*.c)
  list(APPEND EWDLS_SOURCES ${_s})
  # The public headers: src/*/ewdls_*.h.  Internal ones (*_internal.h, average_far.h)
  # do not carry the prefix and are never installed.
  file(GLOB _h CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${m}/ewdls_*.h)
  list(APPEND EWDLS_PUBLIC_HEADERS ${_h})
endforeach()
set(EWDLS_BUILD_INCLUDES ${CMAKE_BINARY_DIR}/generated)
foreach(m ${EWDLS_MODULES})
  list(APPEND EWDLS_BUILD_INCLUDES ${CMAKE_SOURCE_DIR}/src/${m})
endforeach()
set(EWDLS_DEPS ${EWDLS_GSL} ${HDF5_C_LIBRARIES} PkgConfig::FFTW3 m)

add_library(ewdls_objects OBJECT ${EWDLS_SOURCES})
add_dependencies(ewdls_objects ewdls_commit)
set_target_properties(ewdls_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ewdls_objects PUBLIC ${EWDLS_BUILD_INCLUDES}
  PRIVATE ${CMAKE_BINARY_DIR}/generated/private ${HDF5_INCLUDE_DIRS})
target_compile_definitions(ewdls_objects PRIVATE ${HDF5_DEFINITIONS})
target_compile_options(ewdls_objects PRIVATE ${EWDLS_WARN})
target_link_libraries(ewdls_objects PRIVATE ${EWDLS_DEPS})

set(EWDLS_SOVERSION ${PROJECT_VERSION_MAJOR})
add_library(ewdls SHARED $<TARGET_OBJECTS:ewdls_objects>)
add_library(ewdls_static STATIC $<TARGET_OBJECTS:ewdls_objects>)
set_target_properties(ewdls PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${EWDLS_SOVERSION}
  LINK_DEPENDS ${CMAKE_SOURCE_DIR}/src/core/ewdls.map)
target_link_options(ewdls PRIVATE -Wl,--version-script=${CMAKE_SOURCE_DIR}/src/core/ewdls.map)
if(NOT EWDLS_SANITIZE)
  # every symbol resolved at link time (clang leaves the sanitizer runtime to the program)
  target_link_options(ewdls PRIVATE -Wl,--no-undefined)
endif()
set_target_properties(ewdls_static PROPERTIES OUTPUT_NAME ewdls EXPORT_NAME ewdls_static)
foreach(lib ewdls ewdls_static)
  foreach(d ${EWDLS_BUILD_INCLUDES})
    target_include_directories(${lib} PUBLIC $<BUILD_INTERFACE:${d}>)
  endforeach()
  # installed: #include <ewdls/ewdls_gamma.h>
  target_include_directories(${lib} PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${lib} PRIVATE ${EWDLS_DEPS})
endforeach()

# ---- the programs' own parts: parsing, tables (src/cli) and PLplot pictures (src/plot) ----
# Not installed: only ewdls-gen and ewdls-query link them, so PLplot and cairo never reach
# a program that only reads tables.
file(GLOB EWDLS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.c ${CMAKE_SOURCE_DIR}/src/plot/*.c)
add_library(ewdls_cli STATIC ${EWDLS_CLI_SOURCES})
target_include_directories(ewdls_cli PUBLIC ${CMAKE_SOURCE_DIR}/src/cli ${CMAKE_SOURCE_DIR}/src/plot)
target_compile_options(ewdls_cli PRIVATE ${EWDLS_WARN})
target_link_libraries(ewdls_cli PUBLIC ewdls_static PRIVATE PkgConfig::PLPLOT m)

# The programs link the static core: installed anywhere, they need no library path.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
file(GLOB GEN_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/gen/*.c)
add_executable(ewdls-gen ${GEN_SOURCES})
target_link_libraries(ewdls-gen PRIVATE ewdls_cli ewdls_static)
# OpenMP (gcc's libgomp) for the generator's threads; results do not depend on it.
find_package(OpenMP)
if(OpenMP_C_FOUND)
  target_link_libraries(ewdls-gen PRIVATE OpenMP::OpenMP_C)
endif()
target_compile_options(ewdls-gen PRIVATE ${EWDLS_WARN})
# MPI (Debian's OpenMPI, libopenmpi-dev) for `mpirun -n N ewdls-gen build`: on when found;
# off, gen/mpi_job.c describes a job of one rank and the program is the serial one.  Off
# by default in the sanitizer build (OpenMPI's own allocations would fail LeakSanitizer).
find_package(MPI COMPONENTS C QUIET)
set(_ewdls_mpi_default ${MPI_C_FOUND})
if(EWDLS_SANITIZE)
  set(_ewdls_mpi_default OFF)
endif()
option(EWDLS_MPI "ewdls-gen build distributed over MPI ranks (docs/generator.md)" ${_ewdls_mpi_default})
if(EWDLS_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  target_link_libraries(ewdls-gen PRIVATE MPI::MPI_C)
  target_compile_definitions(ewdls-gen PRIVATE EWDLS_MPI=1)
endif()
file(GLOB QUERY_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/query/*.c)
add_executable(ewdls-query ${QUERY_SOURCES})
target_link_libraries(ewdls-query PRIVATE ewdls_cli ewdls_static)
target_compile_options(ewdls-query PRIVATE ${EWDLS_WARN})
# No pair solves in a query: GSL's reference CBLAS, not OpenBLAS, whose load (its symbols,
# libgfortran) and pthreads server (an idle thread spinning in sched_yield for the whole
# life of a short query) cost a 10-point query about a quarter of its CPU time
# (docs/query.md "Cost").
set_target_properties(ewdls-query PROPERTIES EWDLS_REFERENCE_CBLAS ON)
# Where ewdls-query looks for its data (query/query_locate.c, README "Install"): the
# installed data directory relative to the executable, then - only for the program in this
# build tree - the source tree's tables/.
file(RELATIVE_PATH EWDLS_BIN_TO_DATA ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/ewdls)
target_compile_definitions(ewdls-query PRIVATE EWDLS_BIN_TO_DATA="${EWDLS_BIN_TO_DATA}"
  EWDLS_BUILD_BIN_DIR="${CMAKE_BINARY_DIR}/bin" EWDLS_SOURCE_TABLES="${CMAKE_SOURCE_DIR}/tables")

include(cmake/install.cmake)

# ---- tests: every tests/test_*.c is one ctest; tests/cli/*.sh drive the programs ----
enable_testing()
# Tests and benchmarks link the static core; those that include the programs' headers
# (src/cli, src/plot) link ewdls_cli too.
function(ewdls_link_for_source target source)
  file(READ ${source} _text)
  if(_text MATCHES "#include \"ewdls_(cli|plot)\\.h\"")
    target_link_libraries(${target} PRIVATE ewdls_cli)
  endif()
  target_link_libraries(${target} PRIVATE ewdls_static)
endfunction()
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/test_*.c)
foreach(t ${TEST_SOURCES})
  get_filename_component(name ${t} NAME_WE)
  add_executable(${name} ${t})
  ewdls_link_for_source(${name} ${t})
  # a few tests write damaged HDF5 files themselves (tests/ewdls_test_files.h)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests ${HDF5_INCLUDE_DIRS})
  target_compile_definitions(${name} PRIVATE ${HDF5_DEFINITIONS})
  target_link_libraries(${name} PRIVATE ${HDF5_C_LIBRARIES})
  target_compile_definitions(${name} PRIVATE EWDLS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    EWDLS_PROJECT_VERSION="${PROJECT_VERSION}")
  target_compile_options(${name} PRIVATE ${EWDLS_WARN})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name})
endforeach()
# the solver on the generator's OpenMP threads (with whatever CBLAS the library links)
if(OpenMP_C_FOUND AND TARGET test_pair_threads)
  target_link_libraries(test_pair_threads PRIVATE OpenMP::OpenMP_C)
endif()
file(GLOB CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/cli/*.sh)
foreach(t ${CLI_TESTS})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME cli_${name} COMMAND bash ${t} ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
endforeach()
# cli_install skips itself (77) in a sanitizer build.
if(TEST cli_install)
  set_tests_properties(cli_install PROPERTIES SKIP_RETURN_CODE 77)
endif()
# cli_mpi skips itself (77) when ewdls-gen is built without MPI (EWDLS_MPI=OFF).
if(TEST cli_mpi)
  set_tests_properties(cli_mpi PROPERTIES SKIP_RETURN_CODE 77)
endif()
# Regenerating Table 1 runs the pair solver ~10^5 times: too slow for the sanitizer
# build, which skips the label "slow" (Makefile, target sanitize).  cli_faults_slow: the
# pair-mobility part of the fault-injection suite (cli_faults is its fast part).
# test_dist_brute: the brute-force check of the H2_dist plan, 2.5 min in Release and ~10 min
# under ASan (measured in CI): Release only.  cli_h2_layout: a two-kd smoke build (~20 s in
# Release, like cli_shards).
foreach(t cli_table1_regen cli_resume cli_shards cli_faults_slow test_dist_brute cli_h2_layout)
  if(TEST ${t})
    set_tests_properties(${t} PROPERTIES LABELS slow)
  endif()
endforeach()
# "heavy": fast tests of 30-45 s each in the Release build that the clang pass of
# `make check` leaves out (gcc Release and the sanitizer build run them): CI time.
foreach(t test_moments test_g2_extremes test_mfs test_interp test_fit_series)
  if(TEST ${t})
    set_tests_properties(${t} PROPERTIES LABELS heavy)
  endif()
endforeach()

# ---- benchmarks: built on demand (make bench), never part of ctest ----
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/bench/bench_*.c)
add_custom_target(bench)
foreach(b ${BENCH_SOURCES})
  get_filename_component(name ${b} NAME_WE)
  add_executable(${name} EXCLUDE_FROM_ALL ${b})
  ewdls_link_for_source(${name} ${b})
  if(OpenMP_C_FOUND)
    target_link_libraries(${name} PRIVATE OpenMP::OpenMP_C)
  endif()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  add_dependencies(bench ${name})
endforeach()

# ---- sanitizer build: the LeakSanitizer settings of every program and test, in one file ----
if(EWDLS_SANITIZE)
  set(_lsan_targets ewdls-gen ewdls-query)
  foreach(t ${TEST_SOURCES})
    get_filename_component(name ${t} NAME_WE)
    list(APPEND _lsan_targets ${name})
  endforeach()
  foreach(t ${_lsan_targets})
    if(TARGET ${t})
      target_sources(${t} PRIVATE ${CMAKE_SOURCE_DIR}/src/sanitize/lsan_hooks.c)
    endif()
  endforeach()
  # full stacks for the program that opens damaged databases in the CLI tests (lsan_hooks.c)
  target_compile_definitions(ewdls-query PRIVATE EWDLS_LSAN_FULL_STACKS)
endif()
