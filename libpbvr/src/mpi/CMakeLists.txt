# pbvr_mpi: compositing over MPI ranks. The core library (pbvr) never links
# MPI; this library adds it (docs/architecture.md, decision 13).
add_library(pbvr_mpi STATIC
  binary_swap_compositor.cpp
  c_api_mpi.cpp
  dense_compositor.cpp
  distributed_insitu.cpp
  distributed_progressive.cpp
  display_layout.cpp
  distributed_renderer.cpp
  domain_reduction.cpp
  mesh_partition.cpp
  mpi_call.cpp
  partition_on_root.cpp
  sparse_compositor.cpp
)
add_library(pbvr::mpi ALIAS pbvr_mpi)
target_include_directories(pbvr_mpi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# c_api_support.hpp: the handles and error mapping pbvr.h's C API uses too.
target_include_directories(pbvr_mpi PRIVATE ${PROJECT_SOURCE_DIR}/libpbvr/src/insitu)
# running_mean.hpp: the progressive sums ProgressiveRenderer adds, bit for bit.
target_include_directories(pbvr_mpi PRIVATE ${PROJECT_SOURCE_DIR}/libpbvr/src)
target_compile_features(pbvr_mpi PUBLIC cxx_std_20)
target_compile_options(pbvr_mpi PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
target_link_libraries(pbvr_mpi PUBLIC pbvr MPI::MPI_CXX)

# METIS (optional): pbvr::mpi::Partition::Metis; recursive coordinate
# bisection is there either way.
find_path(METIS_INCLUDE_DIR metis.h)
find_library(METIS_LIBRARY metis)
if(METIS_INCLUDE_DIR AND METIS_LIBRARY)
  target_include_directories(pbvr_mpi PRIVATE ${METIS_INCLUDE_DIR})
  target_compile_definitions(pbvr_mpi PRIVATE PBVR_HAVE_METIS)
  target_link_libraries(pbvr_mpi PRIVATE ${METIS_LIBRARY})
endif()

# IceT (optional): Compositing::IceT, the engine pbvr's compositors are
# measured against. Debian packages it inside ParaView 5.11 (paraview-dev).
option(PBVR_WITH_ICET "IceT compositing (Compositing::IceT) where ParaView's IceT is found" ON)
if(PBVR_WITH_ICET)
  find_path(ICET_INCLUDE_DIR IceTMPI.h PATHS /usr/include/paraview-5.11/vtkicet/src/include)
  find_library(ICET_CORE_LIBRARY vtkIceTCore-pv5.11)
  find_library(ICET_MPI_LIBRARY vtkIceTMPI-pv5.11)
endif()
if(PBVR_WITH_ICET AND ICET_INCLUDE_DIR AND ICET_CORE_LIBRARY AND ICET_MPI_LIBRARY)
  target_sources(pbvr_mpi PRIVATE icet_compositor.cpp)
  target_include_directories(pbvr_mpi SYSTEM PRIVATE ${ICET_INCLUDE_DIR})
  target_compile_definitions(pbvr_mpi PRIVATE PBVR_HAVE_ICET=1)
  target_link_libraries(pbvr_mpi PRIVATE ${ICET_MPI_LIBRARY} ${ICET_CORE_LIBRARY})
  message(STATUS "pbvr: IceT compositing (${ICET_CORE_LIBRARY})")
else()
  target_compile_definitions(pbvr_mpi PRIVATE PBVR_HAVE_ICET=0)
  message(STATUS "pbvr: no IceT (install paraview-dev for --compositing icet)")
endif()
