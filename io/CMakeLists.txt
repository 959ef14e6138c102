pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
# OpenCV imgcodecs decodes / encodes range-image depth files (16-bit PNG, float TIFF) in
# io/range_image_io.cc only; private, so no OpenCV type reaches a header.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)

pbd_layer(pbd_io)
target_link_libraries(pbd_io PUBLIC pbd_core PRIVATE nlohmann_json::nlohmann_json assimp::assimp PkgConfig::XXHASH
  opencv_core opencv_imgcodecs)
target_include_directories(pbd_io SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(pbd_io PRIVATE PBD_ASSET_DIR="${PBD_ASSET_DIR}")
