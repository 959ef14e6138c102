add_executable(pbd main.cc workflow_commands.cc translator_commands.cc vision_commands.cc)
target_link_libraries(pbd PRIVATE pbd_sessions CLI11::CLI11)
target_compile_definitions(pbd PRIVATE PBD_VERSION="${PROJECT_VERSION}")
