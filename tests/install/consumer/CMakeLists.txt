# A project outside hvi that uses its installed libraries (tests/install/check_install.sh).
cmake_minimum_required(VERSION 3.22)
project(hvi_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(hvi 0.1 REQUIRED)
add_executable(hvi_consumer main.cpp)
target_link_libraries(hvi_consumer PRIVATE hvi::sim hvi::locate hvi::dsp)
