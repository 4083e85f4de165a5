# cmake/QjuliaInstall.cmake: `cmake --install` and `make package` (CPack, a .deb).
#
# Installed: the qjulia and qjulia-bench binaries, the JPEG and TIFF, OpenImageIO and HTTP server
# modules they load on demand, the man page, the sample scenes, the public headers, and a CMake package whose
# targets qjulia::math (the header-only algebra) and qjulia::kernels (the distance estimates of
# <qjulia/kernels.h>) an out-of-tree project links after find_package(qjulia).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS qjulia RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The modules, where src/util/module_loader.cpp looks for them relative to the binary.
install(TARGETS qjulia_jpeg_tiff qjulia_oiio qjulia_http
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/qjulia)
if(TARGET qjulia-bench)
    install(TARGETS qjulia-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(FILES ${PROJECT_SOURCE_DIR}/docs/qjulia.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/qjulia/scenes
        PATTERN "contact-sheet.png" EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/README.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

# ---- The CMake package ------------------------------------------------------------------------
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/qjulia DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS qjulia_math qjulia_kernels EXPORT qjuliaTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(QJULIA_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/qjulia)
install(EXPORT qjuliaTargets NAMESPACE qjulia:: DESTINATION ${QJULIA_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/qjuliaConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/qjuliaConfig.cmake
                              INSTALL_DESTINATION ${QJULIA_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/qjuliaConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/qjuliaConfig.cmake ${PROJECT_BINARY_DIR}/qjuliaConfigVersion.cmake
        DESTINATION ${QJULIA_CMAKE_DIR})

# ---- The Debian package (make package) -------------------------------------------------------
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME qjulia)
set(CPACK_PACKAGE_VENDOR "The qjulia authors")
set(CPACK_PACKAGE_CONTACT "The qjulia developers <qjulia-dev@invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Quaternion Julia and Mandelbrot fractal renderer")
set(CPACK_PACKAGE_DESCRIPTION
    "qjulia renders 3D slices of 4D quaternion Julia and Mandelbrot sets by sphere tracing their\
 distance estimates, with SIMD kernels chosen at run time, Embree surfaces beside the fractals,\
 OpenEXR output with AOVs, animations sharded over Slurm job arrays, and a header-only\
 quaternion algebra library.")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
# Depends from the shared libraries the binaries link (dpkg-shlibdeps).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_STRIP_FILES ON)
# gzip, not xz: the static kernels library makes xz take minutes for little gain.
set(CPACK_DEBIAN_COMPRESSION_TYPE gzip)
include(CPack)
