add_executable(pbvr-mpi-render main.cpp)
target_link_libraries(pbvr-mpi-render PRIVATE pbvr_mpi CLI11::CLI11)
