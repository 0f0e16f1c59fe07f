# One static library per folder; dependencies run core <- scene <- solver <- settings <- {cpu, gpu} <- render <- app
# only.
add_subdirectory(core)
add_subdirectory(scene)
add_subdirectory(solver)
add_subdirectory(settings)
add_subdirectory(cpu)
add_subdirectory(gpu)
add_subdirectory(render)
