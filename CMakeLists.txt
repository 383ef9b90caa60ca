cmake_minimum_required(VERSION 3.25)

# nvcc is not on PATH on a stock Debian machine with the toolkit in
# /usr/local/cuda: point CMake at it so PBVR_WITH_CUDA is detected there too.
if(NOT DEFINED CMAKE_CUDA_COMPILER AND NOT DEFINED ENV{CUDACXX}
   AND EXISTS /usr/local/cuda/bin/nvcc)
  set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc CACHE FILEPATH "CUDA compiler")
endif()
if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
  set(CMAKE_CUDA_ARCHITECTURES 90 CACHE STRING "CUDA architectures (default: sm_90, Hopper)")
endif()

project(pbvr VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(CheckLanguage)
include(GNUInstallDirs)

# --- optional dependencies: each option defaults to "found on this machine" ---
check_language(CUDA)
set(_pbvr_cuda_default OFF)
if(CMAKE_CUDA_COMPILER)
  set(_pbvr_cuda_default ON)
endif()
option(PBVR_WITH_CUDA "Build the CUDA backend" ${_pbvr_cuda_default})

# The VTK adapter's readers (XML, legacy, parallel XML, Exodus II); FiltersVerdict
# only for its tests, which compute cell volumes with VTK's own code. VTK's
# IOExodus looks for HDF5 with a C test program, hence the C language.
enable_language(C)
find_package(VTK 9 QUIET COMPONENTS CommonCore CommonDataModel CommonExecutionModel IOXML
             IOLegacy IOParallelXML IOExodus FiltersVerdict)
option(PBVR_WITH_VTK "Build the VTK adapter (adapters/vtk)" ${VTK_FOUND})
if(PBVR_WITH_VTK AND NOT VTK_FOUND)
  message(FATAL_ERROR "PBVR_WITH_VTK is ON but VTK 9 with IOXML, IOLegacy, IOParallelXML, "
                      "IOExodus and FiltersVerdict was not found (Debian: libvtk9-dev)")
endif()
# The programs' command lines and stats JSON (tools/common), never the library
# (Debian: libcli11-dev, nlohmann-json3-dev).
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(MPI QUIET COMPONENTS CXX)
option(PBVR_WITH_MPI "Build distributed compositing (libpbvr/src/mpi)" ${MPI_CXX_FOUND})
find_package(glfw3 QUIET)
option(PBVR_WITH_GUI "Build the GLFW + Dear ImGui viewer (gui/)" ${glfw3_FOUND})
# examples/rfa_sim needs Eigen (header-only); gmsh meshes its geometry when
# present (without it, pbvr-rfa reads a mesh file: the GPU machine has none).
find_package(Eigen3 3.3 QUIET NO_MODULE)
option(PBVR_WITH_RFA "Build examples/rfa_sim (pbvr-rfa; needs Eigen)" ${Eigen3_FOUND})
find_path(GMSH_INCLUDE_DIR gmsh.h)
find_library(GMSH_LIBRARY gmsh)
set(_pbvr_gmsh_default OFF)
if(GMSH_INCLUDE_DIR AND GMSH_LIBRARY)
  set(_pbvr_gmsh_default ON)
endif()
option(PBVR_WITH_GMSH "Mesh the RFA geometry with gmsh (libgmsh-dev)" ${_pbvr_gmsh_default})
option(PBVR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PBVR_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)
# libFuzzer targets (tests/fuzz), for scripts/fuzz.sh: clang only.
option(PBVR_BUILD_FUZZERS "Build the libFuzzer targets (clang)" OFF)

if(PBVR_WITH_CUDA)
  enable_language(CUDA)
  # CMake 3.25 does not know nvcc's C++20 flag yet: tell it.
  if(NOT CMAKE_CUDA20_STANDARD_COMPILE_OPTION)
    set(CMAKE_CUDA20_STANDARD_COMPILE_OPTION "-std=c++20")
    set(CMAKE_CUDA20_EXTENSION_COMPILE_OPTION "-std=c++20")
  endif()
  set(CMAKE_CUDA_STANDARD 20)
  set(CMAKE_CUDA_STANDARD_REQUIRED ON)
  # Static CUDA runtime: the GPU binaries run on a machine that has the driver
  # but none of this machine's libraries.
  set(CMAKE_CUDA_RUNTIME_LIBRARY Static)
  find_package(CUDAToolkit REQUIRED)
endif()

# Random123 is header-only (Debian: librandom123-dev).
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)

add_subdirectory(libpbvr)
if(PBVR_WITH_MPI)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "PBVR_WITH_MPI is ON but MPI was not found (Debian: libopenmpi-dev)")
  endif()
  add_subdirectory(libpbvr/src/mpi)
  add_subdirectory(tools/pbvr-mpi-render)
endif()
if(PBVR_WITH_VTK)
  add_subdirectory(adapters/vtk)
  add_subdirectory(tools/pbvr-convert)
endif()
add_subdirectory(tools/pbvr-render)
add_subdirectory(examples/insitu_minimal)
if(PBVR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(PBVR_WITH_MPI)
    add_subdirectory(tests/mpi)
  endif()
endif()
if(PBVR_BUILD_FUZZERS AND NOT PBVR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
# After tests/: CTest must be enabled before the folder's tests are added.
if(PBVR_WITH_RFA)
  if(NOT Eigen3_FOUND)
    message(FATAL_ERROR "PBVR_WITH_RFA is ON but Eigen 3 was not found (Debian: libeigen3-dev)")
  endif()
  add_subdirectory(examples/rfa_sim)
endif()
if(PBVR_WITH_GUI)
  add_subdirectory(gui)
endif()
if(PBVR_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

foreach(_feature CUDA VTK MPI GUI RFA GMSH)
  message(STATUS "pbvr: PBVR_WITH_${_feature} = ${PBVR_WITH_${_feature}}")
endforeach()

# --- install and find_package(pbvr) ---
include(CMakePackageConfigHelpers)
install(TARGETS pbvr pbvr-render EXPORT pbvrTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY libpbvr/include/pbvr DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/generated/pbvr/config.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pbvr)
install(EXPORT pbvrTargets NAMESPACE pbvr:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pbvr)
configure_package_config_file(cmake/pbvrConfig.cmake.in ${PROJECT_BINARY_DIR}/pbvrConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pbvr)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pbvrConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pbvrConfig.cmake ${PROJECT_BINARY_DIR}/pbvrConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pbvr)
