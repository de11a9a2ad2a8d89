add_subdirectory(engine)
add_subdirectory(models)
add_subdirectory(scenarios)
add_subdirectory(cli)
