# The in-process check of the whole method (section 4 of the core issue).
flip_add_test(NAME harness_test SOURCES harness_test.cpp LIBS flip_harness LABEL unit TIMEOUT 300)
