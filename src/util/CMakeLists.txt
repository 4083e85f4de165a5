# util: what every room may use: atomic files, the frame buffers, ThreadSanitizer's edges.
qjulia_add_room(util SOURCES atomic_file.cpp PRIVATE fmt::fmt)
