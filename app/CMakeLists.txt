# The `snell` executable: command-line front end over the renderer libraries.
add_executable(snell
    main.cpp
    cli.cpp
    cmd_info.cpp
    cmd_render.cpp
    cmd_diff.cpp
    cmd_pending.cpp
    progress.cpp
    render_options.cpp
    render_output.cpp
)
target_include_directories(snell PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(snell PRIVATE snell::cpu snell::solver snell::scene snell::core snell::warnings)
