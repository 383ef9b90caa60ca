# End-to-end tests of pbvr-render: the command line scripts rely on (option
# spellings, exit codes, one-line errors, the stats JSON keys).

set(_cli_exe $<TARGET_FILE:pbvr-render>)
set(_cli_dir ${CMAKE_CURRENT_BINARY_DIR})
set(_cli_spx ${PBVR_TEST_DATA_DIR}/spx.inp)

# Small inputs written at configure time, so the error cases need no fixtures.
file(WRITE ${_cli_dir}/malformed.pbvm "pbvr-mesh 1\npoints 4\n0 0 0\n1 0\n")
file(WRITE ${_cli_dir}/nan_coordinate.pbvm
     "pbvr-mesh 1\npoints 4\n0 0 0\n1 0 0\n0 1 0\nnan 0 1\ntets 1\n0 1 2 3\n"
     "field f\n0\n1\n2\n3\n")
file(WRITE ${_cli_dir}/constant_field.pbvm
     "pbvr-mesh 1\npoints 4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\ntets 1\n0 1 2 3\n"
     "field f\n5\n5\n5\n5\n")
file(WRITE ${_cli_dir}/unknown_suffix.xyz "0 0 0\n")
file(WRITE ${_cli_dir}/ramp.tf "range 0.2 1.0\n0 0 0 1 0\n0.5 0 1 0 0.2\n1 1 0 0 0.8\n")
file(WRITE ${_cli_dir}/malformed.tf "0.5 1 1\n")
# A pbvr-view settings file (tools/common/view_settings.hpp) and broken ones.
file(WRITE ${_cli_dir}/view.json
     "{\"format\": \"pbvr-view-settings\", \"version\": 1, \"field\": \"\", \"range\": null,\n"
     " \"width\": 24, \"height\": 16, \"subpixel_level\": 2, \"particle_budget\": 1000000,\n"
     " \"density\": \"opacity\", \"unit_distance\": \"mesh\", \"seed\": 1,\n"
     " \"classification\": \"post\", \"background\": [0, 0, 0], \"depth_enhancement\": false,\n"
     " \"depth_strength\": 0.5, \"gaussian\": false, \"progressive\": {\"enabled\": true, \"frames\": 3},\n"
     " \"time_budget\": {\"mode\": \"off\", \"value\": 0},\n"
     " \"transfer_function\": {\"color_map\": \"viridis\", \"table_size\": 256,\n"
     "                       \"opacity\": [[0, 0], [0.5, 0.1], [1, 0.8]]},\n"
     " \"camera\": {\"azimuth\": 30, \"elevation\": 20, \"fov\": 30, \"distance\": null, \"target\": null}}\n")
file(WRITE ${_cli_dir}/truncated.json "{\"format\": \"pbvr-view-settings\", \"version\": 1,")
file(WRITE ${_cli_dir}/future.json "{\"format\": \"pbvr-view-settings\", \"version\": 2}")

# Decodes an image a test wrote and checks its size and that something was drawn.
add_executable(pbvr_check_image check_image.cpp)
find_package(ZLIB REQUIRED)
target_link_libraries(pbvr_check_image PRIVATE ZLIB::ZLIB)

# pbvr_cli_check_image(TEST FILE W H [R,G,B]): after TEST, which wrote FILE, the
# test TEST.image checks FILE is a W x H PNG/PFM not wholly the background R,G,B.
function(pbvr_cli_check_image render_test file width height)
  add_test(NAME ${render_test}.image
           COMMAND pbvr_check_image ${file} ${width} ${height} ${ARGN})
  set_property(TEST ${render_test} APPEND PROPERTY FIXTURES_SETUP ${render_test}.wrote)
  set_tests_properties(${render_test}.image PROPERTIES FIXTURES_REQUIRED ${render_test}.wrote)
endfunction()

# --- help and version ---

# Every option that --help must document; check_help.cmake wants each one at
# the start of a line of the option list.
set(_cli_options
    --output --field --cell-data --info --stats --settings --quiet --help --version
    --tf --opacity --range
    --particles --subpixel --classification --depth-enhancement --depth-strength --gaussian
    --no-stage-times
    --size --background --seed --backend --threads
    --azimuth --elevation --distance --eye --target --up --fov --orthographic --near --far
    --density --unit-distance --frames --target-error --time-budget --reference --reference-rays
    --tiles --tile-size --mullion --overview --partition --compositing)
# ctest passes no list through one argument, so the list travels '|'-separated.
string(REPLACE ";" "|" _cli_options_joined "${_cli_options}")
add_test(NAME cli.help
         COMMAND ${CMAKE_COMMAND} -DEXE=${_cli_exe} -DOPTIONS=${_cli_options_joined}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_help.cmake)
add_test(NAME cli.version COMMAND ${_cli_exe} --version)
set_tests_properties(cli.version PROPERTIES
                     PASS_REGULAR_EXPRESSION "^pbvr-render ${PROJECT_VERSION} ")

# --- rendering SPX, then checking what it wrote ---

add_test(NAME cli.clean_spx
         COMMAND ${CMAKE_COMMAND} -E rm -f ${_cli_dir}/spx.png ${_cli_dir}/spx_stats.json)
set_tests_properties(cli.clean_spx PROPERTIES FIXTURES_SETUP cli_spx_clean)
add_test(NAME cli.render_spx
         COMMAND ${_cli_exe} ${_cli_spx} -o ${_cli_dir}/spx.png --size 64x48 --particles 200000
                 --backend cpu --stats ${_cli_dir}/spx_stats.json)
set_tests_properties(cli.render_spx PROPERTIES
                     FIXTURES_REQUIRED cli_spx_clean
                     FIXTURES_SETUP cli_spx
                     PASS_REGULAR_EXPRESSION "^pbvr-render: cpu .*12936 cells.* -> ")
add_test(NAME cli.stats_json
         COMMAND ${CMAKE_COMMAND} -DPNG=${_cli_dir}/spx.png -DSTATS=${_cli_dir}/spx_stats.json
                 -DWIDTH=64 -DHEIGHT=48 -DBACKEND=cpu -DCELLS=12936 -DCELLS_SKIPPED=1
                 -DBUDGET=200000 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_stats.cmake)
set_tests_properties(cli.stats_json PROPERTIES FIXTURES_REQUIRED cli_spx)
pbvr_cli_check_image(cli.render_spx ${_cli_dir}/spx.png 64 48)

# --- other successful command lines ---

# '--name=value' spellings, an orthographic look-at camera and most switches;
# the stats go to stdout, which then carries the JSON alone.
add_test(NAME cli.render_options
         COMMAND ${_cli_exe} ${_cli_spx} --output=${_cli_dir}/options.png --size=40x30
                 --particles=50k --backend=cpu --threads=1 --seed=7 --subpixel=2
                 --classification=pre --gaussian --depth-enhancement --depth-strength=0.3
                 --background=0.1,0.2,0.3 --tf=grayscale --opacity=0.5 --range=0.5,1.5
                 --eye=25,12,15 --target=7,3.5,-4 --up=0,1,0 --orthographic --stats=-)
set_tests_properties(cli.render_options PROPERTIES
                     PASS_REGULAR_EXPRESSION "^{\"backend\":\"cpu\".*\"cells\":12936")
# Untimed stages: the stats keep the frame's total and an empty "ms".
add_test(NAME cli.render_untimed
         COMMAND ${_cli_exe} ${_cli_spx} -o ${_cli_dir}/untimed.png --size 32x24 --particles 2e4
                 --backend cpu --no-stage-times --stats=-)
set_tests_properties(cli.render_untimed PROPERTIES
                     PASS_REGULAR_EXPRESSION "\"ms\":{}.*\"total_ms\":[0-9.e+-]+")
add_test(NAME cli.render_orbit
         COMMAND ${_cli_exe} ${_cli_spx} -o ${_cli_dir}/orbit.png --size 32x32 --particles 2e4
                 --backend cpu --azimuth -30 --elevation 20 --distance 40 --fov 40
                 --classification pixel --quiet)
set_tests_properties(cli.render_orbit PROPERTIES FAIL_REGULAR_EXPRESSION ".")
add_test(NAME cli.render_tf_file
         COMMAND ${_cli_exe} ${_cli_spx} -o ${_cli_dir}/tf_file.png --size 32x32
                 --particles 2e4 --backend cpu --tf ${_cli_dir}/ramp.tf --quiet)
add_test(NAME cli.render_constant_field
         COMMAND ${_cli_exe} ${_cli_dir}/constant_field.pbvm -o ${_cli_dir}/constant.png
                 --size 16x16 --particles 1000 --backend cpu --quiet)

# The settings file gives the size, the TF and 3 progressive frames; --subpixel
# on the command line wins over its subpixel level.
add_test(NAME cli.render_settings
         COMMAND ${_cli_exe} ${_cli_spx} -o ${_cli_dir}/settings.png --settings ${_cli_dir}/view.json
                 --subpixel 1 --backend cpu --stats=-)
set_tests_properties(cli.render_settings PROPERTIES
                     PASS_REGULAR_EXPRESSION "\"frames_accumulated\":3,")

pbvr_cli_check_image(cli.render_options ${_cli_dir}/options.png 40 30 0.1,0.2,0.3)
pbvr_cli_check_image(cli.render_settings ${_cli_dir}/settings.png 24 16)
pbvr_cli_check_image(cli.render_untimed ${_cli_dir}/untimed.png 32 24)
pbvr_cli_check_image(cli.render_orbit ${_cli_dir}/orbit.png 32 32)
pbvr_cli_check_image(cli.render_tf_file ${_cli_dir}/tf_file.png 32 32)
pbvr_cli_check_image(cli.render_constant_field ${_cli_dir}/constant.png 16 16)

# The opacity-correct mode with progressive frames, written losslessly; then the
# reference image of the same scene.
add_test(NAME cli.render_opacity_frames
         COMMAND ${_cli_exe} ${_cli_spx} -o ${_cli_dir}/opacity.pfm --size 32x24 --backend cpu
                 --density opacity --unit-distance 0.5 --opacity 0.5 --particles 1M --frames 3
                 --stats=-)
set_tests_properties(cli.render_opacity_frames PROPERTIES
                     PASS_REGULAR_EXPRESSION "\"density\":\"opacity\".*\"budget_capped\":false")
add_test(NAME cli.render_reference
         COMMAND ${_cli_exe} ${_cli_spx} -o ${_cli_dir}/reference.pfm --size 32x24 --density opacity
                 --unit-distance 0.5 --opacity 0.5 --reference --reference-rays 2)
set_tests_properties(cli.render_reference PROPERTIES
                     PASS_REGULAR_EXPRESSION "^pbvr-render: reference, 3072 rays, [0-9]+ segments")
pbvr_cli_check_image(cli.render_opacity_frames ${_cli_dir}/opacity.pfm 32 24)
# Render until the estimated error is below a target; the stats say what stopped it.
add_test(NAME cli.render_target_error
         COMMAND ${_cli_exe} ${_cli_spx} -o ${_cli_dir}/target.png --size 32x24 --backend cpu
                 --density opacity --unit-distance 0.5 --particles 200k --target-error 0.02
                 --stats=-)
set_tests_properties(cli.render_target_error PROPERTIES PASS_REGULAR_EXPRESSION
  "\"estimated_rmse\":0\\.0(0|1)[0-9]*,\"stopped_by\":\"target_error\"")
add_test(NAME cli.render_time_budget
         COMMAND ${_cli_exe} ${_cli_spx} -o ${_cli_dir}/budget.png --size 32x24 --backend cpu
                 --particles 200k --target-error 1e-9 --time-budget 50 --stats=-)
set_tests_properties(cli.render_time_budget PROPERTIES
                     PASS_REGULAR_EXPRESSION "\"stopped_by\":\"time_budget\"")
# The same loop with regions where the error is.
add_test(NAME cli.render_adaptive
         COMMAND ${_cli_exe} ${_cli_spx} -o ${_cli_dir}/adaptive.png --size 96x32 --backend cpu
                 --density opacity --unit-distance 0.5 --particles 200k --target-error 0.01
                 --adaptive --stats=-)
set_tests_properties(cli.render_adaptive PROPERTIES PASS_REGULAR_EXPRESSION
  "\"estimated_rmse\":0\\.00[0-9]*,\"stopped_by\":\"target_error\",\"region_frames\":[1-9]")
pbvr_cli_check_image(cli.render_adaptive ${_cli_dir}/adaptive.png 96 32)
pbvr_cli_check_image(cli.render_target_error ${_cli_dir}/target.png 32 24)
pbvr_cli_check_image(cli.render_reference ${_cli_dir}/reference.pfm 32 24)
# A display wall in one process: each tile is the crop of the whole wall.
add_test(NAME cli.wall_tiles
         COMMAND ${CMAKE_COMMAND} -DEXE=${_cli_exe} -DCHECK=$<TARGET_FILE:pbvr_check_image>
                 -DMESH=${_cli_spx} -DDIR=${_cli_dir}/wall -P ${CMAKE_CURRENT_SOURCE_DIR}/check_wall.cmake)

# --info describes a mesh and renders nothing: no -o needed.
add_test(NAME cli.info_spx COMMAND ${_cli_exe} --info ${_cli_spx})
set_tests_properties(cli.info_spx PROPERTIES
                     PASS_REGULAR_EXPRESSION "points: 2896\n.*tets: 12936 \\(1 degenerate\\).*density")

# --- errors: one line on stderr, nothing on stdout, exit 2 (usage) or 1 (run time) ---

function(pbvr_cli_error_test name expected_rc)
  string(REPLACE ";" "|" _args "${ARGN}")
  add_test(NAME cli.error.${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=${_cli_exe} -DEXPECT_RC=${expected_rc}
                   "-DARGS=${_args}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
endfunction()

set(_cli_out -o ${_cli_dir}/error.png --size 16x16 --particles 1000 --backend cpu)
pbvr_cli_error_test(unknown_flag 2 ${_cli_spx} ${_cli_out} --bogus)
pbvr_cli_error_test(flag_with_value 2 ${_cli_spx} ${_cli_out} --gaussian=yes)
pbvr_cli_error_test(missing_value 2 ${_cli_spx} -o)
pbvr_cli_error_test(missing_output 2 ${_cli_spx})
pbvr_cli_error_test(missing_mesh_argument 2 -o ${_cli_dir}/error.png)
pbvr_cli_error_test(two_meshes 2 ${_cli_spx} ${_cli_spx} ${_cli_out})
pbvr_cli_error_test(size 2 ${_cli_spx} ${_cli_out} --size 12)
pbvr_cli_error_test(size_zero 2 ${_cli_spx} ${_cli_out} --size 0x16)
pbvr_cli_error_test(subpixel 2 ${_cli_spx} ${_cli_out} --subpixel 0)
pbvr_cli_error_test(particles_negative 2 ${_cli_spx} ${_cli_out} --particles -5)
pbvr_cli_error_test(particles_fraction 2 ${_cli_spx} ${_cli_out} --particles 2.5)
pbvr_cli_error_test(particles_too_many 2 ${_cli_spx} ${_cli_out} --particles 2e12)
pbvr_cli_error_test(threads_too_many 2 ${_cli_spx} ${_cli_out} --threads 5000)
pbvr_cli_error_test(range 2 ${_cli_spx} ${_cli_out} --range 1)
pbvr_cli_error_test(range_reversed 2 ${_cli_spx} ${_cli_out} --range 2,1)
pbvr_cli_error_test(number_trailing_text 2 ${_cli_spx} ${_cli_out} --azimuth 30deg)
pbvr_cli_error_test(number_not_finite 2 ${_cli_spx} ${_cli_out} --fov inf)
pbvr_cli_error_test(background 2 ${_cli_spx} ${_cli_out} --background 1,2,0)
pbvr_cli_error_test(depth_strength 2 ${_cli_spx} ${_cli_out} --depth-strength 2)
pbvr_cli_error_test(classification 2 ${_cli_spx} ${_cli_out} --classification late)
pbvr_cli_error_test(backend 2 ${_cli_spx} ${_cli_out} --backend gpu)
pbvr_cli_error_test(eye_with_azimuth 2 ${_cli_spx} ${_cli_out} --eye 1,2,3 --azimuth 10)
pbvr_cli_error_test(camera 2 ${_cli_spx} ${_cli_out} --fov 200)
pbvr_cli_error_test(near_far 2 ${_cli_spx} ${_cli_out} --near 5 --far 1)
pbvr_cli_error_test(unknown_field 2 ${_cli_spx} ${_cli_out} --field nosuchfield)
pbvr_cli_error_test(unknown_tf 2 ${_cli_spx} ${_cli_out} --tf nosuchpreset)
pbvr_cli_error_test(tiles_without_index 2 ${_cli_spx} ${_cli_out} --tiles 2x2)
pbvr_cli_error_test(tiles_zero 2 ${_cli_spx} -o ${_cli_dir}/e_%d.png --tiles 0x2)
pbvr_cli_error_test(mullion_without_tiles 2 ${_cli_spx} ${_cli_out} --mullion 4)
pbvr_cli_error_test(size_with_tile_size 2 ${_cli_spx} -o ${_cli_dir}/e_%d.png --size 8x8 --tiles 1x2
                    --tile-size 8x8)
pbvr_cli_error_test(partition 2 ${_cli_spx} ${_cli_out} --partition hilbert)
pbvr_cli_error_test(opacity_with_tf_file 2
                    ${_cli_spx} ${_cli_out} --tf ${_cli_dir}/ramp.tf --opacity 0.5)
pbvr_cli_error_test(malformed_tf 1 ${_cli_spx} ${_cli_out} --tf ${_cli_dir}/malformed.tf)
pbvr_cli_error_test(truncated_settings 1 ${_cli_spx} ${_cli_out} --settings ${_cli_dir}/truncated.json)
pbvr_cli_error_test(settings_version 1 ${_cli_spx} ${_cli_out} --settings ${_cli_dir}/future.json)
pbvr_cli_error_test(missing_settings 1 ${_cli_spx} ${_cli_out} --settings ${_cli_dir}/none.json)
pbvr_cli_error_test(missing_mesh 1 ${_cli_dir}/no_such_mesh.inp ${_cli_out})
pbvr_cli_error_test(malformed_mesh 1 ${_cli_dir}/malformed.pbvm ${_cli_out})
pbvr_cli_error_test(nan_mesh 1 ${_cli_dir}/nan_coordinate.pbvm ${_cli_out})
pbvr_cli_error_test(unknown_mesh_format 1 ${_cli_dir}/unknown_suffix.xyz ${_cli_out})
pbvr_cli_error_test(unwritable_output 1 ${_cli_spx} ${_cli_out} -o ${_cli_dir}/no/such/dir/x.png)
pbvr_cli_error_test(unwritable_stats 1
                    ${_cli_spx} ${_cli_out} --stats ${_cli_dir}/no/such/dir/stats.json)
pbvr_cli_error_test(density 2 ${_cli_spx} ${_cli_out} --density exact)
pbvr_cli_error_test(unit_distance_zero 2 ${_cli_spx} ${_cli_out} --density opacity --unit-distance 0)
pbvr_cli_error_test(unit_distance_with_paper 2 ${_cli_spx} ${_cli_out} --density paper --unit-distance 2)
pbvr_cli_error_test(frames_zero 2 ${_cli_spx} ${_cli_out} --frames 0)
pbvr_cli_error_test(reference_with_frames 2 ${_cli_spx} ${_cli_out} --reference --frames 2)
pbvr_cli_error_test(target_error_zero 2 ${_cli_spx} ${_cli_out} --target-error 0)
pbvr_cli_error_test(time_budget_word 2 ${_cli_spx} ${_cli_out} --time-budget soon)
pbvr_cli_error_test(reference_with_target 2 ${_cli_spx} ${_cli_out} --reference --target-error 0.01)
pbvr_cli_error_test(adaptive_one_frame 2 ${_cli_spx} ${_cli_out} --adaptive --frames 1)
pbvr_cli_error_test(adaptive_reference 2 ${_cli_spx} ${_cli_out} --adaptive --reference)
pbvr_cli_error_test(reference_pre 2 ${_cli_spx} ${_cli_out} --reference --classification pre)
pbvr_cli_error_test(reference_with_stats 2 ${_cli_spx} ${_cli_out} --reference --stats -)
pbvr_cli_error_test(reference_rays_alone 2 ${_cli_spx} ${_cli_out} --reference-rays 3)
pbvr_cli_error_test(reference_rays_range 2 ${_cli_spx} ${_cli_out} --reference --reference-rays 0)
pbvr_cli_error_test(cell_data 2 ${_cli_spx} ${_cli_out} --cell-data median)
pbvr_cli_error_test(info_missing_mesh 1 --info ${_cli_dir}/no_such_mesh.inp)
if(NOT PBVR_WITH_CUDA)
  pbvr_cli_error_test(cuda_not_built 1 ${_cli_spx} ${_cli_out} --backend cuda)
endif()

# --- VTK files: through the adapter when it is built, else one clear error ---

file(WRITE ${_cli_dir}/garbage.vtu "this is not VTK XML\n")
if(PBVR_WITH_VTK)
  include(vtk_cases.cmake)
else()
  pbvr_cli_error_test(vtk_needs_adapter 1 ${_cli_dir}/garbage.vtu ${_cli_out})
endif()
