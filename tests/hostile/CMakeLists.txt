# The real flip_hostile process against a receiver.
flip_add_test(NAME hostile_tool_test SOURCES hostile_tool_test.cpp
              LIBS flip::transport flip::launch LABEL dds TIMEOUT 60)
target_compile_definitions(hostile_tool_test PRIVATE FLIP_HOSTILE_EXE="$<TARGET_FILE:flip_hostile>")
add_dependencies(hostile_tool_test flip_hostile)
