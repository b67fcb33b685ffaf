# A program that uses an installed heliotrope, as any other project would:
#   cmake --install build/release --prefix "$PWD/install"
#   cmake -S examples/embed -B build/embed -DCMAKE_PREFIX_PATH="$PWD/install"
#   cmake --build build/embed && ./build/embed/embed
cmake_minimum_required(VERSION 3.25)
project(heliotrope_embed LANGUAGES CXX)

find_package(heliotrope 0.1 REQUIRED COMPONENTS io)
message(STATUS "heliotrope ${heliotrope_VERSION} from ${heliotrope_DIR}")

add_executable(embed main.cc)
# heliotrope::io for the default configuration; it brings heliotrope::heliotrope (and C++20).
target_link_libraries(embed PRIVATE heliotrope::io)
