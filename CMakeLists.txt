cmake_minimum_required(VERSION 3.22)
project(qjulia VERSION 0.1.0 DESCRIPTION "Quaternion Julia fractal renderer" LANGUAGES CXX)

# ---- Language and warnings -------------------------------------------------------------------
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# No global -march: Highway compiles every target itself and picks one at run time.
add_compile_options(-Wall -Wextra)
# Binaries at the top of the build folder: build/<preset>/qjulia, qjulia-bench, qjulia_tests.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

set(QJULIA_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list (e.g. address,undefined)")
if(QJULIA_SANITIZE)
    add_compile_options(-fsanitize=${QJULIA_SANITIZE} -fno-omit-frame-pointer
                        -fno-sanitize-recover=all)
    add_link_options(-fsanitize=${QJULIA_SANITIZE})
endif()

# Tests and benchmarks (BUILD_TESTING, on by default) are the only users of GoogleTest and
# Google Benchmark: a plain build (-DBUILD_TESTING=OFF, as `make render` does) needs neither.
include(CTest)
option(QJULIA_BENCH "Build qjulia-bench (needs Google Benchmark)" ${BUILD_TESTING})

# ---- Dependencies (Debian 12 packages, through their find_package targets) -------------------
find_package(embree 3 REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(TIFF 4.5 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(TBB REQUIRED)
find_package(hwy REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# libmurmurhash ships a pkg-config file and no CMake package.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MURMURHASH REQUIRED IMPORTED_TARGET libmurmurhash)
# qjulia explore's HTTP server; Debian ships cpp-httplib compiled, with a pkg-config file only.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# libdeflate 1.14 and ISA-L 2.30 ship pkg-config files and no CMake packages.
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(ISAL REQUIRED IMPORTED_TARGET libisal)
if(BUILD_TESTING)
    find_package(GTest REQUIRED)
endif()
if(QJULIA_BENCH)
    find_package(benchmark REQUIRED)
endif()

# Debian's OpenImageIO::OpenImageIO lists /usr/include/opencv4, which the package does not ship.
# Keep only the include directories that exist.
get_target_property(_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
if(_oiio_includes)
    list(FILTER _oiio_includes EXCLUDE REGEX "opencv4")
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES
                          INTERFACE_INCLUDE_DIRECTORIES "${_oiio_includes}")
endif()

# The Highway target list of every SIMD file: every x86 target Highway 1.0.3 offers, AVX3_DL
# (AVX-512 VNNI/VBMI2, Ice Lake and Zen 4 on) included. The lane groups hold vectors in structs,
# which SVE's sizeless types forbid, so the SVE family stays off; NEON is the Arm target.
set(QJULIA_HWY_DEFINITIONS HWY_WANT_AVX3_DL
    "HWY_DISABLED_TARGETS=(HWY_SVE|HWY_SVE2|HWY_SVE_256|HWY_SVE2_128)")

# ---- Libraries -------------------------------------------------------------------------------
# Header-only maths: quaternion algebra, rotations, interpolation, small vectors. Installed and
# exported as qjulia::math.
add_library(qjulia_math INTERFACE)
target_include_directories(qjulia_math INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:include>)
target_compile_features(qjulia_math INTERFACE cxx_std_20)
set_target_properties(qjulia_math PROPERTIES EXPORT_NAME math)
add_library(qjulia::math ALIAS qjulia_math)

include(cmake/QjuliaRooms.cmake)
add_subdirectory(src)

# ---- Fuzzing (clang's libFuzzer; the `fuzz` preset) -------------------------------------------
option(QJULIA_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(QJULIA_FUZZ)
    add_subdirectory(tests/fuzz)
endif()

# ---- Tests and benchmarks --------------------------------------------------------------------
# Benchmarks first: a test checks qjulia-bench's flags when it is built.
if(QJULIA_BENCH)
    add_subdirectory(bench)
endif()
if(BUILD_TESTING)
    add_subdirectory(tests)
endif()

# ---- Install and package ---------------------------------------------------------------------
include(cmake/QjuliaInstall.cmake)
