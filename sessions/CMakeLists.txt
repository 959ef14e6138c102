pbd_layer(pbd_sessions)
target_link_libraries(pbd_sessions PUBLIC pbd_core pbd_io pbd_render pbd_vision PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(pbd_sessions PRIVATE PBD_VERSION="${PROJECT_VERSION}")
