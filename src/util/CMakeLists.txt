# util: what every room may use: atomic files, the frame buffers, Cryptomatte's name hashes,
# ThreadSanitizer's edges.
qjulia_add_room(util SOURCES atomic_file.cpp cryptomatte.cpp PRIVATE fmt::fmt PkgConfig::MURMURHASH)
