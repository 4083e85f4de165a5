# io: frame buffers to image files (EXR with AOVs through OpenEXR, PNG through libpng, JPEG and
# TIFF through libjpeg-turbo and libtiff in a module), streamed and atomic, and images read back.
qjulia_add_room(io
    SOURCES image_format.cpp image_writer.cpp exr_file.cpp exr_chunks.cpp exr_zip_block.cpp
            half_pack.cpp image_reader.cpp srgb.cpp jpeg_tiff_module.cpp oiio_module.cpp
            png_file.cpp write_request.cpp zip_deflate.cpp
    ROOMS util
    PRIVATE OpenEXR::OpenEXR OpenEXR::OpenEXRCore PNG::PNG PkgConfig::ISAL PkgConfig::LIBDEFLATE
            ZLIB::ZLIB hwy::hwy fmt::fmt nlohmann_json::nlohmann_json TBB::tbb)
# The float-to-half conversion and EXR's ZIP transform are Highway, with the kernels' target list.
set_source_files_properties(half_pack.cpp exr_zip_block.cpp PROPERTIES
    COMPILE_OPTIONS "-ffp-contract=off" COMPILE_DEFINITIONS "${QJULIA_HWY_DEFINITIONS}")

# The modules (jpeg_tiff_module.h, oiio_module.h): loaded with dlopen by the first command that
# needs one, found beside the executable in the build folder and in lib/qjulia when installed.
add_library(qjulia_jpeg_tiff MODULE jpeg_tiff/module.cpp jpeg_tiff/jpeg_file.cpp
                                    jpeg_tiff/tiff_file.cpp)
target_include_directories(qjulia_jpeg_tiff PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(qjulia_jpeg_tiff PRIVATE JPEG::JPEG TIFF::TIFF)
add_library(qjulia_oiio MODULE oiio/module.cpp oiio/contact_sheet.cpp)
target_include_directories(qjulia_oiio PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(qjulia_oiio PRIVATE qjulia_math OpenImageIO::OpenImageIO)
set_target_properties(qjulia_jpeg_tiff qjulia_oiio PROPERTIES
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(qjulia_io qjulia_jpeg_tiff qjulia_oiio)
# The version goes into every file's metadata.
set_property(SOURCE write_request.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             QJULIA_VERSION="${PROJECT_VERSION}")
