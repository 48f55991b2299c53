# A project that uses an INSTALLED flexfold through find_package: proves the
# install (headers, libraries, CMake package) works. Built by the test
# InstalledPackageConsumer.
cmake_minimum_required(VERSION 3.20)
project(flexfold_installed_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(flexfold REQUIRED)
add_executable(installed_consumer main.cpp)
target_link_libraries(installed_consumer PRIVATE flexfold::element)
