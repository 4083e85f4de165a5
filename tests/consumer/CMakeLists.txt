# tests/consumer: an out-of-tree project that finds an installed qjulia and links its libraries
# (tests/install_test.sh builds and runs it against a temporary prefix).
cmake_minimum_required(VERSION 3.22)
project(qjulia_consumer LANGUAGES CXX)
find_package(qjulia 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE qjulia::math qjulia::kernels)
