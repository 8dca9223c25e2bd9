add_library(flip_common INTERFACE)
add_library(flip::common ALIAS flip_common)
target_include_directories(flip_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(flip_common INTERFACE cxx_std_20)

# flip/common/command_line.hpp: the processes' command lines through CLI11 (header only).
find_package(CLI11 2 REQUIRED)
add_library(flip_command_line INTERFACE)
add_library(flip::command_line ALIAS flip_command_line)
target_link_libraries(flip_command_line INTERFACE flip::common CLI11::CLI11)
