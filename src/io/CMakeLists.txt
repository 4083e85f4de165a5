# io: frame buffers to image files (EXR with AOVs, PNG, JPEG, TIFF), streamed and atomic, and
# images read back.
qjulia_add_room(io
    SOURCES image_writer.cpp half_pack.cpp image_reader.cpp
    ROOMS util
    PUBLIC OpenImageIO::OpenImageIO
    PRIVATE hwy::hwy fmt::fmt)
# The float-to-half conversion is Highway, with the kernels' target list.
set_source_files_properties(half_pack.cpp PROPERTIES
    COMPILE_OPTIONS "-ffp-contract=off" COMPILE_DEFINITIONS "${QJULIA_HWY_DEFINITIONS}")
