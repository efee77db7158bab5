# Minimal application using an installed knotwork through CMake:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/prefix && cmake --build build && ./build/app
cmake_minimum_required(VERSION 3.16)
project(knotwork_cmake_consumer LANGUAGES C)

find_package(knotwork REQUIRED)

add_executable(app main.c)
target_link_libraries(app PRIVATE knotwork::knotwork)
