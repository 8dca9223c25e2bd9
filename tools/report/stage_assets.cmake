# Copies each of FILES (a ;-list) that exists into OUT, when it changed.
file(MAKE_DIRECTORY ${OUT})
foreach(f ${FILES})
  if(EXISTS ${f})
    get_filename_component(name ${f} NAME)
    file(COPY_FILE ${f} ${OUT}/${name} ONLY_IF_DIFFERENT)
  endif()
endforeach()
