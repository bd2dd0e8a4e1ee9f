# The browser viewer's tests (node): the lossless JSON / node-symbol unit tests, and the
# end-to-end test that serves a folder with `dsgx serve` and drives headless Chromium
# (Debian's chromium, through playwright-core from viewer/node_modules) against the page.
if(NOT DSGX_VIEWER_BUILT)
  message(STATUS "dsgx: node/npm not found; the viewer tests are not registered")
  return()
endif()

add_test(NAME viewer_lossless_json
         COMMAND ${DSGX_NODE_PROGRAM} --test ${CMAKE_CURRENT_SOURCE_DIR}/lossless_json.test.mjs)
set_tests_properties(viewer_lossless_json PROPERTIES TIMEOUT 60 LABELS viewer)

add_test(NAME viewer_e2e
         COMMAND ${DSGX_NODE_PROGRAM} ${CMAKE_CURRENT_SOURCE_DIR}/e2e.mjs
                 --dsgx $<TARGET_FILE:dsgx>
                 --fixture ${CMAKE_CURRENT_SOURCE_DIR}/fixture
                 --shared ${PROJECT_SOURCE_DIR}/../shared/formats/spark_dsg_1.1.3_example.json
                 --modules ${PROJECT_SOURCE_DIR}/viewer
                 --out ${CMAKE_CURRENT_BINARY_DIR}/e2e)
# About 15 s on an idle machine (Chromium with SwiftShader WebGL); minutes when loaded.
set_tests_properties(viewer_e2e PROPERTIES TIMEOUT 300 LABELS "viewer;long")
