# A project outside the tree that links the installed library through
# find_package(tagalong); built by tests/CMakeLists.txt's "install" test.
cmake_minimum_required(VERSION 3.18)
project(tagalong_consumer C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(tagalong REQUIRED)
add_executable(consumer consumer.cxx)
target_link_libraries(consumer PRIVATE tagalong::tagalong)
