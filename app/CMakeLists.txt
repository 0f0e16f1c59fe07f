# The `snell` executable: command-line front end over the renderer libraries.
add_executable(snell
    main.cpp
    cli.cpp
    cmd_info.cpp
    cmd_pending.cpp
)
target_include_directories(snell PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(snell PRIVATE snell::scene snell::core snell::warnings)
