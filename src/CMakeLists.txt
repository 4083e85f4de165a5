# The rooms of src/, bottom up; each links only the rooms it names (cmake/QjuliaRooms.cmake), and
# an include in the wrong direction fails the build. docs/architecture.md draws them.
add_subdirectory(util)
add_subdirectory(kernels)
add_subdirectory(scene)
add_subdirectory(embree)
add_subdirectory(render)
add_subdirectory(io)
add_subdirectory(anim)
add_subdirectory(explore)
add_subdirectory(cmd)
