# The in-situ API from the languages solvers are written in: C (the header
# must compile as C99), Fortran (iso_c_binding) and C++ (in pbvr_tests).
add_executable(test_insitu_c test_insitu_c.c)
set_target_properties(test_insitu_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                      C_EXTENSIONS OFF LINKER_LANGUAGE CXX)
target_compile_options(test_insitu_c PRIVATE -Wall -Wextra -pedantic -Werror)
target_link_libraries(test_insitu_c PRIVATE pbvr m)
add_test(NAME insitu.c COMMAND test_insitu_c cpu WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

check_language(Fortran)
if(CMAKE_Fortran_COMPILER)
  enable_language(Fortran)
  add_executable(test_insitu_fortran pbvr_module.f90 test_insitu_fortran.f90)
  set_target_properties(test_insitu_fortran PROPERTIES LINKER_LANGUAGE CXX)
  target_link_libraries(test_insitu_fortran PRIVATE pbvr gfortran)
  add_test(NAME insitu.fortran COMMAND test_insitu_fortran
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
else()
  message(STATUS "pbvr: no Fortran compiler (Debian: gfortran): the Fortran in-situ test is skipped")
endif()

# The example solver, run as a user would (no arguments): it must exit 0.
add_test(NAME insitu.example COMMAND insitu_minimal)
