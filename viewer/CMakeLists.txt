# The report page of `asvp view` (docs/viewer.md): report.html (the template), report.js and
# report.css are embedded into asvp_eval as byte arrays at build time, so the tool writes a
# single self-contained HTML file and needs nothing at view time.
#
# Included (not add_subdirectory'd) from the end of src/eval/CMakeLists.txt, where the
# asvp_eval target is defined; paths are relative to this file.
set(ASVP_VIEWER_DIR ${CMAKE_CURRENT_LIST_DIR})
set(ASVP_VIEWER_ASSETS ${ASVP_VIEWER_DIR}/report.html ${ASVP_VIEWER_DIR}/report.js ${ASVP_VIEWER_DIR}/report.css)
set(ASVP_VIEWER_GENERATED ${PROJECT_BINARY_DIR}/generated/viewer/report_assets.cpp)
add_custom_command(
  OUTPUT ${ASVP_VIEWER_GENERATED}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${ASVP_VIEWER_GENERATED} -DPAGE=${ASVP_VIEWER_DIR}/report.html
          -DSCRIPT=${ASVP_VIEWER_DIR}/report.js -DSTYLE=${ASVP_VIEWER_DIR}/report.css
          -P ${ASVP_VIEWER_DIR}/embed.cmake
  DEPENDS ${ASVP_VIEWER_ASSETS} ${ASVP_VIEWER_DIR}/embed.cmake
  COMMENT "Embedding the viewer page, script and style"
  VERBATIM)
target_sources(asvp_eval PRIVATE ${ASVP_VIEWER_GENERATED})
