# scene: TOML scene files, --set overrides, sequences and their tracks, OBJ and PLY meshes. TOML
# stays in this room.
qjulia_add_room(scene
    SOURCES scene_loader.cpp sequence_loader.cpp mesh_loader.cpp polygon.cpp track.cpp
    ROOMS util
    PRIVATE tomlplusplus::tomlplusplus fmt::fmt)
