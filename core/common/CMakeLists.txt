add_library(flip_common INTERFACE)
add_library(flip::common ALIAS flip_common)
target_include_directories(flip_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(flip_common INTERFACE cxx_std_20)
