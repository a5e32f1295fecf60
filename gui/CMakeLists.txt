add_subdirectory(view)
add_subdirectory(editor)
