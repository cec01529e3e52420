# A project that uses an installed magadcs, as a user's would: find_package(magadcs) from the
# install prefix (CMAKE_PREFIX_PATH), nothing from magadcs's source or build tree.
cmake_minimum_required(VERSION 3.25)
project(magadcs_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(magadcs 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE magadcs::magadcs)
