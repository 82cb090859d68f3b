# Looking at a run: `regolith render` pictures checked pixel by pixel, the Python example of
# docs/output.md run as written, the plots' labels, and ParaView's reader on the XDMF file (only
# where pvpython is installed: tools/setup_paraview.sh).
set(VIEW ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME view.render
         COMMAND /usr/bin/python3 ${VIEW}/test_render.py $<TARGET_FILE:regolith> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/render)
set_tests_properties(view.render PROPERTIES LABELS "view")
# Only where pvpython and xvfb-run are installed (tools/setup_paraview.sh); skipped otherwise.
add_test(NAME view.paraview
         COMMAND /usr/bin/python3 ${VIEW}/test_paraview.py $<TARGET_FILE:regolith> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/paraview)
set_tests_properties(view.paraview PROPERTIES LABELS "view" SKIP_RETURN_CODE 77)
add_test(NAME view.docs_python
         COMMAND /usr/bin/python3 ${VIEW}/test_docs_python.py $<TARGET_FILE:regolith>
                 ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/docs_python)
set_tests_properties(view.docs_python PROPERTIES LABELS "view")
# tools/plot_touchdown.py on a tiny touchdown run: the figures, and the printed summary against
# the run file's /summary.
add_test(NAME view.plot_touchdown
         COMMAND /usr/bin/python3 ${VIEW}/test_plot_touchdown.py $<TARGET_FILE:regolith>
                 ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/plot_touchdown)
set_tests_properties(view.plot_touchdown PROPERTIES LABELS "view")
add_test(NAME view.brazil_nut_tool
         COMMAND /usr/bin/python3 ${VIEW}/test_brazil_nut_tool.py ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/brazil_nut_tool)
set_tests_properties(view.brazil_nut_tool PROPERTIES LABELS "view")
add_test(NAME view.packing_tool
         COMMAND /usr/bin/python3 ${VIEW}/test_packing_tool.py ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/packing_tool)
set_tests_properties(view.packing_tool PROPERTIES LABELS "view")
# tools/repose.py and tools/compression.py on files of known slope and known moduli.
add_test(NAME view.repose_tool
         COMMAND /usr/bin/python3 ${VIEW}/test_repose_tool.py ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/repose_tool)
set_tests_properties(view.repose_tool PROPERTIES LABELS "view")
add_test(NAME view.compression_tool
         COMMAND /usr/bin/python3 ${VIEW}/test_compression_tool.py ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/compression_tool)
set_tests_properties(view.compression_tool PROPERTIES LABELS "view")
