# cmake/QjuliaRooms.cmake: the rooms of src/, each a library that links only the rooms below it.
#
# qjulia_add_room(ROOM SOURCES ... [ROOMS below ...] [PUBLIC libs ...] [PRIVATE libs ...])
# builds src/ROOM as the static library qjulia_ROOM, linked to qjulia_<below> for each room it
# names. A room may include its own headers, the public ones (<qjulia/...>) and those of the
# rooms it links, directly or through them; a build step checks every file of the room on each
# build, so an include in the wrong direction fails the build, not the review.
set(QJULIA_ROOM_CHECK ${CMAKE_CURRENT_LIST_DIR}/check_room_includes.cmake)

function(qjulia_add_room room)
    cmake_parse_arguments(ARG "" "" "SOURCES;ROOMS;PUBLIC;PRIVATE" ${ARGN})
    set(target qjulia_${room})
    add_library(${target} STATIC ${ARG_SOURCES})
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
    set(allowed ${room})
    foreach(below IN LISTS ARG_ROOMS)
        if(NOT TARGET qjulia_${below})
            message(FATAL_ERROR "room ${room} links ${below}, which is not defined (yet): "
                                "rooms are added bottom up")
        endif()
        get_target_property(reach qjulia_${below} QJULIA_ROOMS)
        list(APPEND allowed ${reach})
        target_link_libraries(${target} PUBLIC qjulia_${below})
    endforeach()
    list(REMOVE_DUPLICATES allowed)
    set_target_properties(${target} PROPERTIES QJULIA_ROOMS "${allowed}")
    target_link_libraries(${target} PUBLIC qjulia_math ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})

    file(GLOB files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${room}/*.h
                                      ${PROJECT_SOURCE_DIR}/src/${room}/*.cpp)
    set(stamp ${CMAKE_CURRENT_BINARY_DIR}/${room}.includes-checked)
    string(REPLACE ";" "|" allowed_arg "${allowed}")
    string(REPLACE ";" "|" files_arg "${files}")
    add_custom_command(OUTPUT ${stamp}
        COMMAND ${CMAKE_COMMAND} -DROOM=${room} -DALLOWED=${allowed_arg} -DFILES=${files_arg}
                -DSTAMP=${stamp} -P ${QJULIA_ROOM_CHECK}
        DEPENDS ${files} ${QJULIA_ROOM_CHECK}
        COMMENT "Checking that src/${room} includes only the rooms below it"
        VERBATIM)
    add_custom_target(${target}_includes DEPENDS ${stamp})
    add_dependencies(${target} ${target}_includes)
endfunction()
