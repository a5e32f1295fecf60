find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets Test)
set(CMAKE_AUTOMOC ON)
add_executable(brachiate_editor_tests test_editor.cpp)
target_link_libraries(brachiate_editor_tests PRIVATE brachiate_editor_lib Qt5::Test)
target_compile_definitions(brachiate_editor_tests PRIVATE BRACHIATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           BRACHIATE_EDITOR_EXE="$<TARGET_FILE:brachiate-editor>")
add_dependencies(brachiate_editor_tests brachiate-editor)
target_compile_options(brachiate_editor_tests PRIVATE -Wno-conversion)
find_program(XVFB_RUN xvfb-run REQUIRED)
add_test(NAME gui.editor
         COMMAND ${XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:brachiate_editor_tests>)
set_tests_properties(gui.editor PROPERTIES LABELS "gui" TIMEOUT 600
                     ENVIRONMENT "QT_QPA_PLATFORM=xcb;BRACHIATE_NO_DIALOGS=1;XDG_RUNTIME_DIR=/tmp")
