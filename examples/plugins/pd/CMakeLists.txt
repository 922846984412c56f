# An out-of-tree quadmc controller plug-in: needs only an installed quadmc
#   cmake -S examples/plugins/pd -B build-pd -DCMAKE_PREFIX_PATH=<quadmc's prefix>
#   cmake --build build-pd            # -> build-pd/pd.so
cmake_minimum_required(VERSION 3.20)
project(quadmc_pd_plugin LANGUAGES C)
find_package(quadmc CONFIG REQUIRED)
quadmc_add_controller(pd SOURCES pd.c)
