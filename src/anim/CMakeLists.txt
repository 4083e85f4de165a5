# anim: frame ranges and shards, output names, the farm's manifest, contact sheets, the
# background writer.
qjulia_add_room(anim
    SOURCES frames.cpp manifest.cpp contact_sheet.cpp
    ROOMS util io
    PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
