cmake_minimum_required(VERSION 3.20)
project(flexdyn VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra -Wpedantic)
# GCC 12 at -O3 reports false -Wrestrict, -Wstringop-overflow and -Warray-bounds inside
# std::string concatenation (GCC bugs 105329, 105651): 29 of them in a clean build, none in our
# code. Clang and GCC 13 keep the warnings.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict -Wno-stringop-overflow -Wno-array-bounds)
endif()
option(FLEXDYN_SANITIZE "Build everything with ASan and UBSan (tools/fuzz/README.md)" OFF)
option(FLEXDYN_FUZZ "Build the libFuzzer targets of tools/fuzz (clang, ASan, UBSan)" OFF)
if(FLEXDYN_SANITIZE OR FLEXDYN_FUZZ)
  include(tools/fuzz/CMakeLists.txt)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(GTest REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(SUNDIALS REQUIRED)

# SuiteSparse 5 and ARPACK-ng on Debian ship no CMake configs: find them directly.
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(UMFPACK_LIBRARY umfpack REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
find_library(ARPACK_LIBRARY arpack REQUIRED)
find_library(OPENBLAS_LIBRARY NAMES openblas REQUIRED)
# Sequential MUMPS (libmumps-seq-dev): symmetric indefinite LDLᵀ for shifts inside the spectrum.
find_path(MUMPS_INCLUDE_DIR dmumps_c.h REQUIRED)
find_library(DMUMPS_SEQ_LIBRARY dmumps_seq REQUIRED)
find_library(MUMPS_COMMON_SEQ_LIBRARY mumps_common_seq REQUIRED)
find_library(MUMPS_PORD_SEQ_LIBRARY pord_seq REQUIRED)
find_library(MUMPS_MPISEQ_LIBRARY mpiseq_seq REQUIRED)
add_library(suitesparse_arpack INTERFACE)
target_include_directories(suitesparse_arpack INTERFACE ${SUITESPARSE_INCLUDE_DIR}
                           ${MUMPS_INCLUDE_DIR})
target_link_libraries(suitesparse_arpack INTERFACE ${CHOLMOD_LIBRARY} ${UMFPACK_LIBRARY}
                      ${SUITESPARSECONFIG_LIBRARY} ${ARPACK_LIBRARY} ${DMUMPS_SEQ_LIBRARY}
                      ${MUMPS_COMMON_SEQ_LIBRARY} ${MUMPS_PORD_SEQ_LIBRARY}
                      ${MUMPS_MPISEQ_LIBRARY} ${OPENBLAS_LIBRARY})

# The standard and Eigen headers most sources include, precompiled once per target: about a
# second less for each source at -O3 (docs/performance.md "Build time").
set(flexdyn_pch <algorithm> <cmath> <map> <optional> <sstream> <stdexcept> <string> <vector>
                <Eigen/Dense> <Eigen/Sparse>)
# One library per folder, sources globbed so that adding a file needs no edit here.
function(flexdyn_library name folder)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${folder}/*.cpp)
  if(srcs)
    add_library(${name} STATIC ${srcs})
    target_precompile_headers(${name} PRIVATE ${flexdyn_pch})
    set(scope PUBLIC)
  else()  # a folder with headers only (or none yet)
    add_library(${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  target_include_directories(${name} ${scope} ${CMAKE_SOURCE_DIR})
  target_link_libraries(${name} ${scope} ${ARGN})
endfunction()

flexdyn_library(flexdyn_fem fem Eigen3::Eigen)
flexdyn_library(flexdyn_eigen eigen flexdyn_fem suitesparse_arpack)
flexdyn_library(flexdyn_synth synth flexdyn_eigen HDF5::HDF5)
# control: blocks with states (drives, CMG, jets), orbit, sun and guidance; Eigen only, so that
# solve composes them with the structure.
flexdyn_library(flexdyn_control control Eigen3::Eigen)
flexdyn_library(flexdyn_solve solve flexdyn_synth flexdyn_control SUNDIALS::cvode
                tomlplusplus::tomlplusplus)
set(FLEXDYN_TOP flexdyn_solve)

# Optional SLEPc engine under MPI (mpi/, docs/performance.md "Engines"): built when MPI, PETSc and
# SLEPc are found (pkg-config PETSc / SLEPc, also under Debian's /usr/lib/petscdir, slepcdir).
set(FLEXDYN_WITH_SLEPC AUTO CACHE STRING "Build the SLEPc engine: AUTO (when found), ON, OFF")
set_property(CACHE FLEXDYN_WITH_SLEPC PROPERTY STRINGS AUTO ON OFF)
set(FLEXDYN_HAVE_SLEPC OFF)
if(NOT FLEXDYN_WITH_SLEPC STREQUAL "OFF")
  find_package(MPI COMPONENTS C)
  find_package(PkgConfig)
  if(PKG_CONFIG_FOUND)
    foreach(dir /usr/lib/petscdir/petsc-real /usr/lib/slepcdir/slepc-real)
      set(ENV{PKG_CONFIG_PATH} "$ENV{PKG_CONFIG_PATH}:${dir}/lib/pkgconfig")
    endforeach()
    pkg_check_modules(PETSC IMPORTED_TARGET PETSc)
    pkg_check_modules(SLEPC IMPORTED_TARGET SLEPc)
  endif()
  if(MPI_C_FOUND AND PETSC_FOUND AND SLEPC_FOUND)
    set(FLEXDYN_HAVE_SLEPC ON)
  elseif(FLEXDYN_WITH_SLEPC STREQUAL "ON")
    message(FATAL_ERROR "FLEXDYN_WITH_SLEPC=ON but MPI, PETSc or SLEPc is missing: install "
                        "libslepc-real-dev (tools/setup-deps)")
  endif()
endif()
message(STATUS "flexdyn: SLEPc engine ${FLEXDYN_HAVE_SLEPC}")
if(FLEXDYN_HAVE_SLEPC)
  # PETSc's parallel MUMPS and MPI export the same symbols as the sequential MUMPS and its MPI
  # stubs that flexdyn_eigen links, so PETSc lives in a module loaded with its own symbol scope
  # (mpi/detail/BackendLoader.cpp); flexdyn_mpi is the part linked into the programs.
  file(GLOB backend_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/mpi/detail/backend/*.cpp)
  add_library(flexdyn_slepc_backend MODULE ${backend_srcs})
  target_include_directories(flexdyn_slepc_backend PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(flexdyn_slepc_backend PRIVATE PkgConfig::SLEPC PkgConfig::PETSC
                        MPI::MPI_C)
  set_target_properties(flexdyn_slepc_backend PROPERTIES LIBRARY_OUTPUT_DIRECTORY
                        ${CMAKE_BINARY_DIR}/lib)
  file(GLOB mpi_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/mpi/*.cpp
       ${CMAKE_SOURCE_DIR}/mpi/detail/*.cpp)
  add_library(flexdyn_mpi STATIC ${mpi_srcs})
  set_target_properties(flexdyn_mpi PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(flexdyn_mpi PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(flexdyn_mpi PUBLIC flexdyn_eigen ${CMAKE_DL_LIBS})
  target_compile_definitions(flexdyn_mpi PUBLIC FLEXDYN_HAVE_SLEPC=1 PRIVATE
                             FLEXDYN_SLEPC_BACKEND="$<TARGET_FILE:flexdyn_slepc_backend>")
  add_dependencies(flexdyn_mpi flexdyn_slepc_backend)
endif()

# MPI for flexdyn sweep under mpirun (mpi/comm, docs/sweep.md "MPI"): MPI only, in a module with
# its own symbol scope as the SLEPc engine's (the programs link libmpiseq's stub MPI_Init).
# Built whenever MPI is found, except under the sanitizers, the fuzz build too (ASan refuses
# RTLD_DEEPBIND: the program would die in dlopen instead of saying it has no MPI).
if(NOT MPI_C_FOUND)
  find_package(MPI QUIET COMPONENTS C)
endif()
file(GLOB comm_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/mpi/comm/*.cpp)
add_library(flexdyn_comm STATIC ${comm_srcs})
set_target_properties(flexdyn_comm PROPERTIES POSITION_INDEPENDENT_CODE ON) # environ: as below
target_include_directories(flexdyn_comm PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(flexdyn_comm PUBLIC ${CMAKE_DL_LIBS})
set(FLEXDYN_HAVE_MPI_RANKS OFF)
if(MPI_C_FOUND AND NOT FLEXDYN_SANITIZE AND NOT FLEXDYN_FUZZ)
  set(FLEXDYN_HAVE_MPI_RANKS ON)
  file(GLOB ranks_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/mpi/comm/detail/module/*.cpp)
  add_library(flexdyn_mpi_ranks MODULE ${ranks_srcs})
  target_include_directories(flexdyn_mpi_ranks PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(flexdyn_mpi_ranks PRIVATE MPI::MPI_C)
  # The C API only: mpi.h would otherwise bring in MPI's C++ bindings, which MPI_C lacks.
  target_compile_definitions(flexdyn_mpi_ranks PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  set_target_properties(flexdyn_mpi_ranks PROPERTIES LIBRARY_OUTPUT_DIRECTORY
                        ${CMAKE_BINARY_DIR}/lib)
  target_compile_definitions(flexdyn_comm PRIVATE
                             FLEXDYN_MPI_RANKS_MODULE="$<TARGET_FILE:flexdyn_mpi_ranks>")
  add_dependencies(flexdyn_comm flexdyn_mpi_ranks)
else()
  target_compile_definitions(flexdyn_comm PRIVATE FLEXDYN_MPI_RANKS_MODULE="")
endif()
message(STATUS "flexdyn: MPI sweep ${FLEXDYN_HAVE_MPI_RANKS}")

file(GLOB_RECURSE tool_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tools/flexdyn/*.cpp)
add_executable(flexdyn ${tool_srcs})
target_precompile_headers(flexdyn PRIVATE ${flexdyn_pch})
target_link_libraries(flexdyn PRIVATE ${FLEXDYN_TOP} flexdyn_comm Boost::program_options)
if(FLEXDYN_HAVE_SLEPC)
  target_link_libraries(flexdyn PRIVATE flexdyn_mpi)
endif()
if(FLEXDYN_HAVE_SLEPC OR FLEXDYN_HAVE_MPI_RANKS)
  # Position-independent code reaches libc's environ through the GOT: no copy in the program,
  # which Open MPI, loaded with its own symbol scope, would not see (mpi/detail/BackendLoader).
  target_compile_options(flexdyn PRIVATE -fPIC)
endif()
target_compile_definitions(flexdyn PRIVATE FLEXDYN_VERSION="${PROJECT_VERSION}")

enable_testing()
include(GoogleTest)
# One test program per module (tests/<module>/*Test.cpp -> test_<module>): fewer links and one
# shared precompiled header (docs/performance.md "Build time"). mpi keeps one program per file
# (tests/mpi/<Name>Test.cpp -> test_mpi_<Name>Test): SlepcEngineTest sets up MPI for its process.
add_library(test_common INTERFACE)
target_link_libraries(test_common INTERFACE ${FLEXDYN_TOP} GTest::gtest_main)
target_compile_definitions(test_common INTERFACE
  FLEXDYN_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  FLEXDYN_BINARY="$<TARGET_FILE:flexdyn>")
# Compiled as the tests are: the allocation counter (tests/solve/AllocationCounter.hpp), linked
# where tests assert no allocation, and the precompiled header of the test programs.
add_library(test_support OBJECT tests/solve/AllocationCounter.cpp)
target_link_libraries(test_support PRIVATE test_common)
target_precompile_headers(test_support PRIVATE ${flexdyn_pch} <filesystem> <fstream>
                          <gtest/gtest.h>)
set(test_libs_control test_support)
set(test_libs_solve test_support)
function(flexdyn_test target module)
  add_executable(${target} ${ARGN})
  target_link_libraries(${target} PRIVATE test_common ${test_libs_${module}})
  add_dependencies(${target} flexdyn)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module})
endfunction()
foreach(module fem eigen synth control solve tools)
  file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${module}/*Test.cpp)
  flexdyn_test(test_${module} ${module} ${test_srcs})
  target_precompile_headers(test_${module} REUSE_FROM test_support)
endforeach()
if(FLEXDYN_HAVE_SLEPC)
  set(test_libs_mpi flexdyn_mpi)
  file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/mpi/*Test.cpp)
  foreach(src ${test_srcs})
    get_filename_component(stem ${src} NAME_WE)
    flexdyn_test(test_mpi_${stem} mpi ${src})
  endforeach()
endif()
if(TARGET test_mpi_SlepcEngineTest)
  # The same tests on two ranks: the SLEPc engine distributed, the default engine on each rank.
  set(mpirun_flags)
  if(MPI_C_LIBRARY_VERSION_STRING MATCHES "Open MPI") # two ranks on fewer cores, CI runs as root
    set(mpirun_flags --oversubscribe --allow-run-as-root)
  endif()
  add_test(NAME SlepcEngine.mpirun2
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${mpirun_flags}
                   $<TARGET_FILE:test_mpi_SlepcEngineTest>)
  # flexdyn modes --engine slepc under mpirun against the default engine, through the program.
  add_test(NAME SlepcEngine.cliMpirun2
           COMMAND ${CMAKE_SOURCE_DIR}/tests/mpi/slepc_modes_cli.sh $<TARGET_FILE:flexdyn>
                   ${MPIEXEC_EXECUTABLE} ${mpirun_flags})
  set_tests_properties(SlepcEngine.mpirun2 SlepcEngine.cliMpirun2 PROPERTIES LABELS mpi
                       TIMEOUT 120 ENVIRONMENT
                       "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endif()
if(TARGET flexdyn_mpi_ranks AND MPIEXEC_EXECUTABLE)
  # flexdyn sweep on two ranks against one process (tests/mpi/sweep_mpirun.sh): the same table,
  # byte for byte.
  set(sweep_mpirun_flags)
  if(MPI_C_LIBRARY_VERSION_STRING MATCHES "Open MPI")
    set(sweep_mpirun_flags --oversubscribe --allow-run-as-root)
  endif()
  add_test(NAME Sweep.mpirun2
           COMMAND ${CMAKE_SOURCE_DIR}/tests/mpi/sweep_mpirun.sh $<TARGET_FILE:flexdyn>
                   ${MPIEXEC_EXECUTABLE} ${sweep_mpirun_flags})
  set_tests_properties(Sweep.mpirun2 PROPERTIES LABELS mpi TIMEOUT 120 ENVIRONMENT
                       "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endif()
