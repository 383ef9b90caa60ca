# The MPI compositing tests: one program run under mpirun for 1, 2, 3, 4 and 8
# ranks (oversubscribed on a small machine: each rank renders on one thread).
# The METIS partition needs libpbvr/src/mpi built with METIS (libmetis-dev).
if(NOT METIS_LIBRARY)
  message(FATAL_ERROR "the MPI tests cut meshes with METIS: install libmetis-dev")
endif()
add_executable(pbvr_mpi_tests test_mpi_compositing.cpp)
target_link_libraries(pbvr_mpi_tests PRIVATE pbvr_mpi)
foreach(_ranks 1 2 3 4 8)
  add_test(NAME mpi.ranks${_ranks}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${_ranks} --oversubscribe
                   ${MPIEXEC_PREFLAGS} $<TARGET_FILE:pbvr_mpi_tests> ${MPIEXEC_POSTFLAGS})
  set_tests_properties(mpi.ranks${_ranks} PROPERTIES LABELS mpi TIMEOUT 120
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()

# pbvr-render under mpirun: the whole image and a 2x2 wall with mullions, on
# 2 ranks (two tiles a rank: row bands gathered on rank 0) and 4 (a tile a
# rank), each equal to the single process's crop; the stats' ranks and
# cells_per_rank (tests/cli/check_wall.cmake).
foreach(_case "2;rcb" "4;metis" "3;random")
  list(GET _case 0 _ranks)
  list(GET _case 1 _partition)
  add_test(NAME mpi.render.ranks${_ranks}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:pbvr-render>
                   -DCHECK=$<TARGET_FILE:pbvr_check_image> -DMESH=${PBVR_TEST_DATA_DIR}/spx.inp
                   -DDIR=${CMAKE_CURRENT_BINARY_DIR}/render${_ranks}
                   "-DLAUNCH=${MPIEXEC_EXECUTABLE}|${MPIEXEC_NUMPROC_FLAG}|${_ranks}|--oversubscribe"
                   -DRANKS=${_ranks} "-DEXTRA=--partition|${_partition}"
                   -P ${PROJECT_SOURCE_DIR}/tests/cli/check_wall.cmake)
  set_tests_properties(mpi.render.ranks${_ranks} PROPERTIES LABELS mpi TIMEOUT 120
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()

# The in-situ C API over ranks (pbvr/pbvr_mpi.h), compiled as C99: each rank
# shares its part, rank 0 compares the frame with a one-process context's.
find_package(MPI REQUIRED COMPONENTS C)
add_executable(test_insitu_mpi test_insitu_mpi.c)
set_target_properties(test_insitu_mpi PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                 LINKER_LANGUAGE CXX)
target_link_libraries(test_insitu_mpi PRIVATE pbvr_mpi MPI::MPI_C)
foreach(_ranks 1 2 3 4)
  add_test(NAME mpi.insitu_c.ranks${_ranks}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${_ranks} --oversubscribe
                   $<TARGET_FILE:test_insitu_mpi>)
  set_tests_properties(mpi.insitu_c.ranks${_ranks} PROPERTIES LABELS mpi TIMEOUT 120
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()

# The same from Fortran (use mpi, iso_c_binding), when gfortran and Open MPI's
# Fortran bindings are there.
include(CheckLanguage)
check_language(Fortran)
if(CMAKE_Fortran_COMPILER)
  enable_language(Fortran)
  find_package(MPI COMPONENTS Fortran)
endif()
if(CMAKE_Fortran_COMPILER AND MPI_Fortran_FOUND)
  add_executable(test_insitu_mpi_fortran ${PROJECT_SOURCE_DIR}/tests/insitu/pbvr_module.f90
                                         pbvr_mpi_module.f90 test_insitu_mpi_fortran.f90)
  set_target_properties(test_insitu_mpi_fortran PROPERTIES LINKER_LANGUAGE CXX
                        Fortran_MODULE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/modules)
  target_link_libraries(test_insitu_mpi_fortran PRIVATE pbvr_mpi MPI::MPI_Fortran gfortran)
  foreach(_ranks 1 3)
    add_test(NAME mpi.insitu_fortran.ranks${_ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${_ranks} --oversubscribe
                     $<TARGET_FILE:test_insitu_mpi_fortran>)
    set_tests_properties(mpi.insitu_fortran.ranks${_ranks} PROPERTIES LABELS mpi TIMEOUT 120
                         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                         ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endforeach()
else()
  message(STATUS "pbvr: no gfortran or Open MPI Fortran bindings: the Fortran MPI in-situ test is skipped")
endif()
