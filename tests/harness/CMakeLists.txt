# The in-process check of the whole method (tools/harness).
flip_add_test(NAME harness_test SOURCES harness_test.cpp LIBS flip_harness LABEL unit TIMEOUT 300)
