# The shared test support deserves its own checks: the child-process helper every multi-process
# test uses, and the temporary directories.
flip_add_test(NAME support_test SOURCES child_process_test.cpp temp_dir_test.cpp)
