# A stand-in solver in C calling the in-situ C API: build/bin/insitu_minimal.
add_executable(insitu_minimal insitu_minimal.c)
set_target_properties(insitu_minimal PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                      LINKER_LANGUAGE CXX)
target_compile_options(insitu_minimal PRIVATE -Wall -Wextra -pedantic)
target_link_libraries(insitu_minimal PRIVATE pbvr)
