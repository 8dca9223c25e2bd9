# Stages the report's assets in OUT: copies each of FILES (a ;-list) that exists, when it changed,
# and joins JS_PARTS (web/src/: header.js opens the function scope, main.js closes it) into
# OUT/report.js, so the page loads one plain script whose parts share their functions.
file(MAKE_DIRECTORY ${OUT})
foreach(f ${FILES})
  if(EXISTS ${f})
    get_filename_component(name ${f} NAME)
    file(COPY_FILE ${f} ${OUT}/${name} ONLY_IF_DIFFERENT)
  endif()
endforeach()

file(WRITE ${OUT}/report.js.tmp "")
foreach(part ${JS_PARTS})
  file(READ ${part} text)
  file(APPEND ${OUT}/report.js.tmp "${text}\n")
endforeach()
file(COPY_FILE ${OUT}/report.js.tmp ${OUT}/report.js ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}/report.js.tmp)
