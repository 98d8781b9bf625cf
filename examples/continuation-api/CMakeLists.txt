# A program of your own on aerobif's continuation library, built against an installed aerobif:
#   cmake --install build --prefix $HOME/aerobif                  # in the aerobif tree
#   cmake -S examples/continuation-api -B build-example -DCMAKE_PREFIX_PATH=$HOME/aerobif
#   cmake --build build-example && build-example/brusselator_continuation 2
# (continuation/README.md walks through the code.)
cmake_minimum_required(VERSION 3.22)
project(continuation_api_example LANGUAGES CXX)

find_package(aerobif 0.1 CONFIG REQUIRED)  # also finds Eigen3 and fmt for you

add_executable(brusselator_continuation brusselator_continuation.cpp)
target_compile_features(brusselator_continuation PRIVATE cxx_std_20)
target_link_libraries(brusselator_continuation PRIVATE aerobif::cont_core)
