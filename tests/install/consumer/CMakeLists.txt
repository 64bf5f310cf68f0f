# An external project that uses an installed labecop through find_package.
cmake_minimum_required(VERSION 3.16)
project(labecop_consumer LANGUAGES C)
set(LABECOP_WANT 0.1 CACHE STRING "the version to ask find_package for")
find_package(labecop ${LABECOP_WANT} REQUIRED)
add_executable(consumer consumer.c)
target_link_libraries(consumer PRIVATE labecop::labecop)
