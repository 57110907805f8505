# A project that uses an installed clshade the way a library user would.
cmake_minimum_required(VERSION 3.20)
project(clshade_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(clshade REQUIRED)
add_executable(consumer_shared consumer.cpp)
target_link_libraries(consumer_shared PRIVATE clshade::clshade)
add_executable(consumer_static consumer.cpp)
target_link_libraries(consumer_static PRIVATE clshade::clshade_static)
