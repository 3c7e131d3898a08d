# A project of someone else's that uses the installed shapeprint (test/package/check-consumer.sh).
cmake_minimum_required(VERSION 3.22)
project(shapeprint_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(shapeprint 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE shapeprint::shapeprint shapeprint::store)
