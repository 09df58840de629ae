# A program outside the dynstab tree, built against an installed dynstab (CMAKE_PREFIX_PATH
# or dynstab_DIR): the package alone must give it headers, C++20, libraries and their
# dependencies.
cmake_minimum_required(VERSION 3.25)
project(dynstab_consumer LANGUAGES CXX)

find_package(dynstab 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE dynstab::mesher dynstab::postproc)
