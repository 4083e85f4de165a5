# util: what every room may use: atomic files, the frame buffers, Cryptomatte's name hashes,
# ThreadSanitizer's edges, and opening our run-time modules.
qjulia_add_room(util SOURCES atomic_file.cpp cryptomatte.cpp module_loader.cpp
    PRIVATE fmt::fmt PkgConfig::MURMURHASH ${CMAKE_DL_LIBS})
# Modules are found beside the executable in a build folder and in lib/qjulia when installed.
include(GNUInstallDirs)
file(RELATIVE_PATH QJULIA_MODULES_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBDIR}/qjulia)
set_property(SOURCE module_loader.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             QJULIA_MODULES_FROM_BIN="${QJULIA_MODULES_FROM_BIN}")
