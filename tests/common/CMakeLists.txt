# Shared test support that deserves its own checks (the child-process helper every multi-process
# test uses).
flip_add_test(NAME common_child_process_test SOURCES child_process_test.cpp)
