# A stand-in solver in C calling the in-situ C API: build/bin/insitu_minimal.
# With CUDA its step also runs as kernels on arrays in GPU memory, which pbvr
# reads in place (used when a GPU is present).
add_executable(insitu_minimal insitu_minimal.c)
set_target_properties(insitu_minimal PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                      LINKER_LANGUAGE CXX)
target_compile_options(insitu_minimal PRIVATE $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -pedantic>)
if(PBVR_WITH_CUDA)
  target_sources(insitu_minimal PRIVATE solver_gpu.cu)
  target_link_libraries(insitu_minimal PRIVATE CUDA::cudart_static)
else()
  target_sources(insitu_minimal PRIVATE solver_gpu_absent.c)
endif()
target_link_libraries(insitu_minimal PRIVATE pbvr)
