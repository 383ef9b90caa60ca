# The MPI compositing tests: one program run under mpirun for 1, 2, 3, 4 and 8
# ranks (oversubscribed on a small machine: each rank renders on one thread).
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
add_executable(pbvr_mpi_tests test_mpi_compositing.cpp partition.cpp)
target_include_directories(pbvr_mpi_tests PRIVATE ${METIS_INCLUDE_DIR})
target_link_libraries(pbvr_mpi_tests PRIVATE pbvr_mpi ${METIS_LIBRARY})
foreach(_ranks 1 2 3 4 8)
  add_test(NAME mpi.ranks${_ranks}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${_ranks} --oversubscribe
                   ${MPIEXEC_PREFLAGS} $<TARGET_FILE:pbvr_mpi_tests> ${MPIEXEC_POSTFLAGS})
  set_tests_properties(mpi.ranks${_ranks} PROPERTIES LABELS mpi TIMEOUT 120
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()
