# pbvr-render on VTK files (included by CMakeLists.txt when PBVR_WITH_VTK):
# every cell type and format of ../shared/data that the CLI must handle, and
# its error paths (bad --field, files that are not what their suffix says).

set(_cli_data ${PBVR_TEST_DATA_DIR})
add_test(NAME cli.info_bluntfin COMMAND ${_cli_exe} --info ${_cli_data}/bluntfin.vtu)
set_tests_properties(cli.info_bluntfin PROPERTIES
                     PASS_REGULAR_EXPRESSION "points: 40960\n.*Tetra 187395.*tets: 187395.*Density")
add_test(NAME cli.info_mixed_dimensions COMMAND ${_cli_exe} --info ${_cli_data}/uGridEx.vtk)
set_tests_properties(cli.info_mixed_dimensions PROPERTIES
                     PASS_REGULAR_EXPRESSION "ignored cells: 1 0D, 2 1D, 5 2D.*tets: 14 ")
add_test(NAME cli.render_fire_ug_hex
         COMMAND ${_cli_exe} ${_cli_data}/fire_ug_hex.vtu -o ${_cli_dir}/fire.png --size 48x48
                 --particles 100k --backend cpu --field uvw:y)
set_tests_properties(cli.render_fire_ug_hex PROPERTIES
                     PASS_REGULAR_EXPRESSION "^pbvr-render: cpu .*62772 cells.* -> ")
add_test(NAME cli.render_cell_constant
         COMMAND ${_cli_exe} ${_cli_data}/can.vtu -o ${_cli_dir}/can.png --size 48x48
                 --particles 100k --backend cpu --field EQPS --cell-data constant)
set_tests_properties(cli.render_cell_constant PROPERTIES
                     PASS_REGULAR_EXPRESSION "^pbvr-render: cpu .*28800 cells.* -> ")
add_test(NAME cli.render_exodus
         COMMAND ${_cli_exe} ${_cli_data}/disk_out_ref.ex2 -o ${_cli_dir}/disk.png --size 48x48
                 --particles 100k --backend cpu --field V:magnitude)
set_tests_properties(cli.render_exodus PROPERTIES
                     PASS_REGULAR_EXPRESSION "^pbvr-render: cpu .*44832 cells.* -> ")
pbvr_cli_check_image(cli.render_fire_ug_hex ${_cli_dir}/fire.png 48 48)
pbvr_cli_check_image(cli.render_cell_constant ${_cli_dir}/can.png 48 48)
pbvr_cli_check_image(cli.render_exodus ${_cli_dir}/disk.png 48 48)

file(WRITE ${_cli_dir}/triangle_only.vtk
     "# vtk DataFile Version 3.0\ntriangle\nASCII\nDATASET UNSTRUCTURED_GRID\n"
     "POINTS 3 float\n0 0 0 1 0 0 0 1 0\nCELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n5\n")
file(WRITE ${_cli_dir}/polydata.vtk
     "# vtk DataFile Version 3.0\npolydata\nASCII\nDATASET POLYDATA\n"
     "POINTS 3 float\n0 0 0 1 0 0 0 1 0\nPOLYGONS 1 4\n3 0 1 2\n")
file(READ ${_cli_data}/uGridEx.vtk _cli_ugrid)
string(SUBSTRING "${_cli_ugrid}" 0 600 _cli_ugrid)
file(WRITE ${_cli_dir}/truncated.vtk "${_cli_ugrid}")
pbvr_cli_error_test(vtk_missing_array 2 ${_cli_data}/bluntfin.vtu ${_cli_out} --field Pressure)
pbvr_cli_error_test(vtk_bad_component 2 ${_cli_data}/fire_ug_hex.vtu ${_cli_out} --field uvw:3)
pbvr_cli_error_test(vtk_garbage 1 ${_cli_dir}/garbage.vtu ${_cli_out})
pbvr_cli_error_test(vtk_truncated 1 ${_cli_dir}/truncated.vtk ${_cli_out})
pbvr_cli_error_test(vtk_no_3d_cells 1 ${_cli_dir}/triangle_only.vtk ${_cli_out})
pbvr_cli_error_test(vtk_polydata 1 ${_cli_dir}/polydata.vtk ${_cli_out})
pbvr_cli_error_test(vtk_missing_file 1 ${_cli_dir}/no_such_mesh.vtu ${_cli_out})
pbvr_cli_error_test(vtk_info_truncated 1 --info ${_cli_dir}/truncated.vtk)

# --- pbvr-convert: VTK files to .pbvm for machines without VTK, and to .vtu ---

set(_convert_exe $<TARGET_FILE:pbvr-convert>)
add_test(NAME cli.convert.help COMMAND ${_convert_exe} --help)
set_tests_properties(cli.convert.help PROPERTIES
                     PASS_REGULAR_EXPRESSION "^Usage: pbvr-convert IN OUT.*--field.*--cell-data")
add_test(NAME cli.convert.to_pbvm
         COMMAND ${_convert_exe} ${_cli_data}/fire_ug_hex.vtu ${_cli_dir}/fire.pbvm
                 --field t --field uvw:x)
set_tests_properties(cli.convert.to_pbvm PROPERTIES
                     FIXTURES_SETUP cli_fire_pbvm
                     PASS_REGULAR_EXPRESSION "12323 points, 62772 tets, fields t, uvw:x")
# The converted mesh renders with the core reader alone, as on the GPU machine.
add_test(NAME cli.convert.render_pbvm
         COMMAND ${_cli_exe} ${_cli_dir}/fire.pbvm -o ${_cli_dir}/fire_pbvm.png --size 32x32
                 --particles 50k --backend cpu --field uvw:x)
set_tests_properties(cli.convert.render_pbvm PROPERTIES
                     FIXTURES_REQUIRED cli_fire_pbvm
                     PASS_REGULAR_EXPRESSION "^pbvr-render: cpu .*62772 cells.* -> ")
pbvr_cli_check_image(cli.convert.render_pbvm ${_cli_dir}/fire_pbvm.png 32 32)
add_test(NAME cli.convert.to_vtu
         COMMAND ${_convert_exe} ${_cli_data}/can.vtu ${_cli_dir}/can_cells.vtu --field EQPS
                 --cell-data constant)
set_tests_properties(cli.convert.to_vtu PROPERTIES
                     FIXTURES_SETUP cli_can_vtu
                     PASS_REGULAR_EXPRESSION "115200 points, 28800 tets, fields EQPS")
add_test(NAME cli.convert.info_vtu COMMAND ${_cli_exe} --info ${_cli_dir}/can_cells.vtu)
set_tests_properties(cli.convert.info_vtu PROPERTIES
                     FIXTURES_REQUIRED cli_can_vtu
                     PASS_REGULAR_EXPRESSION "points: 115200\n.*Tetra 28800.*EQPS")

function(pbvr_convert_error_test name expected_rc)
  string(REPLACE ";" "|" _args "${ARGN}")
  add_test(NAME cli.convert.error.${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=${_convert_exe} -DEXPECT_RC=${expected_rc}
                   -DTOOL=pbvr-convert "-DARGS=${_args}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
endfunction()
pbvr_convert_error_test(output_suffix 2 ${_cli_data}/bluntfin.vtu ${_cli_dir}/out.png)
pbvr_convert_error_test(one_argument 2 ${_cli_data}/bluntfin.vtu)
pbvr_convert_error_test(missing_array 2 ${_cli_data}/bluntfin.vtu ${_cli_dir}/out.pbvm
                        --field Pressure)
pbvr_convert_error_test(cell_data 2 ${_cli_data}/can.vtu ${_cli_dir}/out.pbvm --cell-data mean)
pbvr_convert_error_test(garbage 1 ${_cli_dir}/garbage.vtu ${_cli_dir}/out.pbvm)
pbvr_convert_error_test(missing_input 1 ${_cli_dir}/no_such_mesh.vtu ${_cli_dir}/out.pbvm)
