# One static library per folder; dependencies run core <- scene <- solver <- {cpu, gpu} <- app only.
add_subdirectory(core)
add_subdirectory(scene)
add_subdirectory(solver)
add_subdirectory(cpu)
add_subdirectory(gpu)
