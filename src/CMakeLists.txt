# Stages in data-flow order; each depends only on the ones before it.
add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(prep)
add_subdirectory(estimate)
add_subdirectory(score)
add_subdirectory(io)
add_subdirectory(pipeline)
add_subdirectory(plot)  # OpenCV only; before report, which draws with it
add_subdirectory(report)
add_subdirectory(sweep)
add_subdirectory(cli)
