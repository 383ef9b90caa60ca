# The RFA example: sim/ is the finite-element model (mesh, assembly, CPU
# solver, verification tests), app/ is pbvr-rfa (the main job: time loop,
# GPU solver, in-situ rendering, outputs).
add_subdirectory(sim)
add_subdirectory(app)
