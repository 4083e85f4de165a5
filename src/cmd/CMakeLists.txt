# cmd: the qjulia command line: flags, library calls, exit codes. A library of its own, so that
# tests reach its helpers (byte sizes, signals); main.cpp and hwy_timer.cpp make the binary.
qjulia_add_room(cmd
    SOURCES info.cpp render.cpp animate.cpp animate_plan.cpp animate_run.cpp signals.cpp
            memory.cpp explore.cpp
    ROOMS util kernels scene embree render io anim explore
    PRIVATE CLI11::CLI11 fmt::fmt hwy::hwy OpenEXR::OpenEXRConfig)
target_compile_definitions(qjulia_cmd PRIVATE QJULIA_VERSION="${PROJECT_VERSION}"
                                              QJULIA_OIIO_VERSION="${OpenImageIO_VERSION}"
                                              QJULIA_HTTPLIB_VERSION="${HTTPLIB_VERSION}")
# info names the versions of the JPEG and TIFF module's libraries from their headers.
target_include_directories(qjulia_cmd PRIVATE ${JPEG_INCLUDE_DIRS} ${TIFF_INCLUDE_DIRS})
add_executable(qjulia main.cpp hwy_timer.cpp)
target_compile_definitions(qjulia PRIVATE QJULIA_VERSION="${PROJECT_VERSION}")
target_link_libraries(qjulia PRIVATE qjulia_cmd CLI11::CLI11 fmt::fmt hwy::hwy)
