# The built-in lee through the plug-in ABI (C++; quadmc's law header + Eigen):
#   cmake -S examples/plugins/lee -B build-lee -DCMAKE_PREFIX_PATH=<quadmc's prefix>
cmake_minimum_required(VERSION 3.20)
project(quadmc_lee_plugin LANGUAGES CXX)
find_package(quadmc CONFIG REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
quadmc_add_controller(lee_abi SOURCES lee.cpp)
target_link_libraries(lee_abi PRIVATE quadmc::headers Eigen3::Eigen)
target_compile_features(lee_abi PRIVATE cxx_std_20)
