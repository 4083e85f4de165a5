# explore: qjulia explore's HTTP server (cpp-httplib), its API and the page built into it.
set(page_files
    ${CMAKE_CURRENT_SOURCE_DIR}/page/index.html
    ${CMAKE_CURRENT_SOURCE_DIR}/page/explore.css
    ${CMAKE_CURRENT_SOURCE_DIR}/page/main.js
    ${CMAKE_CURRENT_SOURCE_DIR}/page/api.js
    ${CMAKE_CURRENT_SOURCE_DIR}/page/scene_model.js
    ${CMAKE_CURRENT_SOURCE_DIR}/page/view_controls.js
    ${CMAKE_CURRENT_SOURCE_DIR}/page/panel.js
    ${CMAKE_CURRENT_SOURCE_DIR}/page/c_plane.js
    ${CMAKE_CURRENT_SOURCE_DIR}/page/frames.js
    ${PROJECT_SOURCE_DIR}/scenes/default.toml)
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/page_files.cpp)
string(REPLACE ";" "|" page_files_arg "${page_files}")
add_custom_command(OUTPUT ${embedded}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${embedded} -DNAMESPACE=qjulia::explore::embedded
            -DFILES=${page_files_arg} -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
    DEPENDS ${page_files} ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
    COMMENT "Building the explore page into the binary"
    VERBATIM)
qjulia_add_room(explore
    SOURCES server.cpp api.cpp guard.cpp request_scene.cpp renders.cpp stills.cpp saves.cpp
            c_plane.cpp page.cpp http_module.cpp ${embedded}
    ROOMS util kernels scene render io
    PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
# The HTTP server module (http.h): cpp-httplib, with the OpenSSL and Brotli libraries Debian built
# it with, loaded by `qjulia explore` alone. Beside the executable, like the OpenImageIO module.
add_library(qjulia_http MODULE http/module.cpp)
target_include_directories(qjulia_http PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(qjulia_http PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
set_target_properties(qjulia_http PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(qjulia_explore qjulia_http)
set_property(SOURCE api.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             QJULIA_VERSION="${PROJECT_VERSION}")
