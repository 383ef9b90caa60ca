# rfa_sim: the RFA finite-element model (mesh files, P1 assembly, potential,
# Pennes heat, Arrhenius damage, the Eigen CG solver). No gmsh here: the GPU
# machine has none, and meshes travel to it as .pbvm files.
add_library(rfa_sim STATIC
  assembly.cpp
  csr.cpp
  eigen_cg.cpp
  heat_system.cpp
  mesh.cpp
  parameters.cpp
  potential.cpp
  quadrature.cpp
  simulation.cpp
  volume.cpp
)
target_include_directories(rfa_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rfa_sim PUBLIC pbvr Eigen3::Eigen)
target_compile_options(rfa_sim PRIVATE -Wall -Wextra -Wpedantic)

# rfa_mesher: the geometry meshed with gmsh (mesher.cpp only).
if(PBVR_WITH_GMSH)
  add_library(rfa_mesher STATIC mesher.cpp)
  target_include_directories(rfa_mesher PRIVATE ${GMSH_INCLUDE_DIR})
  target_link_libraries(rfa_mesher PUBLIC rfa_sim ${GMSH_LIBRARY})
  target_compile_options(rfa_mesher PRIVATE -Wall -Wextra -Wpedantic)
  target_compile_definitions(rfa_mesher PUBLIC RFA_HAVE_GMSH=1)
endif()

if(PBVR_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(rfa_tests
    tests/test_csr.cpp
    tests/test_damage.cpp
    tests/test_energy_balance.cpp
    tests/test_mesh_io.cpp
    tests/test_simulation.cpp
    tests/test_volume.cpp
    tests/support/structured_box.cpp
  )
  target_include_directories(rfa_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_link_libraries(rfa_tests PRIVATE rfa_sim GTest::gtest GTest::gtest_main)
  target_compile_options(rfa_tests PRIVATE -Wall -Wextra -Wpedantic)
  if(PBVR_WITH_GMSH)
    target_sources(rfa_tests PRIVATE
      tests/test_convergence.cpp
      tests/test_liver.cpp
      tests/test_spherical_electrode.cpp
    )
    target_link_libraries(rfa_tests PRIVATE rfa_mesher)
  endif()
  gtest_discover_tests(rfa_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()
