# embree: the Embree device and scene; surfaces, and other rooms' shapes as user geometry.
qjulia_add_room(embree SOURCES device.cpp scene.cpp ROOMS util PUBLIC embree PRIVATE fmt::fmt)
